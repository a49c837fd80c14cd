//! Floating-point error bounds and rounding helpers.

/// Unit roundoff of f64 (half an ulp of 1).
pub const UNIT_ROUNDOFF: f64 = f64::EPSILON * 0.5;

/// Bound on the relative error of `n` chained f64 operations, Higham's
/// `gamma(n) = n u / (1 - n u)` (pbrt-v4 `gamma`), as an upper bound without
/// the division, which would sit on every error bound's critical path: for
/// `n u <= 1e-13`, i.e. `n` below 900, `1 / (1 - n u) < 1 + 2e-13`. Larger
/// `n` take the exact formula.
#[inline(always)]
pub fn gamma(n: usize) -> f64 {
    let nu = n as f64 * UNIT_ROUNDOFF;
    if n < 900 {
        nu * (1.0 + 2e-13)
    } else {
        nu / (1.0 - nu)
    }
}

/// Smallest f32 that is >= `x` (so Embree/obvhs never cull a hit at `x`).
#[inline]
pub fn next_up_f32(x: f64) -> f32 {
    let f = x as f32;
    let up = step_f32(f, true);
    if (f as f64) >= x {
        f
    } else {
        up
    }
}

/// `f.next_up()` (`up`) or `f.next_down()` by the bits, without branches,
/// so the rounding above compiles to a select (it is taken for about half
/// of all values, which no branch predictor guesses). For NaN it gives a
/// NaN, possibly of other bits.
#[inline]
fn step_f32(f: f32, up: bool) -> f32 {
    let bits = f.to_bits();
    let abs = bits & 0x7fff_ffff;
    let negative = bits != abs;
    let next = if abs == 0 {
        // Either zero steps to the smallest subnormal of the direction.
        if up {
            1
        } else {
            0x8000_0001
        }
    } else if negative == up {
        // Towards zero: the magnitude shrinks.
        bits - 1
    } else {
        bits + 1
    };
    // Infinity steps only inwards (to the largest finite value).
    if abs == 0x7f80_0000 && negative != up {
        f
    } else {
        f32::from_bits(next)
    }
}

/// Largest f32 that is <= `x`.
#[inline]
pub fn next_down_f32(x: f64) -> f32 {
    let f = x as f32;
    let down = step_f32(f, false);
    if (f as f64) <= x {
        f
    } else {
        down
    }
}

/// Rounds each component to the nearest f32, as a ray must be before it is
/// handed to either backend: both then see bit-identical input.
#[inline]
pub fn round_to_f32(v: glam::DVec3) -> glam::DVec3 {
    glam::DVec3::new(v.x as f32 as f64, v.y as f32 as f64, v.z as f32 as f64)
}

/// Half-width, relative, of the band around a power of two (for
/// [`floor_log2`]) or around `√2` times one (for [`round_log2`]) in which
/// the answer is left to libm's `log2`: outside it the exact logarithm is
/// more than `6e-7` from the nearest integer (half-integer), millions of
/// ulps of any `log2` value below 1100, so every `log2` accurate to that
/// (glibc's is to one ulp) gives the answer the exponent bits give.
const LOG2_BAND: f64 = 1.0 / (1u64 << 20) as f64;

/// The binary exponent `e` and the significand `m` in `[1, 2)` of a
/// normal `x` (`x = ±m 2^e`), or `None` for zero, subnormals, infinities
/// and NaN.
#[inline(always)]
fn exponent_and_significand(x: f64) -> Option<(i32, f64)> {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 || biased == 0x7ff {
        return None;
    }
    let m = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    Some((biased - 1023, m))
}

/// `x.log2().floor() as i32`, read from the exponent bits where that is
/// certain (see [`LOG2_BAND`]), from libm's `log2` elsewhere (near powers
/// of two, zero, subnormals, non-finite `x`): the same value, without the
/// library call in all but a few cases per million.
#[inline]
pub fn floor_log2(x: f64) -> i32 {
    match exponent_and_significand(x) {
        Some((e, m)) if (1.0 + LOG2_BAND..=2.0 - 2.0 * LOG2_BAND).contains(&m) => e,
        _ => x.log2().floor() as i32,
    }
}

