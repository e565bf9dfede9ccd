#![no_main]
//! libFuzzer target `log_damage`: the body is `zmp_tests::fuzz::log_damage::run`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| zmp_tests::fuzz::log_damage::run(data));
