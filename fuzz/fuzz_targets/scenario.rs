#![no_main]
//! libFuzzer target `scenario`: the body is `zmp_tests::fuzz::scenario::run`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| zmp_tests::fuzz::scenario::run(data));
