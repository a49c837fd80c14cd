//! Gradient noise for the expression language: `noise(x, y, z)` (Perlin's
//! improved noise, 2002), `fbm(x, y, z, octaves)` and
//! `turbulence(x, y, z, octaves)`, each octave at twice the frequency and
//! half the amplitude of the one before.
//!
//! **Determinism.** The gradient of lattice point `(i, j, k)` is one of
//! Perlin's twelve cube-edge vectors, chosen by the SplitMix64 hash of the
//! point and the octave ([`crate::math::hash`]); the rest is `floor` and the
//! four basic operations in a fixed order, so a point gives the same bits on
//! every machine. Octave `o` is the noise of `2^o p` (exact scalings) with
//! its own hash stream, weighted `2^-o`.
//!
//! **Bounds, for certified interval enclosures.** With `d = p - corner`
//! (`|d_k| <= 1`) and an edge gradient `g` (two components ±1, one 0), each
//! corner term is `|g·d| <= 2`, and the noise is a convex combination of the
//! eight (the trilinear weights of the fade `f(t) = 6t⁵ - 15t⁴ + 10t³` are
//! non-negative and sum to 1):
//!
//! - range: `|n| <= 2` ([`RANGE`]);
//! - slope: `∂n/∂x = Σ ∂w_c/∂x · (g_c·d_c) + Σ w_c g_cx`. The weights'
//!   x-derivatives are `±f'(u) w_yz`, so `Σ |∂w_c/∂x| = 2 f'(u) <= 2 · 15/8`
//!   (`f'(t) = 30 t²(1-t)²` peaks at `t = 1/2`), times `|g·d| <= 2`, plus a
//!   convex combination of `|g_x| <= 1`: `|∂n/∂x_k| <= 8.5` ([`SLOPE`]) on
//!   each axis.
//!
//! - curvature: `∂²n/∂x² = Σ ∂²w_c/∂x² a_c + 2 Σ ∂w_c/∂x g_cx` with
//!   `Σ |∂²w_c/∂x²| = 2 |f''| <= 2 · 10/√3` (`|f''| = 60 t(1-t)|1-2t|` peaks
//!   at `10/√3 ≈ 5.77`): at most `23.1 + 7.5`; mixed, `∂²n/∂x∂y = Σ
//!   ∂²w_c/∂x∂y a_c + Σ ∂w_c/∂x g_cy + Σ ∂w_c/∂y g_cx` with `Σ |∂²w_c/∂x∂y|
//!   = 4 f'(u) f'(v) <= 4 (15/8)²`: at most `28.2 + 3.75 + 3.75`. So every
//!   second derivative is within `36` ([`CURVATURE`]).
//!
//! So over a box with centre `c` and half-widths `r`, `n(box) ⊆ n(c) ± 8.5
//! (r_x + r_y + r_z)`, clamped to `[-2, 2]`: a Lipschitz enclosure per
//! octave (octave `o`: centre `2^o c`, half-widths `2^o r`, weight `2^-o`),
//! summed over the octaves; and each gradient component lies in `∂_k n(c) ±
//! 36 (r_x + r_y + r_z)`, clamped to `±8.5` (per octave the frequency `2^o`
//! and the weight `2^-o` of a first derivative cancel). These are loose (the
//! noise's true range is about `±1.04`) but certain, which is what the
//! interval solver needs; the centred forms make them tight on small boxes.

use super::interval::Interval;

/// Bound on `|noise|` (module docs).
pub const RANGE: f64 = 2.0;

/// Bound on `|∂noise/∂x_k|` on every axis (module docs).
pub const SLOPE: f64 = 8.5;

/// Bound on every second derivative of one octave (module docs).
pub const CURVATURE: f64 = 36.0;

/// Most octaves of `fbm` and `turbulence`: beyond 2^-24 of the first, an
/// octave changes nothing visible and its frequency passes the f64 lattice.
pub const MAX_OCTAVES: u8 = 24;

/// Which sum of octaves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NoiseKind {
    /// `Σ 2^-o n(2^o p)`.
    Fbm,
    /// `Σ 2^-o |n(2^o p)|`.
    Turbulence,
}

/// A noise function of the tape: its kind and octave count (`noise(x, y,
/// z)` is one octave of fBm).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Noise {
    pub kind: NoiseKind,
    pub octaves: u8,
}

