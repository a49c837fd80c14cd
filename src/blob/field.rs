//! One blob component (skeleton, kernel, weight) and the values the solver
//! needs from it along a ray: the point value with its derivative in `t`
//! and its gradient ([`PointVal`]), and enclosures of the value and of the
//! derivative over a ray segment ([`RangeVal`]).
//!
//! Enclosures over `t in [m - h, m + h]` (all from analytic constants, no
//! sampling): the distance range is `d(m) ± lip |dir| h`, hence a range of
//! `q`, hence kernel bounds `max|F'|`, `max|F''|` on it; with
//! `|q'| <= 2 d_max lip |dir| / R²` and `|q''| <= 2 lip² |dir|² / R²`,
//! `|g'| <= L1 = |a| max|F'| |q'|` and
//! `|g''| <= L2 = |a| (max|F''| |q'|² + max|F'| |q''|)`. The value lies in
//! `g(m) ± L1 h` and in `a [F_min, F_max]`; the derivative in `g'(m) ± L2 h`
//! and in `±L1`. These are the local Lipschitz bounds of segment tracing
//! (Galin et al. 2020), per component and per segment.

use std::cell::RefCell;
use std::sync::Arc;

use crate::blob::chord::Chord;
use crate::blob::kernel::Kernel;
use crate::blob::skeleton::{Similarity, Skeleton};
use crate::implicit::dual::Dual;
use crate::implicit::parse::{self, Expr};
use crate::implicit::{Interval, Tape, TapeBuilder};
use crate::math::{Aabb, DVec3, Ray};

/// A closed interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iv {
    pub lo: f64,
    pub hi: f64,
}

impl Iv {
    pub const ZERO: Iv = Iv { lo: 0.0, hi: 0.0 };

    pub fn new(lo: f64, hi: f64) -> Self {
        Iv { lo, hi }
    }

    pub fn around(m: f64, r: f64) -> Self {
        Iv {
            lo: m - r,
            hi: m + r,
        }
    }

    /// The overlap (never empty: a valid enclosure intersected with
    /// another valid one; rounding could make them miss by ulps, then the
    /// hull of the two nearest ends is kept).
    pub fn meet(self, o: Iv) -> Iv {
        let (lo, hi) = (self.lo.max(o.lo), self.hi.min(o.hi));
        if lo <= hi {
            Iv { lo, hi }
        } else {
            Iv { lo: hi, hi: lo }
        }
    }

    pub fn hull(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    pub fn plus(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo + o.lo,
            hi: self.hi + o.hi,
        }
    }

    pub fn scale(self, w: f64) -> Iv {
        if w >= 0.0 {
            Iv {
                lo: self.lo * w,
                hi: self.hi * w,
            }
        } else {
            Iv {
                lo: self.hi * w,
                hi: self.lo * w,
            }
        }
    }

    pub fn contains_zero(&self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }
}

/// A field value at a point: value, derivative along the ray, gradient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointVal {
    pub v: f64,
    pub dv: f64,
    pub grad: DVec3,
    /// Sum of the magnitudes of the contributions (for error bounds).
    pub mag: f64,
}

/// Enclosures of the value and its derivative along the ray over a segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeVal {
    pub v: Iv,
    pub d: Iv,
}

