//! `x^p` for `x >= 0` and a fixed `p > 0`, computed the cheapest way its
//! exponent allows, with the bound on its relative rounding error that the
//! superellipsoid's sign decisions use. Barr's shapes with round parameters
//! (`<0.25, 0.25>`: `x^8` and the 8th root; `<2, 0.5>`: `x^4` and the 4th
//! root) then never call libm's `pow`, which costs about 130 instructions.

use crate::math::float::{gamma, UNIT_ROUNDOFF};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    One,
    /// `x^n`, `2 <= n <= 16`, by repeated squaring.
    Int(i32),
    /// `x^(1/2^k)`, `1 <= k <= 4`, by `k` square roots.
    Roots(u32),
    /// libm's `pow`.
    General,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Power {
    pub p: f64,
    kind: Kind,
    /// Bound on `|computed - exact| / exact` for an exact `x`: `gamma(n-1)`
    /// for `n - 1` products (any evaluation order of an `n`-fold product);
    /// `2u` for square roots (each correctly rounded, and each halves the
    /// relative error it is given: `u (1 + 1/2 + 1/4 + ...)`); `2u` for
    /// glibc's `pow` (documented below 1 ulp).
    pub rel: f64,
}

impl Power {
    pub fn new(p: f64) -> Self {
        let (kind, rel) = if p == 1.0 {
            (Kind::One, 0.0)
        } else if p.fract() == 0.0 && (2.0..=16.0).contains(&p) {
            (Kind::Int(p as i32), gamma(p as usize - 1))
        } else if let Some(k) = (1..=4).find(|&k| p == 1.0 / (1u32 << k) as f64) {
            (Kind::Roots(k), 2.0 * UNIT_ROUNDOFF)
        } else {
            (Kind::General, 2.0 * UNIT_ROUNDOFF)
        };
        Self { p, kind, rel }
    }

    #[inline]
    pub fn of(&self, x: f64) -> f64 {
        match self.kind {
            Kind::One => x,
            Kind::Int(n) => x.powi(n),
            Kind::Roots(k) => (0..k).fold(x, |v, _| v.sqrt()),
            Kind::General => x.powf(self.p),
        }
    }

    /// Whether `x^p` is `x` (no work, no rounding).
    pub fn is_one(&self) -> bool {
        self.kind == Kind::One
    }
}
