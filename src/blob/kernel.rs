//! Potential functions ("kernels") of the blob field.
//!
//! Every kernel is written as a function of the squared normalized distance
//! `q = (r / R)²`, where `R` is its support radius: `p(r) = F(q)` for
//! `q <= 1`, and `F = 0` beyond. Working in `q` keeps point skeletons
//! polynomial in the ray parameter (`q(t)` is a quadratic) and gives one
//! chain rule for all of them: along a ray, `g = a F(q(t))`,
//! `g' = a F'(q) q'`, `g'' = a (F''(q) q'² + F'(q) q'')`.
//!
//! All kernels here are decreasing on `[0, 1]`, non-negative, zero at `q = 1`
//! and C¹ there (`F'(1) = 0`), so the field is C¹ everywhere and the
//! Lipschitz bound of its derivative ([`Kernel::bounds`] `.d2`) holds across
//! support boundaries too. The two kernels with unbounded support, `1/r²` and
//! `exp(-b r²)`, are cut off at `R` by subtracting their tangent (in `q`) at
//! `q = 1`: `F(q) = f(q) - f(1) - f'(1)(q - 1)`. Both `f` are convex in `q`,
//! so the result stays non-negative; for `1/r²` it is `(1/r²)(1 - r²/R²)²`.

/// Smallest `q` at which the `1/r²` kernel is evaluated: at `r < 1e-4 R` the
/// field is held at its value there (about `1e8 / R²`) so it stays finite.
pub const INVERSE_SQUARE_Q_MIN: f64 = 1e-8;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kernel {
    /// `1/r²` with a C¹ cut-off at `R`: `F = (1 - q)² / (q R²)`.
    InverseSquare { radius: f64 },
    /// `exp(-b r²)` cut off where it falls to the fraction `cutoff` of its
    /// peak: `R² = ln(1/cutoff) / b`, `β = b R²`,
    /// `F = e^{-βq} - e^{-β} (1 + β (1 - q))`.
    Gaussian { b: f64, cutoff: f64 },
    /// the lecture's three-piece soft object (Nishimura / Wyvill) of radius `b`:
    /// `1 - 3 r²/b²` for `r <= b/3`, `3/2 (1 - r/b)²` up to `b`. In `q`:
    /// `1 - 3q` for `q <= 1/9` (polynomial), `3/2 (1 - √q)²` beyond (not
    /// polynomial: handled by bounds).
    Wyvill { radius: f64 },
    /// The Wyvill brothers' degree-six soft object, polynomial in `q`:
    /// `1 - 22/9 q + 17/9 q² - 4/9 q³`.
    SoftObject { radius: f64 },
    /// the lecture's `(r⁴ - 2 r² + 1) / (1 + d r²)` for `r <= 1` (in units of
    /// `R`): `F = (1 - q)² / (1 + d q)`, `d >= 0`. `d = 0` is polynomial.
    Rational { radius: f64, d: f64 },
    /// `(1 - r²/R²)²` (POV-Ray's `blob` density), polynomial in `q`.
    Quartic { radius: f64 },
}

/// Bounds of a kernel over a range of `q`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelBounds {
    pub f_min: f64,
    pub f_max: f64,
    /// `max |F'|` over the range.
    pub d1: f64,
    /// `max |F''|` over the range.
    pub d2: f64,
}

/// Relative slack on computed bounds, for the rounding of their evaluation.
const SLACK: f64 = 1.0 + 1e-12;

impl Kernel {
    /// The support radius `R` (distance at which the kernel reaches zero).
    pub fn radius(&self) -> f64 {
        match *self {
            Kernel::InverseSquare { radius }
            | Kernel::Wyvill { radius }
            | Kernel::SoftObject { radius }
            | Kernel::Rational { radius, .. }
            | Kernel::Quartic { radius } => radius,
            Kernel::Gaussian { b, cutoff } => ((1.0 / cutoff).ln() / b).sqrt(),
        }
    }

    /// The same kernel for a skeleton scaled by `s > 0` (distances scale by
    /// `s`; the kernel keeps its shape in `q`).
    pub fn scaled(&self, s: f64) -> Kernel {
        match *self {
            Kernel::InverseSquare { radius } => Kernel::InverseSquare { radius: radius * s },
            Kernel::Gaussian { b, cutoff } => Kernel::Gaussian {
                b: b / (s * s),
                cutoff,
            },
            Kernel::Wyvill { radius } => Kernel::Wyvill { radius: radius * s },
            Kernel::SoftObject { radius } => Kernel::SoftObject { radius: radius * s },
            Kernel::Rational { radius, d } => Kernel::Rational {
                radius: radius * s,
                d,
            },
            Kernel::Quartic { radius } => Kernel::Quartic { radius: radius * s },
        }
    }

