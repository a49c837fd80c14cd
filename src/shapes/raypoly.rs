//! What the primitives whose ray equation is a polynomial share (quadrics,
//! torus, algebraic surfaces): the ray is clipped to the bounding box and
//! *conditioned* ([`RayConditioning`]) before any coefficient is formed, so a
//! far eye does not produce huge, cancelling coefficients; roots are found by
//! the poly engine on `s in [0, 1]` of the box; crossings for CSG are
//! classified from the sign of the polynomial; and the error bound of a hit
//! point is the width of the band where `F` cannot be told from zero.
//!
//! Convention for every implicit solid here: **`F < 0` is inside**, so the
//! outward normal is `grad F`.

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::poly::{Poly, RayConditioning, Roots, SolveMode, Solver};
use crate::shapes::{Crossing, RootSurface, SurfaceHit};

/// A surface whose ray equation is a polynomial on the conditioned segment
/// of the ray inside its bounds: the root search of [`RootSurface`] is then
/// the same for every such surface (segment, polynomial, solver, with
/// `First` for hits and shadow rays and `All` for CSG crossings), and only
/// the polynomial and the hit differ.
pub trait PolynomialSurface: Send + Sync + std::fmt::Debug + 'static {
    /// See [`Shape::kind`](crate::shapes::Shape::kind).
    const KIND: &'static str;

    /// Every hit lies inside.
    fn bounds(&self) -> Aabb;

    /// The conditioned piece of the ray that can meet the surface: by
    /// default the part of `[t_min, t_max]` inside the bounds.
    #[inline(always)]
    fn segment(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<RaySegment> {
        RaySegment::new(&self.bounds(), ray, t_min, t_max)
    }

    /// `F(o + s d)` on the segment.
    fn segment_poly(&self, seg: &RaySegment) -> Poly;

    /// The root finder used for this object.
    fn solver(&self) -> Solver;

    /// The region that cuts the solid `{F < 0}` (its faces are crossings
    /// where `F < 0`), if any.
    fn clip(&self) -> Option<Clip>;

    /// See [`RootSurface::hit_at`].
    fn hit_at(&self, ray: &Ray, t: f64) -> SurfaceHit;

    /// See [`RootSurface::contains`].
    fn contains(&self, p: glam::DVec3) -> bool;

    /// See [`RootSurface::memory_bytes`].
    fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self)
    }
}

impl<P: PolynomialSurface> RootSurface for P {
    const KIND: &'static str = P::KIND;

    fn bounds(&self) -> Aabb {
        PolynomialSurface::bounds(self)
    }

    #[inline(always)]
    fn nearest_root(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let seg = self.segment(ray, t_min, t_max)?;
        let roots = seg.solve(self.solver(), &self.segment_poly(&seg), SolveMode::First);
        roots.first().copied()
    }

    /// A segment entered beyond `keep` holds no root before it; otherwise
    /// the root is sought as by [`RootSurface::nearest_root`].
    #[inline(always)]
    fn nearest_root_before(&self, ray: &Ray, t_min: f64, t_max: f64, keep: f64) -> Option<f64> {
        let seg = self.segment(ray, t_min, t_max)?;
        if seg.lo > keep {
            return None;
        }
        let roots = seg.solve(self.solver(), &self.segment_poly(&seg), SolveMode::First);
        roots.first().copied().filter(|&t| t <= keep)
    }

    #[inline]
    fn hit_at(&self, ray: &Ray, t: f64) -> SurfaceHit {
        PolynomialSurface::hit_at(self, ray, t)
    }

    fn crossings(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<Crossing>) {
        if let Some(seg) = self.segment(ray, t_min, t_max) {
            let p = self.segment_poly(&seg);
            let roots = seg.solve(self.solver(), &p, SolveMode::All);
            let clip = self.clip();
            push_crossings(
                &p,
                &seg,
                &roots,
                clip.as_ref(),
                ray,
                |t| PolynomialSurface::hit_at(self, ray, t),
                out,
            );
        }
    }

    fn contains(&self, p: glam::DVec3) -> bool {
        PolynomialSurface::contains(self, p)
    }

    fn memory_bytes(&self) -> usize {
        PolynomialSurface::memory_bytes(self)
    }
}

