#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    // One argument a line, run by the real command in a scratch folder (docs/fuzzing.md).
    wangnoise_cli::fuzz::run_input(data);
});
