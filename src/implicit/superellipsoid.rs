//! The superellipsoid with a dedicated ray intersector, in both forms:
//!
//! - `exponents p q r`: `F = |x/a|^p + |y/b|^q + |z/c|^r - 1`;
//! - Barr's `shape e n` (POV-Ray's `superellipsoid { <e, n> }`):
//!   `F = (|x/a|^(2/e) + |y/b|^(2/e))^(e/n) + |z/c|^(2/n) - 1`.
//!
//! Both are `S - 1` with `S = (X^px + Y^py)^k + Z^pz`, `X = |x/a|` etc.
//! (`k = 1` for the first form), so one evaluator serves both.
//!
//! ## Why the root search can be certified with tangents and chords
//!
//! Along a ray each `X(t)` is `|linear|`. When every exponent is `>= 1`
//! (Barr: `2/e >= 1` and `2/n >= 1`), `G = S^(1/m) - 1` with `m` the
//! smallest exponent (Barr: `m = 2/n`) is **convex** along the whole ray:
//! `S^(1/m)` is the `m`-norm of the convex functions `X^(p/m)` (Barr: the
//! `2/n`-norm of `(N, Z)`, `N` the `2/e`-norm of `(X, Y)`), and a norm of
//! non-negative convex functions is convex. When every exponent is `<= 1`
//! the same `G` (now `m` the largest exponent) is **concave** on every piece
//! of the ray where no coordinate changes sign (power means of order `<= 1`
//! are concave and increasing on the positive orthant); the ray is split at
//! the `t` where `x`, `y` or `z` is 0, the cusps. `G` has the zero set of
//! `F`, and is nearly linear along a ray (homogeneous of degree 1 for equal
//! exponents), which is what makes Newton fast on it where Newton on `F`
//! crawls (`|x|^40` is flat, then a wall).
//!
//! On a piece `[lo, hi]` let `φ = ±G` with `φ(lo) > 0` (the sign of `G` at
//! the start: outside or inside). Then
//!
//! - `φ` concave: its minimum over the piece is at an end, so `φ(hi) > 0`
//!   proves there is no root, and `φ(hi) < 0` that there is exactly one;
//! - `φ` convex: every tangent is a lower bound. The Newton step from `lo`
//!   lands where the tangent meets 0, so no root is skipped; a tangent
//!   slope `>= 0`, or tangents at both ends meeting above 0, prove there is
//!   none. Grazing rays converge to the minimum and end either proved
//!   missing or within the rounding band of `G = 0` (a touch, a hit).
//!
//! Every decision uses `G` minus its error bound ([`Eval::eg`]: point
//! rounding, libm `pow` at most 1 ulp, the sums) and slopes widened by their
//! bound ([`Eval::ed`]), so the proofs hold for the computed numbers. Once a
//! sign change is bracketed, Newton from the tangent side (it converges
//! monotonically) with the secant on the other side refines it.
//!
//! Mixed exponents (some below 1, some above: neither convex nor concave)
//! are left to the generic interval root isolation over the tape of
//! [`super::superquadric`], which is certified for any function.

use std::sync::Arc;

use super::power::Power;
use super::solve::min_width;
use super::superquadric;
use super::surface::ImplicitSurface;
use crate::math::float::{gamma, UNIT_ROUNDOFF};
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::raypoly::{hit_error, Eval as HitEval};
use crate::shapes::{Crossing, RootSurface, Shape, SurfaceHit};

const U: f64 = UNIT_ROUNDOFF;

/// Iterations of one walk or refinement: far more than a root needs (a
/// handful), enough for a ray grazing a near-flat face.
const MAX_STEPS: u32 = 200;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Curvature {
    Convex,
    Concave,
}

#[derive(Clone, Debug)]
enum Search {
    /// `G` convex or concave (see the module doc): the dedicated search.
    Dedicated { curvature: Curvature, inv_m: f64 },
    /// Mixed exponents: the generic solver over the tape.
    Tape(Arc<ImplicitSurface>),
}

