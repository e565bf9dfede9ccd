#![no_main]
//! libFuzzer target `tree`: the body is `zmp_tests::fuzz::tree::run`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| zmp_tests::fuzz::tree::run(data));
