#![no_main]
//! libFuzzer target `urdf`: the body is `zmp_tests::fuzz::urdf::run`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| zmp_tests::fuzz::urdf::run(data));