#[derive(Clone, Debug)]
pub struct Superellipsoid {
    radii: DVec3,
    inv_radii: DVec3,
    /// `px, py, pz` and `k` of `S = (X^px + Y^py)^k + Z^pz`.
    p: [f64; 3],
    k: f64,
    /// The same as [`Power`]s, and the `1/m` of `G = S^(1/m) - 1`.
    pw: [Power; 3],
    pk: Power,
    pm: Power,
    /// Relative rounding bound of the computed `S` at an exact point.
    rel_s: f64,
    bounds: Aabb,
    search: Search,
}

/// `G` on the ray at one `t`, with the bounds its decisions need.
#[derive(Clone, Copy, Debug)]
struct Eval {
    g: f64,
    /// `G'(t)`; NaN where it is infinite or undefined (a cusp).
    dg: f64,
    /// Bound on `|computed g - exact G(exact ray point)|`, the rounding of
    /// the point `o + t d` included: what the proofs of "no root" use.
    eg: f64,
    /// Bound on `|computed g - exact G(computed point)|`: the rounding band
    /// of the surface at the point itself, what "on the surface" and the
    /// signs of a bracket use (as the tape solver's touch test does). Near
    /// a cusp of `|x|^0.01` the point's rounding alone spans most of `G`'s
    /// range, which must not turn every ray near an axis into a hit.
    eb: f64,
    /// Bound on the error of `dg`.
    ed: f64,
}

/// The ray in the unit-radius frame: `u_i(t) = o_i + t d_i`.
struct Local {
    o: [f64; 3],
    d: [f64; 3],
}

/// Error bound of `v = b^p` computed by `pw` (its own relative error
/// [`Power::rel`]) from a base `b >= 0` known to `± e`: first order
/// `2 p (e / b) v` while `p e / b <= 1/2` and `e / b <= 1/2` (then
/// `|(1 ± δ)^p - 1| <= 2 p δ` for every `p > 0`); otherwise the whole range
/// `[0, (b + e)^p]`.
#[inline]
fn pow_err(b: f64, e: f64, pw: &Power, v: f64) -> f64 {
    let p = pw.p;
    if e == 0.0 {
        return pw.rel * v;
    }
    let rel = e / b;
    if rel <= 0.5 && p * rel <= 0.5 {
        v * (2.0 * p * rel + pw.rel)
    } else {
        (b + e).powf(p) * (1.0 + 2.0 * U)
    }
}

/// The factor `d(b^k)/db = k v / b` of the chain rule at `v = b^k`, and its
/// error bound for a base known to `± e`: `b^(k-1)` moves by `|k - 1| e / b`
/// relative (twice that covers the second order while it is `<= 1/4`), and
/// the two products and the division round. Beyond that: unbounded.
#[inline]
fn chain_factor(k: f64, v: f64, b: f64, e: f64) -> (f64, f64) {
    let c = k * v / b;
    let rel = (k - 1.0).abs() * e / b;
    let ec = if rel <= 0.25 {
        c * (2.0 * rel + 6.0 * U)
    } else {
        f64::INFINITY
    };
    (c, ec)
}

/// How a root was reached.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Crossing {
        entering: bool,
    },
    /// `G` reaches its rounding band without a proven sign change.
    Touch,
}

#[derive(Clone, Copy, Debug)]
struct Root {
    t: f64,
    kind: Kind,
}

impl Superellipsoid {
    /// `|x/a|^p + |y/b|^q + |z/c|^r = 1`.
    pub fn new(radii: DVec3, p: DVec3) -> Self {
        let tape = || superquadric::superellipsoid(radii, p);
        Self::build(radii, p.to_array(), 1.0, p.to_array(), tape)
    }