/// `x.log2().round() as i32`, like [`floor_log2`]: from the exponent bits
/// unless the significand is near `√2` (where the logarithm is near a
/// half-integer) or `x` is not a normal number.
#[inline]
pub fn round_log2(x: f64) -> i32 {
    match exponent_and_significand(x) {
        Some((e, m)) if (m - std::f64::consts::SQRT_2).abs() > LOG2_BAND => {
            e + (m > std::f64::consts::SQRT_2) as i32
        }
        _ => x.log2().round() as i32,
    }
}

/// `2f64.powi(e)`: built from the bits for `-1022 <= e <= 1023`, where
/// `powi` (repeated squaring, and a reciprocal for negative `e`) is exact;
/// `powi` itself beyond.
#[inline]
pub fn pow2(e: i32) -> f64 {
    if (-1022..=1023).contains(&e) {
        f64::from_bits(((e + 1023) as u64) << 52)
    } else {
        pow2_by_powi(e)
    }
}

/// Out of line and cold: inlined, the `powi` call is cheap enough for the
/// compiler to make it on every path and select its result afterwards.
#[cold]
#[inline(never)]
fn pow2_by_powi(e: i32) -> f64 {
    2f64.powi(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The branch-free steps are std's `next_up`/`next_down` on every
    /// special value and a sweep of bit patterns, and the roundings built
    /// on them bracket their input.
    #[test]
    fn outward_roundings_match_std() {
        let specials = [
            0.0f32,
            -0.0,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            f32::from_bits(1),
            f32::from_bits(0x8000_0001),
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            1.0,
            -1.0,
        ];
        let sweep = (0..200_000u32).map(|i| f32::from_bits(i.wrapping_mul(2_654_435_761)));
        for f in specials.into_iter().chain(sweep).filter(|f| !f.is_nan()) {
            assert_eq!(
                step_f32(f, true).to_bits(),
                f.next_up().to_bits(),
                "up {f:e}"
            );
            assert_eq!(
                step_f32(f, false).to_bits(),
                f.next_down().to_bits(),
                "down {f:e}"
            );
            for x in [f as f64, f as f64 * (1.0 + 1e-12), f as f64 * (1.0 - 1e-12)] {
                assert!(
                    next_down_f32(x) as f64 <= x && next_up_f32(x) as f64 >= x,
                    "{x:e}"
                );
            }
        }
        assert!(step_f32(f32::NAN, true).is_nan() && next_up_f32(f64::NAN).is_nan());
    }

    /// The bit-built values are libm's and `powi`'s exactly: all the
    /// exponents for `pow2`; for the logarithms, a sweep of magnitudes
    /// with significands at, just inside and just outside the bands, and
    /// every special value.
    #[test]
    fn exponent_helpers_match_libm() {
        for e in (-1200..=1200).chain([i32::MIN, i32::MIN + 1, i32::MAX]) {
            assert_eq!(pow2(e).to_bits(), 2f64.powi(e).to_bits(), "2^{e}");
        }
        let mut xs = vec![
            0.0,
            -0.0,
            5e-324,
            1e-310,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
            -1.0,
        ];
        let edges = [1.0, std::f64::consts::SQRT_2, 2.0];
        for e in -1022..=1023 {
            let p = pow2(e);
            for &m in &edges {
                for k in [1.0, 2.0, 4.0, 1e3] {
                    for s in [-1.0, 1.0] {
                        xs.push(p * m * (1.0 + s * k * LOG2_BAND));
                    }
                }
                let mut x = p * m;
                for _ in 0..4 {
                    xs.push(x);
                    x = x.next_up();
                }
                let mut x = p * m;
                for _ in 0..4 {
                    x = x.next_down();
                    xs.push(x);
                }
            }
            for i in 1..16 {
                xs.push(p * (1.0 + i as f64 / 16.0));
            }
        }
        for x in xs {
            assert_eq!(floor_log2(x), x.log2().floor() as i32, "floor log2 {x:e}");
            assert_eq!(round_log2(x), x.log2().round() as i32, "round log2 {x:e}");
        }
    }
}