    /// `q` below which the kernel is polynomial in `q` (1 for polynomial
    /// kernels, 1/9 for the three-piece one, 0 for the others).
    pub fn polynomial_below(&self) -> f64 {
        match *self {
            Kernel::SoftObject { .. } | Kernel::Quartic { .. } => 1.0,
            Kernel::Rational { d: 0.0, .. } => 1.0,
            Kernel::Wyvill { .. } => 1.0 / 9.0,
            _ => 0.0,
        }
    }

    /// Coefficients of `F` as a polynomial in `q` (constant first) where
    /// `q < polynomial_below()`.
    pub fn poly_in_q(&self) -> Option<&'static [f64]> {
        match *self {
            Kernel::SoftObject { .. } => Some(&[1.0, -22.0 / 9.0, 17.0 / 9.0, -4.0 / 9.0]),
            Kernel::Quartic { .. } => Some(&[1.0, -2.0, 1.0]),
            Kernel::Rational { d: 0.0, .. } => Some(&[1.0, -2.0, 1.0]),
            Kernel::Wyvill { .. } => Some(&[1.0, -3.0]),
            _ => None,
        }
    }

    fn beta(b: f64, cutoff: f64) -> f64 {
        let _ = b;
        (1.0 / cutoff).ln()
    }

    /// `(F(q), F'(q))`; zero for `q >= 1`.
    #[inline(always)]
    pub fn eval(&self, q: f64) -> (f64, f64) {
        self.eval_at([q])[0]
    }

    /// [`Kernel::eval`] at several `q`, with one dispatch on the kernel.
    #[inline(always)]
    pub fn eval_at<const N: usize>(&self, q: [f64; N]) -> [(f64, f64); N] {
        #[inline(always)]
        fn each<const N: usize>(q: [f64; N], f: impl Fn(f64) -> (f64, f64)) -> [(f64, f64); N] {
            q.map(|q| if q >= 1.0 { (0.0, 0.0) } else { f(q.max(0.0)) })
        }
        match *self {
            Kernel::InverseSquare { radius } => each(q, |q| {
                let q = q.max(INVERSE_SQUARE_Q_MIN);
                let k = 1.0 / (radius * radius);
                let u = 1.0 - q;
                (k * u * u / q, k * (1.0 - 1.0 / (q * q)))
            }),
            Kernel::Gaussian { b, cutoff } => each(q, |q| {
                let beta = Self::beta(b, cutoff);
                let e = (-beta * q).exp();
                let e1 = cutoff; // e^{-β}
                (e - e1 * (1.0 + beta * (1.0 - q)), beta * (e1 - e))
            }),
            Kernel::Wyvill { .. } => each(q, |q| {
                if q <= 1.0 / 9.0 {
                    (1.0 - 3.0 * q, -3.0)
                } else {
                    let s = q.sqrt();
                    let u = 1.0 - s;
                    (1.5 * u * u, -1.5 * u / s)
                }
            }),
            Kernel::SoftObject { .. } => each(q, |q| {
                let f = 1.0 + q * (-22.0 / 9.0 + q * (17.0 / 9.0 - 4.0 / 9.0 * q));
                let d = -22.0 / 9.0 + q * (34.0 / 9.0 - 12.0 / 9.0 * q);
                (f, d)
            }),
            Kernel::Rational { d, .. } => each(q, |q| {
                let u = 1.0 - q;
                let w = 1.0 + d * q;
                (u * u / w, -u * (2.0 * w + d * u) / (w * w))
            }),
            Kernel::Quartic { .. } => each(q, |q| {
                let u = 1.0 - q;
                (u * u, -2.0 * u)
            }),
        }
    }

    /// Value range, `max |F'|` and `max |F''|` over `q in [q0, q1]`
    /// (`q0 <= q1`, any range; the part beyond 1 contributes zeros). Every
    /// kernel is decreasing in `q`, and `|F'|`, `|F''|` are decreasing too
    /// except where noted, so most bounds are values at the ends.
    pub fn bounds(&self, q0: f64, q1: f64) -> KernelBounds {
        let q0 = q0.max(0.0);
        if q0 >= 1.0 {
            return KernelBounds {
                f_min: 0.0,
                f_max: 0.0,
                d1: 0.0,
                d2: 0.0,
            };
        }
        let (f_min, f_max) = self.value_range(q0, q1);
        let q1 = q1.min(1.0);
        let (d1, d2) = match *self {
            Kernel::InverseSquare { radius } => {
                let q = q0.max(INVERSE_SQUARE_Q_MIN);
                let k = 1.0 / (radius * radius);
                (k * (1.0 / (q * q) - 1.0), k * 2.0 / (q * q * q))
            }
            Kernel::Gaussian { b, cutoff } => {
                let beta = Self::beta(b, cutoff);
                let e = (-beta * q0).exp();
                (beta * (e - cutoff), beta * beta * e)
            }
            Kernel::Wyvill { .. } => {
                // |F'| = 3 on the inner piece, 3/2 (1-√q)/√q (decreasing,
                // 3 at q = 1/9) beyond; F'' = 0 inside, 3/4 q^{-3/2} beyond.
                let d1 = if q0 <= 1.0 / 9.0 {
                    3.0
                } else {
                    self.eval(q0).1.abs()
                };
                let d2 = if q1 <= 1.0 / 9.0 {
                    0.0
                } else {
                    let q = q0.max(1.0 / 9.0);
                    0.75 / (q * q.sqrt())
                };
                (d1, d2)
            }
            Kernel::SoftObject { .. } => {
                // |F'| = 2/9 (11 - 17q + 6q²) and F'' = 34/9 - 24/9 q are
                // positive and decreasing on [0, 1].
                (self.eval(q0).1.abs(), 34.0 / 9.0 - 24.0 / 9.0 * q0)
            }
            Kernel::Rational { d, .. } => {
                // Interval bounds: u = 1-q, w = 1+dq; |F'| = u(2 + d + dq)/w²,
                // F'' = 2 (w² + d u (2w + du)) / w³ (both positive).
                let (u_hi, w_lo, w_hi) = (1.0 - q0, 1.0 + d * q0, 1.0 + d * q1);
                let d1 = u_hi * (2.0 + d + d * q1) / (w_lo * w_lo);
                let n_hi = u_hi * (2.0 * w_hi + d * u_hi);
                let d2 = 2.0 * (w_hi * w_hi + d * n_hi) / (w_lo * w_lo * w_lo);
                (d1, d2)
            }
            Kernel::Quartic { .. } => (2.0 * (1.0 - q0), 2.0),
        };
        KernelBounds {
            f_min,
            f_max,
            d1: d1 * SLACK,
            d2: d2 * SLACK,
        }
    }

    /// `(F_min, F_max)` over `q in [q0, q1]` (`q0 <= q1`), widened for
    /// the rounding of `F`: the values at the ends, every kernel being
    /// decreasing in `q`.
    #[inline]
    pub fn value_range(&self, q0: f64, q1: f64) -> (f64, f64) {
        if q0 >= 1.0 {
            return (0.0, 0.0);
        }
        // (`eval` is 0 from `q = 1` on.)
        let [(f_min, _), (f_max, _)] = self.eval_at([q1, q0]);
        (f_min / SLACK, f_max * SLACK)
    }

    /// `F_max` over `q in [q0, 1]`, widened as in [`Kernel::value_range`].
    #[inline]
    pub fn value_max(&self, q0: f64) -> f64 {
        self.eval(q0).0 * SLACK
    }

    /// `F''(q)` (for tests of the bounds).
    pub fn second_derivative(&self, q: f64) -> f64 {
        let h = 1e-6 * (1.0 + q);
        (self.eval(q + h).1 - self.eval(q - h).1) / (2.0 * h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all() -> Vec<Kernel> {
        vec![
            Kernel::InverseSquare { radius: 1.5 },
            Kernel::Gaussian {
                b: 2.0,
                cutoff: 0.01,
            },
            Kernel::Wyvill { radius: 1.2 },
            Kernel::SoftObject { radius: 1.0 },
            Kernel::Rational {
                radius: 1.0,
                d: 100.0,
            },
            Kernel::Rational {
                radius: 1.0,
                d: 0.0,
            },
            Kernel::Quartic { radius: 2.0 },
        ]
    }

    #[test]
    fn zero_and_flat_at_the_cut_off_and_continuous() {
        for k in all() {
            let (f, d) = k.eval(1.0 - 1e-9);
            assert!(f.abs() < 1e-6 && d.abs() < 1e-3, "{k:?}: {f} {d}");
            // Derivative matches finite differences.
            for &q in &[0.05, 0.1, 0.2, 0.5, 0.9] {
                let h = 1e-7;
                let fd = (k.eval(q + h).0 - k.eval(q - h).0) / (2.0 * h);
                let d = k.eval(q).1;
                assert!(
                    (fd - d).abs() <= 1e-5 * (1.0 + d.abs()),
                    "{k:?} q={q}: {fd} vs {d}"
                );
            }
        }
    }

    #[test]
    fn bounds_enclose_samples() {
        for k in all() {
            for &(q0, q1) in &[
                (0.0, 1.0),
                (0.01, 0.3),
                (0.1, 0.12),
                (0.5, 2.0),
                (0.0, 0.05),
            ] {
                let b = k.bounds(q0, q1);
                for i in 0..=200 {
                    let q = q0 + (q1 - q0) * i as f64 / 200.0;
                    let (f, d) = k.eval(q);
                    assert!(f >= b.f_min - 1e-12 && f <= b.f_max + 1e-12, "{k:?} {q}");
                    assert!(d.abs() <= b.d1 + 1e-9, "{k:?} {q}: {d} > {}", b.d1);
                    if q > 1e-3 && q < 0.999 && (q - 1.0 / 9.0).abs() > 1e-4 {
                        let d2 = k.second_derivative(q);
                        assert!(
                            d2.abs() <= b.d2 * 1.001 + 1e-6,
                            "{k:?} {q}: {d2} > {}",
                            b.d2
                        );
                    }
                }
            }
        }
    }
}