    /// Barr's form `(|x/a|^(2/e) + |y/b|^(2/e))^(e/n) + |z/c|^(2/n) = 1`.
    pub fn barr(radii: DVec3, e: f64, n: f64) -> Self {
        let (s, w) = (2.0 / e, 2.0 / n);
        // The exponents along x and y are `s k = w` at the origin of the
        // inner sum and `s` inside it: both decide the curvature.
        let tape = || superquadric::superellipsoid_en(radii, e, n);
        Self::build(radii, [s, s, w], e / n, [s, w, w], tape)
    }

    fn build(
        radii: DVec3,
        p: [f64; 3],
        k: f64,
        shape_exponents: [f64; 3],
        tape: impl FnOnce() -> ImplicitSurface,
    ) -> Self {
        let lo = shape_exponents
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let hi = shape_exponents.iter().copied().fold(0.0, f64::max);
        // For `k = 1`, `m` is the smallest (convex) or largest (concave)
        // exponent; for Barr's form it is `2/n` either way (module doc).
        let barr_m = shape_exponents[2];
        let search = if lo >= 1.0 {
            Search::Dedicated {
                curvature: Curvature::Convex,
                inv_m: 1.0 / if k == 1.0 { lo } else { barr_m },
            }
        } else if hi <= 1.0 {
            Search::Dedicated {
                curvature: Curvature::Concave,
                inv_m: 1.0 / if k == 1.0 { hi } else { barr_m },
            }
        } else {
            Search::Tape(Arc::new(tape()))
        };
        let inv_m = match search {
            Search::Dedicated { inv_m, .. } => inv_m,
            Search::Tape(_) => 1.0,
        };
        let (pw, pk) = (p.map(Power::new), Power::new(k));
        // Each term within its power's bound, one rounding for `X^px +
        // Y^py`, which the inner power amplifies `k`-fold, and one for `+ Z^pz`
        // (a 1 % margin over the first-order bound).
        let rel_xy = pw[0].rel.max(pw[1].rel) + U;
        let rel_h = if k == 1.0 {
            rel_xy
        } else {
            k * rel_xy + pk.rel
        };
        let rel_s = 1.01 * (rel_h.max(pw[2].rel) + U);
        Self {
            radii,
            inv_radii: radii.recip(),
            p,
            k,
            pw,
            pk,
            pm: Power::new(inv_m),
            rel_s,
            // Strictly around the zero set (see `superquadric::padded`).
            bounds: Aabb::new(-radii, radii).padded(1e-9, 0.0),
            search,
        }
    }

    pub fn radii(&self) -> DVec3 {
        self.radii
    }

    /// Whether the dedicated search serves these exponents (else the tape).
    pub fn is_dedicated(&self) -> bool {
        matches!(self.search, Search::Dedicated { .. })
    }

    /// `F(p) = S - 1`, negative inside.
    pub fn value(&self, p: DVec3) -> f64 {
        let u = p * self.inv_radii;
        let t = [0, 1, 2].map(|i| self.pw[i].of(u[i].abs()));
        self.inner(t[0] + t[1]) + t[2] - 1.0
    }

    #[inline]
    fn inner(&self, sum: f64) -> f64 {
        self.pk.of(sum)
    }

