//! Ray conditioning shared by all primitives.
//!
//! A ray `o + t d` hitting a primitive far from its origin gives
//! coefficients that are huge and cancel: the quartic of a torus seen from
//! 200 radii has `|c0| ~ 1e9` for roots near `t ~ 200`, and the roots lose
//! about `log10(cond)` digits before any solver runs. Moving the origin to
//! the bounding-box entry `t_enter` and rescaling `t` so the box is crossed
//! for `s in [0, 1]` makes the coefficients O(1) and the roots well scaled:
//!
//! `t = t_offset + t_scale * s`, with the ray `o' = o + t_offset d`,
//! `d' = t_scale d`.
//!
//! Best practice is to form the coefficients directly from `(o', d')`
//! ([`RayConditioning::ray`]); when only `p(t)` is at hand,
//! [`RayConditioning::condition`] applies the same map to the polynomial via
//! [`Poly::compose_affine`] (accurate, but it cannot recover digits the
//! coefficients of `p(t)` have already lost).

use super::{Poly, Roots};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayConditioning {
    pub t_offset: f64,
    pub t_scale: f64,
}

impl RayConditioning {
    /// Maps `[t_enter, t_exit]` onto `s in [0, 1]`. A degenerate or
    /// non-finite interval falls back to unit scale.
    pub fn from_interval(t_enter: f64, t_exit: f64) -> Self {
        let w = t_exit - t_enter;
        let t_scale = if w.is_finite() && w > 0.0 { w } else { 1.0 };
        let t_offset = if t_enter.is_finite() { t_enter } else { 0.0 };
        RayConditioning { t_offset, t_scale }
    }

    /// The conditioned ray `(o + t_offset d, t_scale d)`.
    pub fn ray(&self, origin: [f64; 3], dir: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        let mut o = origin;
        let mut d = dir;
        for i in 0..3 {
            o[i] = self.t_offset.mul_add(dir[i], origin[i]);
            d[i] = self.t_scale * dir[i];
        }
        (o, d)
    }

    #[inline]
    pub fn to_t(&self, s: f64) -> f64 {
        self.t_scale.mul_add(s, self.t_offset)
    }

    #[inline]
    pub fn to_s(&self, t: f64) -> f64 {
        (t - self.t_offset) / self.t_scale
    }

    /// The `s`-interval corresponding to `[t0, t1]`.
    pub fn s_interval(&self, t0: f64, t1: f64) -> (f64, f64) {
        (self.to_s(t0), self.to_s(t1))
    }

    /// `p(t)` re-expressed in `s`.
    pub fn condition(&self, p: &Poly) -> Poly {
        p.compose_affine(self.t_offset, self.t_scale)
    }

    /// Maps roots in `s` back to `t` (order is preserved: `t_scale > 0`).
    pub fn map_roots(&self, roots: &Roots) -> Roots {
        let mut out = Roots::new();
        for &s in roots.iter() {
            out.push(self.to_t(s));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roundtrip_and_condition() {
        let c = RayConditioning::from_interval(10.0, 14.0);
        assert_eq!(c.to_t(c.to_s(12.5)), 12.5);
        assert_eq!(c.s_interval(10.0, 14.0), (0.0, 1.0));
        let p = Poly::from_roots(&[11.0, 13.0]);
        let q = c.condition(&p);
        assert!(q.eval(0.25).abs() < 1e-12 && q.eval(0.75).abs() < 1e-12);
        let (o, d) = c.ray([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        assert_eq!((o[0], d[0]), (10.0, 4.0));
    }
}
