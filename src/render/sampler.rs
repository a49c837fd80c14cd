//! Stratified pixel samples from a fixed seed. Each sample position is a pure
//! function of (pixel, sample index), so the image does not depend on how
//! pixels are spread over threads, tiles or crop windows.
//!
//! A square count `k²` is a k×k grid of jittered strata. Any other count
//! takes the first `spp` points of an Owen-scrambled Sobol (0,2)-sequence
//! (`sobol_burley`, Burley's hash-based scrambling, seeded per pixel): a k×k
//! grid with only the first `spp` cells used would leave whole rows of
//! strata empty (at 2 samples both in the top half), whereas every prefix of
//! a (0,2)-sequence whose length is a power of two, 2^m, puts one point in
//! each of the 2^m cells of every elementary grid (2^a × 2^b, a + b = m),
//! and a longer prefix is such a block plus the start of the next one.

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
/// pixel center; see the module comment for the others. `spp` is at most
/// 2^16 (the sequence length of `sobol_burley`, and the loader's limit).
pub fn pixel_sample(x: u32, y: u32, i: u32, spp: u32) -> (f64, f64) {
    if spp <= 1 {
        return (0.5, 0.5);
    }
    let h = mix(SEED ^ ((x as u64) << 40) ^ ((y as u64) << 16) ^ i as u64);
    let k = (spp as f64).sqrt().round() as u32;
    if k * k == spp {
        let (sx, sy) = (i % k, i / k);
        let (jx, jy) = (unit(h), unit(mix(h)));
        return ((sx as f64 + jx) / k as f64, (sy as f64 + jy) / k as f64);
    }
    // One scrambled sequence per pixel: the seed leaves out the index.
    let seed = mix(SEED ^ ((x as u64) << 32) ^ y as u64) as u32;
    (
        sobol_burley::sample(i, 0, seed) as f64,
        sobol_burley::sample(i, 1, seed) as f64,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(x: u32, y: u32, spp: u32) -> Vec<(f64, f64)> {
        (0..spp).map(|i| pixel_sample(x, y, i, spp)).collect()
    }

    /// For counts that are not squares, both halves of the pixel in x and
    /// in y get a sample (in exactly equal numbers when the count is even),
    /// and the largest power-of-two prefix is stratified in every
    /// elementary grid; squares keep one sample per k×k cell.
    #[test]
    fn every_count_is_stratified() {
        for (x, y) in [(0, 0), (17, 3), (639, 479), (4000, 123)] {
            for spp in [2u32, 3, 5, 6, 7, 8, 12, 32, 96] {
                let s = samples(x, y, spp);
                assert!(s
                    .iter()
                    .all(|&(a, b)| (0.0..1.0).contains(&a) && (0.0..1.0).contains(&b)));
                for axis in [0, 1] {
                    let low = s
                        .iter()
                        .filter(|p| if axis == 0 { p.0 } else { p.1 } < 0.5)
                        .count() as u32;
                    assert!(low >= 1 && low < spp, "spp {spp} axis {axis}: {low} low");
                    if spp % 2 == 0 {
                        assert_eq!(low, spp / 2, "spp {spp} axis {axis}");
                    }
                }
                let m = 31 - spp.leading_zeros();
                let n = 1u32 << m;
                for a in 0..=m {
                    let (cx, cy) = (1u32 << a, 1u32 << (m - a));
                    let mut seen = vec![false; n as usize];
                    for &(px, py) in &s[..n as usize] {
                        let cell = (py * cy as f64) as u32 * cx + (px * cx as f64) as u32;
                        assert!(
                            !seen[cell as usize],
                            "spp {spp}: grid {cx}x{cy} cell {cell} twice"
                        );
                        seen[cell as usize] = true;
                    }
                }
            }
            for k in [2u32, 3, 4] {
                let s = samples(x, y, k * k);
                let mut cells: Vec<u32> = s
                    .iter()
                    .map(|&(a, b)| (b * k as f64) as u32 * k + (a * k as f64) as u32)
                    .collect();
                cells.sort_unstable();
                assert_eq!(cells, (0..k * k).collect::<Vec<_>>());
            }
        }
    }

    #[test]
    fn samples_differ_between_pixels_and_repeat_within_one() {
        assert_eq!(samples(5, 9, 3), samples(5, 9, 3));
        assert_ne!(samples(5, 9, 3), samples(6, 9, 3));
        assert_eq!(pixel_sample(5, 9, 0, 1), (0.5, 0.5));
    }
}
