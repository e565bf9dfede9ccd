//! Cross-crate integration tests live in this package's `[[test]]` targets; the library holds
//! the bodies of the fuzz targets ([`fuzz`]), shared by the cargo-fuzz crate in `fuzz/` and
//! the corpus replay test.

pub mod fuzz;