/// What the blend operators need from a value type.
pub trait FieldVal: Copy {
    fn zero() -> Self;
    fn scaled(self, w: f64) -> Self;
    fn add(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    fn min(self, o: Self) -> Self;
    /// `c - self` (the complement used by blend difference).
    fn reflect(self, c: f64) -> Self;
}

impl FieldVal for PointVal {
    fn zero() -> Self {
        PointVal {
            v: 0.0,
            dv: 0.0,
            grad: DVec3::ZERO,
            mag: 0.0,
        }
    }
    fn scaled(self, w: f64) -> Self {
        PointVal {
            v: self.v * w,
            dv: self.dv * w,
            grad: self.grad * w,
            mag: self.mag * w.abs(),
        }
    }
    fn add(self, o: Self) -> Self {
        PointVal {
            v: self.v + o.v,
            dv: self.dv + o.dv,
            grad: self.grad + o.grad,
            mag: self.mag + o.mag,
        }
    }
    fn max(self, o: Self) -> Self {
        if o.v > self.v {
            o
        } else {
            self
        }
    }
    fn min(self, o: Self) -> Self {
        if o.v < self.v {
            o
        } else {
            self
        }
    }
    fn reflect(self, c: f64) -> Self {
        PointVal {
            v: c - self.v,
            dv: -self.dv,
            grad: -self.grad,
            mag: self.mag + c.abs(),
        }
    }
}

impl FieldVal for RangeVal {
    fn zero() -> Self {
        RangeVal {
            v: Iv::ZERO,
            d: Iv::ZERO,
        }
    }
    fn scaled(self, w: f64) -> Self {
        RangeVal {
            v: self.v.scale(w),
            d: self.d.scale(w),
        }
    }
    fn add(self, o: Self) -> Self {
        RangeVal {
            v: self.v.plus(o.v),
            d: self.d.plus(o.d),
        }
    }
    /// Where one operand dominates on the whole segment the result is that
    /// operand; otherwise the derivative enclosure is the hull (the max of
    /// functions whose derivatives share a sign is monotone the same way).
    fn max(self, o: Self) -> Self {
        if self.v.lo >= o.v.hi {
            self
        } else if o.v.lo >= self.v.hi {
            o
        } else {
            RangeVal {
                v: Iv::new(self.v.lo.max(o.v.lo), self.v.hi.max(o.v.hi)),
                d: self.d.hull(o.d),
            }
        }
    }
    fn min(self, o: Self) -> Self {
        if self.v.hi <= o.v.lo {
            self
        } else if o.v.hi <= self.v.lo {
            o
        } else {
            RangeVal {
                v: Iv::new(self.v.lo.min(o.v.lo), self.v.hi.min(o.v.hi)),
                d: self.d.hull(o.d),
            }
        }
    }
    fn reflect(self, c: f64) -> Self {
        RangeVal {
            v: Iv::new(c - self.v.hi, c - self.v.lo),
            d: Iv::new(-self.d.hi, -self.d.lo),
        }
    }
}

/// Value enclosures alone (the span cull).
impl FieldVal for Iv {
    fn zero() -> Self {
        Iv::ZERO
    }
    fn scaled(self, w: f64) -> Self {
        self.scale(w)
    }
    fn add(self, o: Self) -> Self {
        self.plus(o)
    }
    fn max(self, o: Self) -> Self {
        Iv::new(self.lo.max(o.lo), self.hi.max(o.hi))
    }
    fn min(self, o: Self) -> Self {
        Iv::new(self.lo.min(o.lo), self.hi.min(o.hi))
    }
    fn reflect(self, c: f64) -> Self {
        Iv::new(c - self.hi, c - self.lo)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub skeleton: Skeleton,
    pub kernel: Kernel,
    /// `a_i`, times the weights of the enclosing sum nodes when the tree is
    /// all sums (then the field is one flat sum).
    pub weight: f64,
    /// Tree node this component is an operand of, and its position there.
    pub parent: u32,
    pub position: u32,
    /// Material part of the blob hits dominated by this component get
    /// (see [`crate::shapes::SurfaceHit::part`]); 0: the blob's material.
    pub part: u32,
    /// A general implicit leaf instead of skeleton and kernel.
    pub implicit: Option<Arc<ImplicitLeaf>>,
    pub(crate) inv_r2: f64,
    pub(crate) lip: f64,
}

impl Component {
    pub fn new(skeleton: Skeleton, kernel: Kernel, weight: f64) -> Self {
        let r = kernel.radius();
        let lip = skeleton.lip();
        Component {
            skeleton,
            kernel,
            weight,
            parent: 0,
            position: 0,
            part: 0,
            implicit: None,
            inv_r2: 1.0 / (r * r),
            lip,
        }
    }

    /// A general implicit leaf of weight `a`: the potential `a (τ - F)` in
    /// its box, 0 outside (see [`ImplicitLeaf`]). The skeleton and kernel
    /// are a point and a radius whose support contains the box (used only
    /// for bookkeeping; the leaf's own box decides its support).
    pub fn implicit(leaf: ImplicitLeaf, weight: f64) -> Self {
        let b = leaf.world_box;
        let mut c = Component::new(
            Skeleton::Point(b.center()),
            Kernel::SoftObject {
                radius: 0.5 * b.diagonal().length(),
            },
            weight,
        );
        c.implicit = Some(Arc::new(leaf));
        c
    }

    /// Box containing the support (where the value may be non-zero).
    pub fn support_box(&self) -> Aabb {
        match &self.implicit {
            Some(l) => l.world_box,
            None => self.skeleton.support_box(self.radius()),
        }
    }

