//! `include/zmp.h` is cbindgen's output for this crate, byte for byte.
//!
//! `cargo test -p zmp-ffi --test header` regenerates the header in memory with cbindgen (as
//! a library, with `crates/zmp-ffi/cbindgen.toml`) and fails if the checked-in file
//! differs; `ZMP_WRITE_HEADER=1` with the same command rewrites it.

use std::path::Path;

const MANIFEST: &str = env!("CARGO_MANIFEST_DIR");

/// The header cbindgen generates now.
fn generate() -> String {
    let dir = Path::new(MANIFEST);
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml"))
        .expect("crates/zmp-ffi/cbindgen.toml parses");
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .expect("cbindgen parses src/lib.rs");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("cbindgen writes UTF-8")
}

/// The checked-in header equals the generated one (or is rewritten with ZMP_WRITE_HEADER=1).
#[test]
fn header_is_current() {
    let path = Path::new(MANIFEST).join("../../include/zmp.h");
    let text = generate();
    if std::env::var_os("ZMP_WRITE_HEADER").is_some() {
        std::fs::write(&path, &text).expect("write include/zmp.h");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == text,
        "{} is stale: run `ZMP_WRITE_HEADER=1 cargo test -p zmp-ffi --test header`",
        path.display()
    );
}

/// Every exported function, struct and constant of the API appears in the header with its
/// documentation, and the C++ guards are there: cbindgen skips an item it cannot translate
/// silently (a warning only), which this catches.
#[test]
fn header_declares_the_whole_api() {
    let text = generate();
    // The crate's own sources and the generated module (src/tick_io.rs).
    let src: String = ["src/lib.rs", "src/tick_io.rs"]
        .iter()
        .map(|f| std::fs::read_to_string(Path::new(MANIFEST).join(f)).expect("read"))
        .collect();
    let mut names = Vec::new();
    for line in src.lines() {
        let line = line.trim_start();
        for prefix in [
            "pub extern \"C\" fn ",
            "pub unsafe extern \"C\" fn ",
            "pub struct ",
            "pub const ",
        ] {
            if let Some(rest) = line.strip_prefix(prefix) {
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if name.starts_with("zmp_") || name.starts_with("ZMP_") {
                    names.push(name);
                }
            }
        }
    }
    assert!(
        names.len() > 60,
        "found only {} API items in lib.rs",
        names.len()
    );
    for name in &names {
        assert!(
            text.contains(&format!(" {name}")) || text.contains(&format!(" *{name}")),
            "{name} is missing from the header"
        );
    }
    assert!(
        text.contains("#ifdef __cplusplus\nextern \"C\" {"),
        "no extern \"C\" guard"
    );
    // Each item carries its doc comment: the line before each declaration is a comment.
    let mut undocumented = Vec::new();
    let lines: Vec<&str> = text.lines().collect();
    for (i, line) in lines.iter().enumerate() {
        let is_decl = line.starts_with("#define ZMP_")
            || line.starts_with("typedef struct ")
            || (line.contains(" zmp_") && line.ends_with(");"));
        if is_decl && !line.starts_with("#define ZMP_H") && !line.starts_with(" *") {
            let previous = if i > 0 { lines[i - 1].trim_start() } else { "" };
            if !(previous.starts_with("//") || previous.ends_with("*/")) {
                undocumented.push(*line);
            }
        }
    }
    assert!(
        undocumented.is_empty(),
        "undocumented in the header: {undocumented:#?}"
    );
}