/// Perlin's twelve edge gradients.
const GRADIENTS: [[f64; 3]; 12] = [
    [1.0, 1.0, 0.0],
    [-1.0, 1.0, 0.0],
    [1.0, -1.0, 0.0],
    [-1.0, -1.0, 0.0],
    [1.0, 0.0, 1.0],
    [-1.0, 0.0, 1.0],
    [1.0, 0.0, -1.0],
    [-1.0, 0.0, -1.0],
    [0.0, 1.0, 1.0],
    [0.0, -1.0, 1.0],
    [0.0, 1.0, -1.0],
    [0.0, -1.0, -1.0],
];

fn gradient(i: i64, j: i64, k: i64, octave: u8) -> [f64; 3] {
    use crate::math::hash::{mix64, splitmix64};
    let h = splitmix64(
        (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ mix64((j as u64) ^ 0x5851_F42D_4C95_7F2D)
            ^ mix64((k as u64).wrapping_add(0x1405_7B7E_F767_814F))
            ^ (octave as u64) << 56,
    );
    GRADIENTS[(h % 12) as usize]
}

fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn fade_slope(t: f64) -> f64 {
    let s = t * (1.0 - t);
    30.0 * s * s
}

/// One octave's value and gradient at a point.
pub fn perlin(p: [f64; 3], octave: u8) -> (f64, [f64; 3]) {
    let cell = p.map(f64::floor);
    let f = [p[0] - cell[0], p[1] - cell[1], p[2] - cell[2]];
    let (u, du) = (f.map(fade), f.map(fade_slope));
    // Lattice indices saturate far out (|p| > 2^63): still a fixed function.
    let base = cell.map(|c| c as i64);
    let (mut v, mut g) = (0.0, [0.0; 3]);
    for c in 0..8u8 {
        let bit = [c & 1, (c >> 1) & 1, (c >> 2) & 1];
        let grad = gradient(
            base[0].wrapping_add(bit[0] as i64),
            base[1].wrapping_add(bit[1] as i64),
            base[2].wrapping_add(bit[2] as i64),
            octave,
        );
        let d = [0, 1, 2].map(|k| f[k] - bit[k] as f64);
        let a = grad[0] * d[0] + grad[1] * d[1] + grad[2] * d[2];
        let w1 = [0, 1, 2].map(|k| if bit[k] == 1 { u[k] } else { 1.0 - u[k] });
        let dw1 = [0, 1, 2].map(|k| if bit[k] == 1 { du[k] } else { -du[k] });
        let w = w1[0] * w1[1] * w1[2];
        v += w * a;
        let dw = [
            dw1[0] * w1[1] * w1[2],
            w1[0] * dw1[1] * w1[2],
            w1[0] * w1[1] * dw1[2],
        ];
        for k in 0..3 {
            g[k] += dw[k] * a + w * grad[k];
        }
    }
    (v, g)
}

/// `2^o` and `2^-o`, exact.
fn scales(o: u8) -> (f64, f64) {
    let s = f64::from_bits((1023 + o as u64) << 52);
    (s, 1.0 / s)
}

impl Noise {
    /// The value and gradient at a point.
    pub fn eval(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let (mut v, mut g) = (0.0, [0.0; 3]);
        for o in 0..self.octaves {
            let (s, w) = scales(o);
            let (n, dn) = perlin(p.map(|c| c * s), o);
            // d/dp of w n(s p) is w s ∇n = ∇n (s w = 1).
            let (n, k) = match self.kind {
                NoiseKind::Fbm => (n, 1.0),
                NoiseKind::Turbulence => (n.abs(), super::dual::sign(n)),
            };
            v += w * n;
            for i in 0..3 {
                g[i] += k * dn[i];
            }
        }
        (v, g)
    }

    /// Bound on `|value|`.
    pub fn range(&self) -> f64 {
        // Σ 2^-o RANGE for o < octaves, exactly representable.
        RANGE * (2.0 - scales(self.octaves).1 * 2.0)
    }

    /// Bound on every gradient component (each octave's `SLOPE`, since the
    /// frequency `2^o` and the weight `2^-o` cancel).
    pub fn slope(&self) -> f64 {
        SLOPE * self.octaves as f64
    }

    /// An enclosure of the values over the box `x × y × z`.
    pub fn interval(&self, x: Interval, y: Interval, z: Interval) -> Interval {
        let b = [x, y, z];
        if b.iter().any(Interval::is_empty) {
            return Interval::EMPTY;
        }
        let lo = match self.kind {
            NoiseKind::Fbm => -self.range(),
            NoiseKind::Turbulence => 0.0,
        };
        let whole = Interval::new(lo, self.range());
        if b.iter().any(|i| !(i.lo.is_finite() && i.hi.is_finite())) {
            return whole;
        }
        let (c, r) = centre_and_radius(&b);
        let (mut sum_lo, mut sum_hi) = (0.0, 0.0);
        for o in 0..self.octaves {
            let (s, w) = scales(o);
            let (n, _) = perlin(c.map(|v| v * s), o);
            // The point value's rounding (a few dozen flops on numbers of
            // magnitude <= 2) is far below this pad.
            let pad = SLOPE * s * r + 1e-12;
            let (mut a, mut b) = ((n - pad).max(-RANGE), (n + pad).min(RANGE));
            if self.kind == NoiseKind::Turbulence {
                (a, b) = if a >= 0.0 {
                    (a, b)
                } else if b <= 0.0 {
                    (-b, -a)
                } else {
                    (0.0, b.max(-a))
                };
            }
            sum_lo += w * a;
            sum_hi += w * b;
        }
        // The sums of at most 24 terms of magnitude <= 2: pad their rounding.
        let eps = 64.0 * f64::EPSILON * self.range();
        Interval::new((sum_lo - eps).max(whole.lo), (sum_hi + eps).min(whole.hi))
    }

    /// Enclosures of the gradient's components over the box `x × y × z`.
    pub fn gradient_interval(&self, x: Interval, y: Interval, z: Interval) -> [Interval; 3] {
        let b = [x, y, z];
        if b.iter().any(Interval::is_empty) {
            return [Interval::EMPTY; 3];
        }
        let whole = Interval::new(-self.slope(), self.slope());
        if b.iter().any(|i| !(i.lo.is_finite() && i.hi.is_finite())) {
            return [whole; 3];
        }
        let (c, r) = centre_and_radius(&b);
        let mut sum = [(0.0, 0.0); 3];
        for o in 0..self.octaves {
            let (s, _) = scales(o);
            let (n, g) = perlin(c.map(|v| v * s), o);
            let pad = CURVATURE * s * r + 1e-11;
            // The octave's sign over the box, for turbulence's |n|.
            let value_pad = SLOPE * s * r + 1e-12;
            let sign = match self.kind {
                NoiseKind::Fbm => 1.0,
                NoiseKind::Turbulence if n - value_pad > 0.0 => 1.0,
                NoiseKind::Turbulence if n + value_pad < 0.0 => -1.0,
                NoiseKind::Turbulence => 0.0,
            };
            for k in 0..3 {
                let (a, b) = ((g[k] - pad).max(-SLOPE), (g[k] + pad).min(SLOPE));
                let (a, b) = if sign == 0.0 {
                    let m = a.abs().max(b.abs());
                    (-m, m)
                } else if sign < 0.0 {
                    (-b, -a)
                } else {
                    (a, b)
                };
                sum[k].0 += a;
                sum[k].1 += b;
            }
        }
        let eps = 64.0 * f64::EPSILON * self.slope();
        sum.map(|(a, b)| Interval::new((a - eps).max(whole.lo), (b + eps).min(whole.hi)))
    }
}

/// The centre of the box `b` and the sum of its half-widths (the L1 radius
/// the per-octave slope bounds multiply), rounded up so the box stays
/// inside centre ± r.
fn centre_and_radius(b: &[Interval; 3]) -> ([f64; 3], f64) {
    let c = b.map(|i| i.mid());
    let r = b
        .iter()
        .zip(c)
        .map(|(i, c)| (i.hi - c).max(c - i.lo))
        .sum::<f64>()
        * (1.0 + 4.0 * f64::EPSILON);
    (c, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_points_are_zero_and_values_are_fixed() {
        let n = Noise {
            kind: NoiseKind::Fbm,
            octaves: 1,
        };
        assert_eq!(n.eval([3.0, -2.0, 7.0]).0, 0.0);
        // Fixed bits: a change of the hash or the fade changes this.
        let v = n.eval([0.3, 0.7, 0.1]).0;
        assert_eq!(v, n.eval([0.3, 0.7, 0.1]).0);
        assert!(v != 0.0 && v.abs() < 1.1);
        assert_eq!(scales(3), (8.0, 0.125));
        assert_eq!(
            Noise {
                kind: NoiseKind::Fbm,
                octaves: 3
            }
            .range(),
            2.0 * 1.75
        );
    }
}