    /// A ray interval containing the ray's part in the support.
    pub fn support_interval(&self, ray: &Ray) -> Option<(f64, f64)> {
        self.support(ray).map(|(_, e, x)| (e, x))
    }

    /// [`Component::support_interval`] with the [`Chord`] of `q` along the
    /// ray where the skeleton has one.
    #[inline(always)]
    pub fn support(&self, ray: &Ray) -> Option<(Option<Chord>, f64, f64)> {
        match &self.implicit {
            Some(l) => l.slab(ray).map(|(a, b, pad)| (None, a - pad, b + pad)),
            None => self.skeleton.support(ray, self.radius()),
        }
    }

    /// An upper bound of the value along the whole ray (0 for carving
    /// weights): the kernel at the chord's closest approach; infinite
    /// without a chord.
    #[inline]
    pub fn peak(&self, chord: Option<&Chord>) -> f64 {
        match chord {
            Some(_) if self.weight <= 0.0 => 0.0,
            Some(ch) => self.weight * self.kernel.value_max(ch.q_min()),
            None => f64::INFINITY,
        }
    }

    /// An enclosure of the value over `t in [t0, t1]`: from the chord
    /// where there is one (the kernel at the ends of the exact range of
    /// `q`), else from [`Component::range`].
    #[inline]
    pub fn value_range(
        &self,
        chord: Option<&Chord>,
        ray: &Ray,
        dir_len: f64,
        t0: f64,
        t1: f64,
    ) -> Iv {
        match chord {
            Some(ch) => {
                let (q0, q1) = ch.q_range(t0, t1);
                let (f_min, f_max) = self.kernel.value_range(q0, q1);
                Iv::new(f_min, f_max).scale(self.weight)
            }
            None => {
                let h = 0.5 * (t1 - t0);
                self.range(ray.at(t0 + h), ray.dir, dir_len, h).v
            }
        }
    }

    #[inline]
    pub fn radius(&self) -> f64 {
        self.kernel.radius()
    }

    /// Value, derivative along `dir`, gradient at `x`.
    #[inline]
    pub fn point(&self, x: DVec3, dir: DVec3) -> PointVal {
        if let Some(l) = &self.implicit {
            return l.point(x, dir, self.weight);
        }
        let (d2, g2) = self.skeleton.dist2(x);
        let q = d2 * self.inv_r2;
        if q >= 1.0 {
            return PointVal::zero();
        }
        let (f, fp) = self.kernel.eval(q);
        let grad = (self.weight * fp * self.inv_r2) * g2;
        PointVal {
            v: self.weight * f,
            dv: grad.dot(dir),
            grad,
            mag: (self.weight * f).abs(),
        }
    }

