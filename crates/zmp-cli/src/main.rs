//! The `zmp` command-line tool (issue 4: not yet built).

fn main() {
    eprintln!(
        "zmp: the CLI is not built yet; run `cargo run --release -p zmp-core --example stand`"
    );
    std::process::exit(2);
}