    /// `F` at `p` with its rounding bound and the analytic gradient of `F`
    /// (infinite components at cusps are replaced by the cusp's direction).
    fn hit_eval(&self, p: DVec3) -> HitEval {
        let u = p * self.inv_radii;
        let mut t = [0.0; 3];
        let mut g = [0.0; 3];
        for i in 0..3 {
            let x = u[i].abs();
            t[i] = self.pw[i].of(x);
            // d/dx |x/a|^p = p |u|^p / u / a.
            g[i] = if u[i] != 0.0 {
                self.p[i] * t[i] / u[i] * self.inv_radii[i]
            } else if self.p[i] > 1.0 {
                0.0
            } else {
                f64::NAN
            };
        }
        let sum = t[0] + t[1];
        let h = self.inner(sum);
        if self.k != 1.0 {
            let dh = if sum > 0.0 { self.k * h / sum } else { 0.0 };
            g[0] *= dh;
            g[1] *= dh;
        }
        let f = h + t[2] - 1.0;
        let mut grad = DVec3::from_array(g);
        if !grad.is_finite() {
            // A cusp (an exponent below 1 on an axis plane): the normal is
            // the limit along the infinite components, by side.
            grad = DVec3::from_array([0, 1, 2].map(|i| {
                if g[i].is_finite() {
                    0.0
                } else {
                    u[i].signum()
                }
            }));
            if grad == DVec3::ZERO || !grad.is_finite() {
                grad = p;
            }
        }
        // The rounding of `S` (`rel_s`) and of `- 1`; and the
        // rounding of `p / a` (one ulp per coordinate) through the gradient.
        let scaled = (DVec3::from_array(g) * p).abs();
        let from_point = if scaled.is_finite() {
            gamma(2) * scaled.element_sum()
        } else {
            0.0
        };
        HitEval {
            f,
            f_bound: (self.rel_s + gamma(2)) * (h + t[2] + 1.0) + from_point,
            grad,
        }
    }

    /// `G`, `G'` and their error bounds at `t`; `zero` names an axis whose
    /// coordinate is exactly 0 there (a split point: evaluating the rounded
    /// `o + t d` would put a cusp of `|x|^0.01` far above its true value).
    #[inline]
    fn eval(&self, r: &Local, t: f64, zero: usize, inv_m: f64, convex: bool) -> Eval {
        let mut tv = [0.0; 3];
        let mut dv = [0.0; 3];
        let mut et = [0.0; 3];
        let mut ed = [0.0; 3];
        for i in 0..3 {
            let p = self.p[i];
            let (u, eu) = if i == zero {
                (0.0, 0.0)
            } else {
                let td = t * r.d[i];
                // One rounding each for `o / a`, `t d` and the sum.
                (r.o[i] + td, 3.0 * U * (r.o[i].abs() + td.abs()))
            };
            let x = u.abs();
            let v = self.pw[i].of(x);
            tv[i] = v;
            et[i] = pow_err(x, eu, &self.pw[i], v);
            if u != 0.0 {
                let dt = p * v / u * r.d[i];
                dv[i] = dt;
                // |x|^(p-1) moves by |p - 1| (eu / x) relative, to first order.
                let rel = (p - 1.0).abs() * eu / x;
                ed[i] = if rel <= 0.25 {
                    dt.abs() * (2.0 * rel + 6.0 * U)
                } else {
                    f64::INFINITY
                };
            } else if p > 1.0 || convex {
                // The minimum of a convex term: 0 is a subgradient. (On a
                // concave piece `|x|^1` has a one-sided slope at its end,
                // which 0 is not: left undefined like a cusp.)
                dv[i] = 0.0;
                ed[i] = if eu == 0.0 || p > 1.0 {
                    0.0
                } else {
                    r.d[i].abs()
                };
            } else {
                dv[i] = f64::NAN;
                ed[i] = f64::INFINITY;
            }
        }
        let sum = tv[0] + tv[1];
        let (h, dh, eh, edh) = if self.k == 1.0 {
            (
                sum,
                dv[0] + dv[1],
                et[0] + et[1] + U * sum,
                ed[0] + ed[1] + U * (dv[0].abs() + dv[1].abs()),
            )
        } else {
            let es = et[0] + et[1] + U * sum;
            let h = self.pk.of(sum);
            let eh = pow_err(sum, es, &self.pk, h);
            let ds = dv[0] + dv[1];
            let (dh, edh) = if sum > 0.0 {
                let (c, ec) = chain_factor(self.k, h, sum, es);
                (
                    c * ds,
                    c * (ed[0] + ed[1] + U * (dv[0].abs() + dv[1].abs())) + ec * ds.abs(),
                )
            } else if convex {
                (0.0, 0.0)
            } else {
                (f64::NAN, f64::INFINITY)
            };
            (h, dh, eh, edh)
        };
        let s = h + tv[2];
        let ds = dh + dv[2];
        let es = eh + et[2] + U * s;
        let eds = edh + ed[2] + U * ds.abs();
        // Without the point's rounding (see `rel_s`).
        let rel_s = self.rel_s;
        if inv_m == 1.0 {
            return Eval {
                g: s - 1.0,
                dg: ds,
                eg: es + U * s,
                eb: s * rel_s + U * (s + 1.0),
                ed: eds,
            };
        }
        if s == 0.0 {
            return Eval {
                g: -1.0,
                dg: 0.0,
                eg: U,
                eb: U,
                ed: 0.0,
            };
        }
        let root = self.pm.of(s);
        let (c, ec) = chain_factor(inv_m, root, s, es);
        Eval {
            g: root - 1.0,
            dg: c * ds,
            eg: pow_err(s, es, &self.pm, root) + U * (root + 1.0),
            eb: root * (1.01 * inv_m * rel_s + self.pm.rel) + U * (root + 1.0),
            ed: c * eds + ec * ds.abs(),
        }
    }