    /// Enclosures over `t in [m - h, m + h]`, with `xm` the point at `m`
    /// and `dir_len = |dir|`.
    #[inline]
    pub fn range(&self, xm: DVec3, dir: DVec3, dir_len: f64, h: f64) -> RangeVal {
        if let Some(l) = &self.implicit {
            return l.range(xm, dir, h, self.weight);
        }
        let (d2, g2) = self.skeleton.dist2(xm);
        let dm = d2.sqrt();
        let reach = self.lip * dir_len * h;
        let (d_lo, d_hi) = ((dm - reach).max(0.0), dm + reach);
        let (q0, q1) = (d_lo * d_lo * self.inv_r2, d_hi * d_hi * self.inv_r2);
        if q0 >= 1.0 {
            return RangeVal::zero();
        }
        let kb = self.kernel.bounds(q0, q1);
        let a = self.weight;
        let qp = 2.0 * d_hi * self.lip * dir_len * self.inv_r2;
        let qpp = 2.0 * self.lip * self.lip * dir_len * dir_len * self.inv_r2;
        let l1 = a.abs() * kb.d1 * qp;
        let l2 = a.abs() * (kb.d2 * qp * qp + kb.d1 * qpp);
        let q = d2 * self.inv_r2;
        let (f, fp) = self.kernel.eval(q);
        let gm = a * f;
        let dgm = a * fp * self.inv_r2 * g2.dot(dir);
        let direct = Iv::new(kb.f_min, kb.f_max).scale(a);
        RangeVal {
            v: Iv::around(gm, l1 * h).meet(direct),
            d: Iv::around(dgm, l2 * h).meet(Iv::around(0.0, l1)),
        }
    }
}

/// A general implicit `F(x, y, z)` (the expression language of the
/// `implicit` primitive, parsed and compiled by [`crate::implicit`]) as a
/// BlobTree leaf.
///
/// Mapping to a potential, consistent with the blob convention (inside is
/// `P > τ`): with `d(x)` the box distance of the leaf's box `B` (L∞:
/// `max_i |x_i - c_i| - h_i`, negative inside),
///
/// `p(x) = max(0, τ - max(F(x), d(x)))`, times the leaf's weight.
///
/// So `p > τ` exactly on `{F < 0} ∩ B`: on its own the leaf is the
/// `implicit` primitive, caps included (their normals are the box faces').
/// `p` is continuous, equals `τ - F` inside the box where `F > d`, and is 0
/// outside `B` grown by `τ` (the support, in local units); `F` must be
/// defined there. `max` with the leaf is a union, `min` an intersection,
/// `difference` subtracts `{F < 0} ∩ B` (`2τ - p > τ` iff `F > 0` or
/// outside `B`), and in a `sum` `max(0, τ - F)` adds to the other
/// potentials (`F`'s scale sets how far it blends).
///
/// The whole `p` is one [`Tape`] (the expression's ops plus the box and
/// clamp ops), so values and gradients are forward-mode AD
/// (`Dual<f64, 3>`) and enclosures over a ray segment are the tape over
/// outward-rounded intervals with one dual component
/// (`Dual<Interval, 1>`): value and `dp/dt` bounds for span culling and the
/// robust isolation. `F` must be defined (not NaN) on the support; a NaN
/// point value is taken as 0.
#[derive(Clone, Debug)]
pub struct ImplicitLeaf {
    tape: Arc<Tape>,
    /// The support `B` grown by `τ`, in the leaf's local coordinates.
    local_box: Aabb,
    /// World to local.
    inv: Similarity,
    world_box: Aabb,
    pub(crate) tau: f64,
}

impl PartialEq for ImplicitLeaf {
    fn eq(&self, o: &Self) -> bool {
        Arc::ptr_eq(&self.tape, &o.tape)
            && self.local_box == o.local_box
            && self.inv == o.inv
            && self.tau == o.tau
    }
}

#[derive(Default)]
struct LeafBuffers {
    d3: Vec<Dual<f64, 3>>,
    id1: Vec<Dual<Interval, 1>>,
}

thread_local! {
    static LEAF_BUF: RefCell<LeafBuffers> = RefCell::new(LeafBuffers::default());
}

impl ImplicitLeaf {
    /// `F` (a parsed expression) over the box `bounds`, placed in the blob
    /// by `xf` (local to world), for the blob threshold `tau > 0`.
    pub fn new(f: &Expr, bounds: Aabb, xf: &Similarity, tau: f64) -> Self {
        let mut b = TapeBuilder::new();
        let fv = parse::emit(&mut b, f);
        let (c, h) = (bounds.center(), 0.5 * bounds.diagonal());
        let xyz = [b.x(), b.y(), b.z()];
        let mut d = None;
        for (i, &v) in xyz.iter().enumerate() {
            let ci = b.konst(c[i]);
            let off = b.sub(v, ci);
            let a = b.abs(off);
            let hi = b.konst(h[i]);
            let di = b.sub(a, hi);
            d = Some(match d {
                None => di,
                Some(p) => b.max(p, di),
            });
        }
        let m = b.max(fv, d.expect("three axes"));
        let t = b.konst(tau);
        let p = b.sub(t, m);
        let zero = b.konst(0.0);
        let out = b.max(zero, p);
        let tape = b.finish(out);
        let local_box = Aabb::new(
            bounds.min - DVec3::splat(tau),
            bounds.max + DVec3::splat(tau),
        );
        let rt = xf.rot.transpose();
        let inv = Similarity {
            rot: rt,
            scale: 1.0 / xf.scale,
            translate: -(rt * xf.translate) / xf.scale,
        };
        let (lo, hi) = (local_box.min, local_box.max);
        let corners = (0..8).map(|i| {
            xf.point(DVec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            ))
        });
        let world_box = Aabb::from_points(corners);
        // Pad the world box by the rounding of the transform.
        let pad = 1e-12 * (world_box.min.abs().max(world_box.max.abs()).max_element() + 1.0);
        let world_box = Aabb::new(world_box.min - pad, world_box.max + pad);
        ImplicitLeaf {
            tape: Arc::new(tape),
            local_box,
            inv,
            world_box,
            tau,
        }
    }

