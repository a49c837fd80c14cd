//! Stratified pixel samples from a fixed seed. Each sample position is a pure
//! function of (pixel, sample index), so the image does not depend on how
//! pixels are spread over threads.

/// The seed of every render; changing it changes the jitter pattern only.
pub const SEED: u64 = 0x726f_6f74_7261_7921;

/// SplitMix64 finaliser: a good 64-bit mixer, enough for jitter.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

fn unit(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Offset in [0,1)² of sample `i` of `spp` in pixel (x, y). One sample is the
/// pixel center; more are jittered in a k×k grid of strata (k = ceil(sqrt(spp))).
pub fn pixel_sample(x: u32, y: u32, i: u32, spp: u32) -> (f64, f64) {
    if spp <= 1 {
        return (0.5, 0.5);
    }
    let k = (spp as f64).sqrt().ceil() as u32;
    let (sx, sy) = (i % k, i / k);
    let h = mix(SEED ^ ((x as u64) << 40) ^ ((y as u64) << 16) ^ i as u64);
    let (jx, jy) = (unit(h), unit(mix(h)));
    ((sx as f64 + jx) / k as f64, (sy as f64 + jy) / k as f64)
}
