#![no_main]
//! libFuzzer target `mcap`: the body is `zmp_tests::fuzz::mcap::run`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| zmp_tests::fuzz::mcap::run(data));
