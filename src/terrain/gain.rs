//! The per-octave amplitude factor `2^-H` of fractional Brownian motion, by
//! basic operations only: `powf` and `exp` come from the platform's libm,
//! whose last bits differ between systems, and would change the terrain.

/// `2^-h` for `0 <= h <= 2`, as `exp(-h ln 2)` summed by its Taylor series
/// in a fixed order (|x| <= 1.39, so 30 terms leave a remainder below
/// 1e-25, far under an ulp). Every step is an IEEE add, multiply or divide,
/// rounded the same everywhere.
pub fn octave_gain(h: f64) -> f64 {
    let x = -h * std::f64::consts::LN_2;
    let (mut sum, mut term) = (1.0, 1.0);
    for k in 1..=30 {
        term = term * x / k as f64;
        sum += term;
    }
    sum
}