/// The piece of a ray inside a bounding box, conditioned: the point
/// `o + s d` for `s in [0, 1]` is the ray at `t = lo + s (hi - lo)`.
#[derive(Clone, Copy, Debug)]
pub struct RaySegment {
    pub cond: RayConditioning,
    /// The conditioned origin (the ray at `lo`) and direction (`(hi-lo) dir`).
    pub o: DVec3,
    pub d: DVec3,
    pub lo: f64,
    pub hi: f64,
    /// Whether `lo` / `hi` are box faces (not `t_min` / `t_max`): a clipped
    /// solid has a crossing there when `F < 0` at that end.
    pub lo_is_box: bool,
    pub hi_is_box: bool,
}

impl RaySegment {
    /// The part of `[t_min, t_max]` inside `bounds`, or `None`.
    #[inline(always)]
    pub fn new(bounds: &Aabb, ray: &Ray, t_min: f64, t_max: f64) -> Option<Self> {
        // The whole line's range first, so an end is known to be a box face
        // even when the caller's interval is exactly the box range (CSG).
        let (blo, bhi) = bounds.ray_range(ray, f64::NEG_INFINITY, f64::INFINITY)?;
        let (lo, hi) = (blo.max(t_min), bhi.min(t_max));
        if !(lo <= hi && lo.is_finite() && hi.is_finite()) {
            return None;
        }
        Some(Self::from_range(ray, lo, hi, blo >= t_min, bhi <= t_max))
    }

    #[inline(always)]
    pub fn from_range(ray: &Ray, lo: f64, hi: f64, lo_is_box: bool, hi_is_box: bool) -> Self {
        let cond = RayConditioning::from_interval(lo, hi);
        let (o, d) = cond.ray(ray.origin.to_array(), ray.dir.to_array());
        Self {
            cond,
            o: DVec3::from_array(o),
            d: DVec3::from_array(d),
            lo,
            hi,
            lo_is_box,
            hi_is_box,
        }
    }

    /// The s-range of the segment: `[0, 1]`, or `[0, 0]` for a segment of
    /// zero length (conditioning then uses unit scale).
    pub fn s_range(&self) -> (f64, f64) {
        if self.hi > self.lo {
            (0.0, 1.0)
        } else {
            (0.0, 0.0)
        }
    }

    /// Ray parameter of `s`, kept inside the segment (the affine map may
    /// round an ulp outside it).
    #[inline]
    pub fn t(&self, s: f64) -> f64 {
        self.cond.to_t(s).clamp(self.lo, self.hi)
    }

    /// Narrows the segment to `[s0, s1]` (in this segment's `s`), e.g. to a
    /// clipping sphere; the ends become box-like ends.
    pub fn narrowed(&self, ray: &Ray, s0: f64, s1: f64) -> Option<Self> {
        let (a, b) = (self.t(s0.max(0.0)), self.t(s1.min(1.0)));
        (a <= b).then(|| {
            Self::from_range(
                ray,
                a,
                b,
                self.lo_is_box || s0 > 0.0,
                self.hi_is_box || s1 < 1.0,
            )
        })
    }

    /// The roots of `p(s)` on the segment, as ray parameters, mapped in
    /// place (`t` is increasing in `s`, so the order is kept) because a
    /// second `Roots` would be two copies of a 136-byte value per ray.
    #[inline]
    pub fn solve(&self, solver: Solver, p: &Poly, mode: SolveMode) -> Roots {
        let (s0, s1) = self.s_range();
        let mut out = Roots::new();
        solver.solve_into(p, s0, s1, mode, &mut out);
        for x in out.iter_mut() {
            *x = self.t(*x);
        }
        out
    }
}

/// `F` evaluated with its running error bound, and its gradient, at a point:
/// what the hit-point error and the normal need.
#[derive(Clone, Copy, Debug)]
pub struct Eval {
    pub f: f64,
    /// Bound on `|computed F - exact F|` at the (exactly given) point.
    pub f_bound: f64,
    pub grad: DVec3,
}