    fn local(&self, ray: &Ray) -> Local {
        let o = ray.origin * self.inv_radii;
        let d = ray.dir * self.inv_radii;
        Local {
            o: o.to_array(),
            d: d.to_array(),
        }
    }

    /// The roots in `[t_min, t_max]` in increasing `t`, handed to `emit`
    /// until it returns `true` (stop); also returns the floor `dt_min`.
    fn roots(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        curvature: Curvature,
        inv_m: f64,
        emit: &mut impl FnMut(Root, f64) -> bool,
    ) {
        let Some((a, b)) = self.bounds.ray_range(ray, t_min, t_max) else {
            return;
        };
        if !(a <= b) || !a.is_finite() || !b.is_finite() {
            return;
        }
        let r = self.local(ray);
        let dt_min = min_width(
            ray.origin.abs().max_element(),
            ray.dir.abs().max_element(),
            a.abs().max(b.abs()),
            self.radii.max_element(),
        );
        let convex = curvature == Curvature::Convex;
        // Split points: where a coordinate is 0 (concave pieces only).
        let mut cuts = [(0.0, 3usize); 4];
        let mut n = 0;
        if !convex {
            for i in 0..3 {
                if r.d[i] != 0.0 {
                    let t = -r.o[i] / r.d[i];
                    if t > a && t < b {
                        cuts[n] = (t, i);
                        n += 1;
                    }
                }
            }
            cuts[..n].sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
        }
        cuts[n] = (b, 3);
        n += 1;
        let w = Walker {
            s: self,
            r: &r,
            inv_m,
            convex,
            dt_min,
        };
        let mut lo = a;
        let mut elo = w.eval(a, 3);
        // A search that starts on the surface counts as starting outside
        // unless `G < 0` there (the convention of `contains`).
        let mut sigma = if elo.g < 0.0 { -1.0 } else { 1.0 };
        let emit = &mut |r: Root| emit(r, dt_min);
        for &(hi, axis) in &cuts[..n] {
            let ehi = w.eval(hi, axis);
            if w.piece(lo, elo, hi, ehi, &mut sigma, emit) {
                return;
            }
            (lo, elo) = (hi, ehi);
        }
    }
}

/// The search on one ray: the evaluator and the constants of the walk.
struct Walker<'a> {
    s: &'a Superellipsoid,
    r: &'a Local,
    inv_m: f64,
    convex: bool,
    dt_min: f64,
}

/// What a step of the search leads to.
enum Step {
    /// `emit` asked to stop.
    Stop,
    /// No more roots on the piece.
    Done,
    /// Go on from `t` (`G` of proven sign there, or in the band again).
    Resume(f64, Eval),
}

