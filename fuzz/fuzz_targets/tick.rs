#![no_main]
//! libFuzzer target `tick`: the body is `zmp_tests::fuzz::tick::run`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| zmp_tests::fuzz::tick::run(data));