/// Bound on the distance of the computed point `ray.at(t)` from the surface:
/// the first-order width `(|F| + bound) / |grad F|` of the band where `F`
/// is not distinguishable from zero (doubled, to cover the first-order
/// approximation), plus the rounding of `o + t d` itself. Near a singular
/// point (a node, a cone's apex) the gradient vanishes and the first-order
/// width means nothing: the band is capped at `1e-4 size` (`size` = the
/// shape's box diagonal) so secondary rays are not launched from afar.
pub fn hit_error(e: &Eval, ray: &Ray, t: f64, size: f64) -> f64 {
    let g = e.grad.length();
    let cap = 1e-4 * size;
    let band = if g > 0.0 && g.is_finite() {
        (2.0 * (e.f.abs() + e.f_bound) / g).min(cap)
    } else {
        cap
    };
    band + gamma(3) * (ray.origin.abs() + (t * ray.dir).abs()).max_element()
}

/// The CSG crossings among `roots` (ray parameters, increasing) of the
/// polynomial `p(s)` of `seg`: a root is entering where `F` goes from
/// positive to negative. The sign on each side is read at the midpoint
/// between neighbouring roots (or segment ends), which is robust where the
/// derivative vanishes; roots without a sign change (tangent touches) are no
/// crossings. With `clipped`, the clip ends of the segment where `F < 0`
/// are crossings too (the solid is `{F < 0}` cut by the clip region), with
/// the normal of the clip boundary there.
pub fn push_crossings(
    p: &Poly,
    seg: &RaySegment,
    roots: &Roots,
    clipped: Option<&Clip>,
    ray: &Ray,
    mut hit: impl FnMut(f64) -> SurfaceHit,
    out: &mut Vec<Crossing>,
) {
    let s_of = |t: f64| seg.cond.to_s(t);
    let sign_at = |s: f64| p.eval(s);
    let (s_lo, s_hi) = seg.s_range();
    let mut ss = *roots;
    for x in ss.iter_mut() {
        *x = s_of(*x);
    }
    let before_lo = sign_at(s_lo);
    if let Some(b) = clipped {
        if seg.lo_is_box && before_lo < 0.0 && ss.first().is_none_or(|&s| s > s_lo) {
            out.push(clip_crossing(b, ray, seg.lo, true));
        }
    }
    for (i, &s) in ss.iter().enumerate() {
        let prev = if i == 0 { s_lo } else { ss[i - 1] };
        let next = if i + 1 == ss.len() { s_hi } else { ss[i + 1] };
        let entering = if s > prev && s < next {
            let (fa, fb) = (sign_at(0.5 * (prev + s)), sign_at(0.5 * (s + next)));
            if fa > 0.0 && fb < 0.0 {
                true
            } else if fa < 0.0 && fb > 0.0 {
                false
            } else {
                // No sign change: a tangent touch, not a crossing.
                continue;
            }
        } else {
            // A root at a segment end (or merged with a neighbour): the
            // derivative decides; F decreasing means going inside.
            let (_, dp) = p.eval_with_derivative(s);
            if dp == 0.0 {
                continue;
            }
            dp < 0.0
        };
        out.push(Crossing {
            hit: hit(roots[i]),
            entering,
        });
    }
    if let Some(b) = clipped {
        if seg.hi_is_box && sign_at(s_hi) < 0.0 && ss.last().is_none_or(|&s| s < s_hi) {
            out.push(clip_crossing(b, ray, seg.hi, false));
        }
    }
}

/// The region a clipped solid is cut by: a box, optionally intersected with
/// a sphere about the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clip {
    pub aabb: Aabb,
    pub radius: Option<f64>,
}

/// A crossing on the clip boundary at `t`, with the outward normal of the
/// nearest boundary piece (box face or sphere).
fn clip_crossing(c: &Clip, ray: &Ray, t: f64, entering: bool) -> Crossing {
    let p = ray.at(t);
    let b = &c.aabb;
    let mut best = (f64::INFINITY, DVec3::X);
    for axis in 0..3 {
        let e = DVec3::AXES[axis];
        for (dist, n) in [(p[axis] - b.min[axis], -e), (b.max[axis] - p[axis], e)] {
            if dist.abs() < best.0 {
                best = (dist.abs(), n);
            }
        }
    }
    if let Some(r) = c.radius {
        let dist = (r - p.length()).abs();
        if dist < best.0 {
            best = (dist, p.normalize_or_zero());
        }
    }
    let n = best.1;
    Crossing {
        hit: SurfaceHit::new(
            t,
            n,
            gamma(3) * (ray.origin.abs() + (t * ray.dir).abs()).max_element() + best.0,
        ),
        entering,
    }
}