impl Walker<'_> {
    #[inline]
    fn eval(&self, t: f64, zero: usize) -> Eval {
        self.s.eval(self.r, t, zero, self.inv_m, self.convex)
    }

    /// All roots on `[lo, hi]`, where `G` is convex or concave throughout;
    /// true when `emit` asked to stop. `sigma` is the sign of `G` at the
    /// last point where it was proven (+1 outside), carried across pieces.
    fn piece(
        &self,
        mut lo: f64,
        mut elo: Eval,
        hi: f64,
        ehi: Eval,
        sigma: &mut f64,
        emit: &mut impl FnMut(Root) -> bool,
    ) -> bool {
        for _ in 0..MAX_STEPS {
            let step = if elo.g.abs() <= elo.eb {
                // Within the rounding band of the surface.
                self.at_surface(*sigma, lo, elo, hi, ehi, emit)
            } else {
                // φ = σ G with φ(lo) > 0; its curvature flips with σ.
                *sigma = if elo.g > 0.0 { 1.0 } else { -1.0 };
                if self.convex == (*sigma > 0.0) {
                    self.walk_convex(*sigma, lo, elo, hi, ehi, emit)
                } else {
                    self.walk_concave(*sigma, lo, elo, hi, ehi, emit)
                }
            };
            match step {
                Step::Stop => return true,
                Step::Done => return false,
                Step::Resume(t, e) => (lo, elo) = (t, e),
            }
        }
        false
    }

    /// `φ = σ G` concave on `[lo, hi]`, `φ(lo) > 0`: a root iff `φ(hi) <= 0`.
    fn walk_concave(
        &self,
        sigma: f64,
        lo: f64,
        elo: Eval,
        hi: f64,
        ehi: Eval,
        emit: &mut impl FnMut(Root) -> bool,
    ) -> Step {
        let phi_hi = sigma * ehi.g;
        if phi_hi > ehi.eb {
            Step::Done
        } else if phi_hi >= -ehi.eb {
            self.at_surface(sigma, hi, ehi, hi, ehi, emit)
        } else {
            self.bracketed(sigma, false, lo, elo, hi, ehi, emit)
        }
    }

    /// `φ = σ G` convex on `[lo, hi]`, `φ(lo) > 0`: Newton from `lo` with the
    /// tangent proofs of the module doc.
    fn walk_convex(
        &self,
        sigma: f64,
        mut lo: f64,
        mut elo: Eval,
        mut hi: f64,
        mut ehi: Eval,
        emit: &mut impl FnMut(Root) -> bool,
    ) -> Step {
        for _ in 0..MAX_STEPS {
            let phi_hi = sigma * ehi.g;
            if phi_hi < -ehi.eb {
                return self.bracketed(sigma, true, lo, elo, hi, ehi, emit);
            }
            // Lower bounds: the tangent lines moved down by the value bound
            // and steepened by the slope bound.
            let (vlo, slo) = (sigma * elo.g - elo.eg, sigma * elo.dg - elo.ed);
            let (vhi, shi) = (phi_hi - ehi.eg, sigma * ehi.dg + ehi.ed);
            let lo_ok = slo.is_finite();
            if lo_ok && slo >= 0.0 {
                return Step::Done;
            }
            if shi.is_finite() && vhi > 0.0 {
                if shi <= 0.0 {
                    return Step::Done;
                }
                if lo_ok {
                    // Where the two tangents meet, and their value there.
                    let tc = (vhi - vlo + slo * lo - shi * hi) / (slo - shi);
                    let vc = vlo + slo * (tc - lo);
                    if vc > 4.0 * U * (vlo.abs() + vhi.abs()) {
                        return Step::Done;
                    }
                }
            }
            let x = if lo_ok {
                // Within the point's rounding of the surface the proof
                // bound is spent; the band of the computed point (what the
                // tape solver's touch test trusts) still gives a step.
                let v = if vlo > 0.0 {
                    vlo
                } else {
                    sigma * elo.g - elo.eb
                };
                let x = lo + v / -slo;
                if !(x < hi) {
                    // The tangent stays positive up to `hi`.
                    if phi_hi > ehi.eb {
                        return Step::Done;
                    }
                    return self.at_surface(sigma, hi, ehi, hi, ehi, emit);
                }
                if x - lo < 0.25 * self.dt_min {
                    // The proven step is below what t resolves (the point's
                    // own rounding covers the surface): step by the floor
                    // of the interval solver instead.
                    (lo + 0.5 * self.dt_min).min(hi)
                } else {
                    x
                }
            } else {
                0.5 * (lo + hi)
            };
            let ex = self.eval(x, 3);
            let phi_x = sigma * ex.g;
            if phi_x < -ex.eb {
                return self.bracketed(sigma, true, lo, elo, x, ex, emit);
            }
            if phi_x <= ex.eb {
                return self.at_surface(sigma, x, ex, hi, ehi, emit);
            }
            if lo_ok {
                (lo, elo) = (x, ex);
                continue;
            }
            // A bisection point (the tangent at `lo` is vertical, a cusp):
            // its tangent tells which side is free of roots.
            let (down, up) = (sigma * ex.dg - ex.ed, sigma * ex.dg + ex.ed);
            if down > 0.0 {
                // φ increases from x on: nothing beyond.
                (hi, ehi) = (x, ex);
            } else {
                // `up <= 0`: φ >= φ(x) > 0 before x. Otherwise x is next to
                // the minimum, or (non-finite slope) within rounding of the
                // cusp: Newton goes on from there.
                let _ = up;
                (lo, elo) = (x, ex);
            }
        }
        Step::Done
    }

    /// A proven sign change of `φ = σ G` in `[lo, hi]` (`φ(lo) > 0 > φ(hi)`,
    /// one root as `φ` is convex (`tangent_lo`) or concave): refined, emitted,
    /// and the search resumes past it.
    #[allow(clippy::too_many_arguments)]
    fn bracketed(
        &self,
        sigma: f64,
        tangent_lo: bool,
        mut lo: f64,
        mut elo: Eval,
        mut hi: f64,
        mut ehi: Eval,
        emit: &mut impl FnMut(Root) -> bool,
    ) -> Step {
        // The bracket holds one root, so past it up to the last point of
        // proven opposite sign there is none.
        let mut past = (hi, ehi);
        let mut t = if tangent_lo { lo } else { hi };
        let mut width = f64::INFINITY;
        for i in 0..MAX_STEPS {
            if hi - lo <= self.dt_min {
                t = 0.5 * (lo + hi);
                break;
            }
            // Newton from the side whose tangent does not overshoot, else
            // the secant, else bisection; and bisection after a step that
            // did not halve the bracket (Newton crawls next to a cusp,
            // where the tangent is nearly vertical).
            let slow = hi - lo > 0.5 * width;
            width = hi - lo;
            let (x0, e0) = if tangent_lo { (lo, elo) } else { (hi, ehi) };
            let mut x = if slow && i > 1 {
                0.5 * (lo + hi)
            } else {
                x0 - e0.g / e0.dg
            };
            if !(x > lo && x < hi) {
                x = lo + (hi - lo) * (elo.g / (elo.g - ehi.g));
                if !(x > lo && x < hi) {
                    x = 0.5 * (lo + hi);
                }
            }
            // A step that would creep along an end: half the floor instead.
            if (x - lo).min(hi - x) < 0.25 * self.dt_min {
                x = if x - lo < hi - x {
                    lo + 0.5 * self.dt_min
                } else {
                    hi - 0.5 * self.dt_min
                };
            }
            let ex = self.eval(x, 3);
            t = x;
            let phi = sigma * ex.g;
            if phi > 0.0 {
                (lo, elo) = (x, ex);
            } else {
                (hi, ehi) = (x, ex);
                if phi < -ex.eb {
                    past = (x, ex);
                }
            }
            if ex.g.abs() <= ex.eb {
                break;
            }
        }
        let root = Root {
            t,
            kind: Kind::Crossing {
                entering: sigma > 0.0,
            },
        };
        if emit(root) {
            return Step::Stop;
        }
        Step::Resume(past.0, past.1)
    }

    /// `G` is within its rounding band at `x` (`sigma`: its last proven
    /// sign before). The first-hit search takes `x` as the hit (a touch, or
    /// a crossing within rounding); for CSG a probe just past the band tells
    /// a crossing (proven opposite sign) from a touch.
    fn at_surface(
        &self,
        sigma: f64,
        x: f64,
        ex: Eval,
        hi: f64,
        ehi: Eval,
        emit: &mut impl FnMut(Root) -> bool,
    ) -> Step {
        // Far enough for the slope to clear the band, at least the floor.
        let slope = ex.dg.abs();
        let reach = if slope > 0.0 && slope.is_finite() {
            4.0 * (ex.eb + ex.g.abs()) / slope
        } else {
            0.0
        };
        let x2 = (x + reach.max(self.dt_min)).min(hi);
        let e2 = if x2 >= hi { ehi } else { self.eval(x2, 3) };
        let kind = if x2 > x && sigma * e2.g < -e2.eb {
            Kind::Crossing {
                entering: sigma > 0.0,
            }
        } else {
            Kind::Touch
        };
        if emit(Root { t: x, kind }) {
            Step::Stop
        } else if x2 > x {
            Step::Resume(x2, e2)
        } else {
            Step::Done
        }
    }
}

