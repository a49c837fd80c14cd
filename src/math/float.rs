//! Floating-point error bounds and rounding helpers.

/// Unit roundoff of f64.
pub const EPS64: f64 = f64::EPSILON * 0.5;

/// Bound on the relative error of `n` chained f64 operations: `n u / (1 - n u)`
/// (Higham; pbrt-v4 `gamma`).
#[inline]
pub fn gamma(n: u32) -> f64 {
    let nu = n as f64 * EPS64;
    nu / (1.0 - nu)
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
