//! Algebraic surfaces `F(x, y, z) = 0` from an equation string
//! ([`parse`]), expanded once at load into a [`Trivariate`] polynomial of
//! degree at most 16.
//!
//! Per ray: the ray is clipped to the (required) bounding box and, if
//! given, a clipping sphere about the origin; it is conditioned (origin at
//! the entry, `s in [0, 1]` across the piece, [`RaySegment`]); the
//! univariate `F(o + s d)` is formed by nested Horner in s over the
//! coefficient tensor ([`NestedHorner`], measured faster than substitution,
//! `docs/benchmarks.md`) and solved by the object's solver, `First` for
//! hits and shadow rays, `All` for CSG crossings.
//!
//! Normals are the exact gradient (three derivative polynomials, formed
//! at load), or, as an option, the central difference of `F` (the
//! lecture's formula), whose angular error `tests/algebraic.rs` bounds.
//! `F < 0` is inside.

pub mod parse;
pub mod trivariate;

use crate::math::{Aabb, DVec3, Ray};
use crate::poly::{Poly, SolveMode, Solver};
use crate::shapes::raypoly::{self, Clip, Eval, PolynomialSurface, RaySegment};
use crate::shapes::SurfaceHit;

pub use parse::ParseError;
pub use trivariate::{NestedHorner, TermList, Trivariate};

/// How normals are computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NormalMethod {
    /// The exact gradient of the polynomial.
    Gradient,
    /// `(F(p + h e_i) - F(p - h e_i)) / 2h` with the given step `h`.
    CentralDifference { h: f64 },
}

impl NormalMethod {
    /// The central-difference step used unless one is given: about
    /// `cbrt(u)` (the optimum of a central difference) times the box size.
    pub fn default_step(bounds: &Aabb) -> f64 {
        6e-6 * bounds.diagonal().max_element()
    }
}

#[derive(Clone, Debug)]
pub struct Algebraic {
    f: Trivariate,
    /// `f` and its gradient, flattened for evaluation at hits.
    f_terms: TermList,
    grad: [TermList; 3],
    horner: NestedHorner,
    bounds: Aabb,
    /// Clipping sphere radius about the origin.
    clip_radius: Option<f64>,
    pub solver: Solver,
    pub normals: NormalMethod,
}

impl Algebraic {
    /// `bounds` clips the surface (every hit is inside it); `clip_radius`
    /// additionally keeps only the part within that distance of the origin.
    pub fn new(
        f: Trivariate,
        bounds: Aabb,
        clip_radius: Option<f64>,
        solver: Solver,
        normals: NormalMethod,
    ) -> Self {
        let bounds = match clip_radius {
            Some(r) => bounds.intersection(Aabb::new(DVec3::splat(-r), DVec3::splat(r))),
            None => bounds,
        };
        Self {
            f_terms: TermList::new(&f),
            grad: [0, 1, 2].map(|axis| TermList::new(&f.derivative(axis))),
            horner: NestedHorner::new(&f),
            f,
            bounds,
            clip_radius,
            solver,
            normals,
        }
    }

    /// The same surface with another normal method.
    pub fn with_normals(mut self, normals: NormalMethod) -> Self {
        self.normals = normals;
        self
    }

    pub fn polynomial(&self) -> &Trivariate {
        &self.f
    }

    pub fn degree(&self) -> usize {
        self.f.degree()
    }

    /// `F(p)` with its error bound and the exact gradient.
    pub fn eval(&self, p: DVec3) -> Eval {
        // One table of powers for all four (the gradient's degrees are lower).
        let pw = trivariate::powers(p, self.f_terms.degree());
        let (f, f_bound) = self.f_terms.eval_with_bound(&pw);
        let grad = DVec3::new(
            self.grad[0].eval_with_bound(&pw).0,
            self.grad[1].eval_with_bound(&pw).0,
            self.grad[2].eval_with_bound(&pw).0,
        );
        Eval { f, f_bound, grad }
    }

    /// The normal by the chosen method (not normalised).
    pub fn normal_at(&self, p: DVec3) -> DVec3 {
        match self.normals {
            NormalMethod::Gradient => self.eval(p).grad,
            NormalMethod::CentralDifference { h } => {
                let d = |e: DVec3| self.f_terms.eval(p + h * e) - self.f_terms.eval(p - h * e);
                DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z)) / (2.0 * h)
            }
        }
    }

    /// The conditioned segment of the ray inside the bounds (and the
    /// clipping sphere). (Its polynomial is formed by the caller: moving
    /// the 144-byte `Poly` into a returned `Option` cost a `memcpy` call
    /// per ray.)
    pub fn segment(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<RaySegment> {
        let mut seg = RaySegment::new(&self.bounds, ray, t_min, t_max)?;
        if let Some(r) = self.clip_radius {
            // |o + s d|² = r² on the conditioned segment.
            let (o, d) = (seg.o, seg.d);
            let q = Poly::new(&[
                o.length_squared() - r * r,
                2.0 * o.dot(d),
                d.length_squared(),
            ]);
            let inside0 = q.eval(0.0) <= 0.0;
            let roots = Solver::Analytic.solve(&q, 0.0, 1.0, SolveMode::All);
            let (s0, s1) = match (inside0, roots.len()) {
                (true, 0) => (0.0, 1.0),
                (true, _) => (0.0, roots[0]),
                (false, 2..) => (roots[0], roots[1]),
                (false, 1) if q.eval(1.0) <= 0.0 => (roots[0], 1.0),
                _ => return None,
            };
            seg = seg.narrowed(ray, s0, s1)?;
        }
        Some(seg)
    }
}

impl PolynomialSurface for Algebraic {
    const KIND: &'static str = "algebraic";

    #[inline]
    fn bounds(&self) -> Aabb {
        self.bounds
    }

    #[inline(always)]
    fn segment(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<RaySegment> {
        Algebraic::segment(self, ray, t_min, t_max)
    }

    #[inline(always)]
    fn segment_poly(&self, seg: &RaySegment) -> Poly {
        self.horner.ray_poly(seg.o, seg.d)
    }

    #[inline]
    fn solver(&self) -> Solver {
        self.solver
    }

    /// The box (and sphere) cut the solid.
    fn clip(&self) -> Option<Clip> {
        Some(Clip {
            aabb: self.bounds,
            radius: self.clip_radius,
        })
    }

    fn hit_at(&self, ray: &Ray, t: f64) -> SurfaceHit {
        let p = ray.at(t);
        let e = self.eval(p);
        let n = match self.normals {
            NormalMethod::Gradient => e.grad,
            NormalMethod::CentralDifference { .. } => self.normal_at(p),
        };
        SurfaceHit::new(
            t,
            n,
            raypoly::hit_error(&e, ray, t, self.bounds.diagonal().length()),
        )
    }

    fn contains(&self, p: DVec3) -> bool {
        let in_clip =
            self.bounds.contains(p) && self.clip_radius.is_none_or(|r| p.length_squared() <= r * r);
        in_clip && self.f_terms.eval(p) <= 0.0
    }

    fn memory_bytes(&self) -> usize {
        // About 40 bytes per term of the map, and the flat lists.
        std::mem::size_of_val(self)
            + 40 * self.f.term_count()
            + self.f_terms.memory_bytes()
            + self.grad.iter().map(TermList::memory_bytes).sum::<usize>()
    }
}
