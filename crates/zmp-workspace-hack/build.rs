//! Empty: it only makes cargo resolve `[build-dependencies]` (see Cargo.toml).
fn main() {}
