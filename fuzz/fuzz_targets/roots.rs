#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| rootray_fuzz::targets::roots(data));
