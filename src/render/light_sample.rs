//! Stratified, deterministic sample positions for area lights and the
//! lens: each is a pure function of (pixel sample seed, what is sampled,
//! sample index), so an image does not depend on threads or on the pixel
//! sampler's sequence.

/// MurmurHash3's 64-bit finaliser: every input bit flips about half the
/// output bits.
#[inline]
pub fn hash(mut z: u64) -> u64 {
    z ^= z >> 33;
    z = z.wrapping_mul(0xff51_afd7_ed55_8ccd);
    z ^= z >> 33;
    z = z.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    z ^ (z >> 33)
}

/// The seed of pixel sample `i` of pixel (x, y).
#[inline]
pub fn pixel_seed(x: u32, y: u32, i: u32) -> u64 {
    hash(hash(((x as u64) << 32) | y as u64) ^ i as u64)
}

#[inline]
fn unit(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Sample `j` of a `k x k` grid of strata of `[0, 1)²`, jittered inside its
/// stratum by the hash of `seed`, `stream` (which light, which bounce) and
/// `j`.
#[inline]
pub fn stratified(seed: u64, stream: u64, j: u32, k: u32) -> (f64, f64) {
    let h = hash(seed ^ hash(stream.wrapping_add(0x9e37_79b9_7f4a_7c15)) ^ j as u64);
    let (jx, jy) = (unit(h), unit(hash(h)));
    let (sx, sy) = (j % k, j / k);
    ((sx as f64 + jx) / k as f64, (sy as f64 + jy) / k as f64)
}

/// The lens position in `[0, 1)²` of pixel sample `i` of `spp`: the
/// samples of a pixel fill a k x k grid of strata of the lens
/// (`k = ceil(sqrt(spp))`), visited in the order `j = i (2k + 1) mod k²`
/// (a bijection: `2k + 1` is prime to `k`), so lens strata do not follow
/// the pixel strata of the same index.
pub fn lens_sample(seed: u64, i: u32, spp: u32) -> (f64, f64) {
    let k = (spp as f64).sqrt().ceil() as u64;
    let cells = k * k;
    let j = (i as u64 % cells) * (2 * k + 1) % cells;
    stratified(seed, u64::MAX, j as u32, k as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stratum_gets_one_sample() {
        let k = 4;
        let mut seen = vec![0; 16];
        for j in 0..16 {
            let (a, b) = stratified(pixel_seed(3, 5, 0), 1, j, k);
            assert!((0.0..1.0).contains(&a) && (0.0..1.0).contains(&b));
            seen[(b * 4.0) as usize * 4 + (a * 4.0) as usize] += 1;
        }
        assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
        assert_ne!(pixel_seed(3, 5, 0), pixel_seed(3, 5, 1));
        assert_ne!(pixel_seed(3, 5, 0), pixel_seed(5, 3, 0));
    }
}