    /// The potential's tape (before the weight).
    pub fn tape(&self) -> &Tape {
        &self.tape
    }

    fn local_ray(&self, o: DVec3, d: DVec3) -> (DVec3, DVec3) {
        (self.inv.point(o), self.inv.scale * (self.inv.rot * d))
    }

    /// The ray's interval in the support (local slabs) and a rounding pad.
    fn slab(&self, ray: &Ray) -> Option<(f64, f64, f64)> {
        let (o, d) = self.local_ray(ray.origin, ray.dir);
        slab_local(&self.local_box, o, d)
    }

    fn point(&self, x: DVec3, dir: DVec3, w: f64) -> PointVal {
        let l = self.inv.point(x);
        if !self.local_box.contains(l) {
            return PointVal::zero();
        }
        let var = |a: f64, i: usize| {
            let mut d = [0.0; 3];
            d[i] = 1.0;
            Dual::var(a, d)
        };
        let r = LEAF_BUF.with(|b| {
            self.tape.eval(
                var(l.x, 0),
                var(l.y, 1),
                var(l.z, 2),
                &mut b.borrow_mut().d3,
            )
        });
        if r.v.is_nan() {
            return PointVal::zero();
        }
        // World gradient: (d local / d world)^T ∇_local.
        let gl = DVec3::from_array(r.d);
        let g = self.inv.scale * (self.inv.rot.transpose() * gl);
        let grad = if g.is_finite() { w * g } else { DVec3::ZERO };
        PointVal {
            v: w * r.v,
            dv: grad.dot(dir),
            grad,
            mag: w.abs() * (self.tau + r.v.abs()),
        }
    }

    fn range(&self, xm: DVec3, dir: DVec3, h: f64, w: f64) -> RangeVal {
        let (o, d) = self.local_ray(xm, dir);
        // Parameter s in [-h, h] around xm; p is 0 outside the support.
        match slab_local(&self.local_box, o, d) {
            Some((a, b, pad)) if b + pad >= -h && a - pad <= h => {}
            _ => return RangeVal::zero(),
        }
        let t = Interval::new(-h, h);
        // Covers the rounding of the world-to-local map of the points.
        let cpad = 1e-12 * (o.abs().max_element() + d.abs().max_element() * h);
        let c = |o: f64, d: f64| {
            let dd = Interval::point(d);
            let v = Interval::point(o).add(t.mul(dd));
            Dual::var(Interval::new(v.lo - cpad, v.hi + cpad), [dd])
        };
        let r = LEAF_BUF.with(|bf| {
            self.tape.eval(
                c(o.x, d.x),
                c(o.y, d.y),
                c(o.z, d.z),
                &mut bf.borrow_mut().id1,
            )
        });
        if r.v.is_empty() {
            return RangeVal::zero();
        }
        let dv = if r.d[0].is_empty() {
            Iv::new(f64::NEG_INFINITY, f64::INFINITY)
        } else {
            Iv::new(r.d[0].lo, r.d[0].hi).scale(w)
        };
        // The interval holds the defined values; `F` must be defined on the
        // support (a NaN point counts as 0, not enclosed here).
        let v = Iv::new(r.v.lo, r.v.hi).scale(w);
        RangeVal { v, d: dv }
    }
}

/// Slab interval of `o + t d` in `b`, with a pad covering rounding.
fn slab_local(b: &Aabb, o: DVec3, d: DVec3) -> Option<(f64, f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for axis in 0..3 {
        if d[axis] == 0.0 {
            if o[axis] < b.min[axis] || o[axis] > b.max[axis] {
                return None;
            }
            continue;
        }
        let inv = 1.0 / d[axis];
        let (mut tn, mut tf) = ((b.min[axis] - o[axis]) * inv, (b.max[axis] - o[axis]) * inv);
        if tn > tf {
            std::mem::swap(&mut tn, &mut tf);
        }
        lo = lo.max(tn);
        hi = hi.min(tf);
    }
    if lo.is_nan() || hi.is_nan() || lo > hi {
        return None;
    }
    let scale = b.min.abs().max(b.max.abs()).max_element() + o.abs().max_element();
    let pad = 1e-12 * (lo.abs().max(hi.abs()) + scale / d.abs().max_element());
    Some((lo, hi, pad))
}