impl RootSurface for Superellipsoid {
    const KIND: &'static str = "superellipsoid";

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn nearest_root(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        match &self.search {
            Search::Dedicated { curvature, inv_m } => {
                let mut first = None;
                self.roots(ray, t_min, t_max, *curvature, *inv_m, &mut |r, _| {
                    first = Some(r.t.clamp(t_min, t_max));
                    true
                });
                first
            }
            Search::Tape(s) => s.intersect(ray, t_min, t_max).map(|h| h.t),
        }
    }

    fn hit_at(&self, ray: &Ray, t: f64) -> SurfaceHit {
        let p = ray.at(t);
        let e = self.hit_eval(p);
        let error = hit_error(&e, ray, t, 2.0 * self.radii.length());
        SurfaceHit::new(t, e.grad, error)
    }

    fn crossings(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<Crossing>) {
        match &self.search {
            Search::Dedicated { curvature, inv_m } => {
                // A crossing within the floor `dt_min` of the previous one,
                // the other way, cancels it: a plate or needle thinner than
                // what `t` resolves (`|x|^0.01` is below 1/2 only for
                // `|x| < 1e-30`), or the sign noise of `G` from one ulp to
                // the next beside such a cusp. One the same way as the last
                // is that noise too. So the crossings alternate.
                let start = out.len();
                self.roots(ray, t_min, t_max, *curvature, *inv_m, &mut |r, dt_min| {
                    let Kind::Crossing { entering } = r.kind else {
                        return false;
                    };
                    if let Some(last) = out[start..].last() {
                        if last.entering == entering {
                            return false;
                        }
                        if r.t < last.hit.t + dt_min {
                            out.pop();
                            return false;
                        }
                    }
                    out.push(Crossing {
                        hit: self.hit_at(ray, r.t),
                        entering,
                    });
                    false
                });
            }
            Search::Tape(s) => {
                let start = out.len();
                let _ = s.crossings(ray, t_min, t_max, out);
                for c in &mut out[start..] {
                    c.hit = self.hit_at(ray, c.hit.t);
                }
            }
        }
    }

    fn contains(&self, p: DVec3) -> bool {
        self.bounds.contains(p) && self.value(p) < 0.0
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self)
            + match &self.search {
                Search::Tape(s) => s.memory_bytes(),
                Search::Dedicated { .. } => 0,
            }
    }
}
