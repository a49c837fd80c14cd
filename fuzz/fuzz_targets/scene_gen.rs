#![no_main]
// libFuzzer's bytes seed the structure-aware generator: valid KDL scenes.
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let text = rootray_fuzz::gen::scene(&mut rootray_fuzz::gen::Rng::from_bytes(data));
    rootray_fuzz::targets::scene(text.as_bytes())
});
