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
    if (f as f64) >= x {
        f
    } else {
        f.next_up()
    }
}

/// Largest f32 that is <= `x`.
#[inline]
pub fn next_down_f32(x: f64) -> f32 {
    let f = x as f32;
    if (f as f64) <= x {
        f
    } else {
        f.next_down()
    }
}

/// Rounds each component to the nearest f32, as a ray must be before it is
/// handed to either backend: both then see bit-identical input.
#[inline]
pub fn round_to_f32(v: glam::DVec3) -> glam::DVec3 {
    glam::DVec3::new(v.x as f32 as f64, v.y as f32 as f64, v.z as f32 as f64)
}
