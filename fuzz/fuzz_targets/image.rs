#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| wangnoise_io::fuzz::image(data));
