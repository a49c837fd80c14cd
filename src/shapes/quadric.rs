//! Quadrics `F(x) = xᵀ A x + 2 b·x + c = 0` in quadratic-form style: the
//! symmetric 4x4 homogeneous matrix `[[A, b], [bᵀ, c]]`, from ten
//! coefficients, or a named form (sphere, ellipsoid, cylinder, cone,
//! paraboloid, hyperboloids) with radii and a center.
//!
//! The ray is conditioned first (origin at the bounding-box entry, the box
//! crossed for `s in [0, 1]`, [`RaySegment`]), so `F(o)` and `d·(Ao + b)`
//! are O(size²) however far the eye is; the quadratic is then solved by the
//! poly engine's cancellation-free analytic quadratic (one shared
//! implementation, [`Solver::Analytic`]), whose tangent-root test also
//! catches grazing rays. Unbounded forms need a clip box (or a `clip-z`
//! slab for the named forms about z); every hit lies in the bounds because
//! the roots are only sought on the ray's piece inside them. Normals are the
//! gradient `2 (A p + b)`; `F < 0` is inside.

use crate::math::{Aabb, DMat3, DMat4, DVec3, Ray};
use crate::poly::{Poly, Solver};
use crate::shapes::raypoly::{self, Clip, Eval, PolynomialSurface, RaySegment};
use crate::shapes::SurfaceHit;
use glam::DVec4;

/// The named forms, in unit coordinates `(u, v, w)`; each is `F < 0` inside.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QuadricForm {
    /// `u² + v² + w² - 1`
    Ellipsoid,
    /// `u² + v² - 1` (infinite, about w)
    Cylinder,
    /// `u² + v² - w²` (double cone about w)
    Cone,
    /// `u² + v² - w`
    Paraboloid,
    /// `u² + v² - w² - 1` (one sheet)
    Hyperboloid,
    /// `u² + v² - w² + 1` (two sheets; inside = the two cups)
    Hyperboloid2,
    /// Given by its matrix or coefficients.
    General,
}

impl QuadricForm {
    pub const NAMED: [(&'static str, QuadricForm); 8] = [
        ("sphere", QuadricForm::Ellipsoid),
        ("ellipsoid", QuadricForm::Ellipsoid),
        ("cylinder", QuadricForm::Cylinder),
        ("cone", QuadricForm::Cone),
        ("paraboloid", QuadricForm::Paraboloid),
        ("hyperboloid", QuadricForm::Hyperboloid),
        ("hyperboloid2", QuadricForm::Hyperboloid2),
        ("general", QuadricForm::General),
    ];

    /// `(diag of A, b_w, c)` of the unit form: `F = Σ a_i u_i² + 2 b_w w + c`.
    fn unit(self) -> ([f64; 3], f64, f64) {
        match self {
            QuadricForm::Ellipsoid => ([1.0, 1.0, 1.0], 0.0, -1.0),
            QuadricForm::Cylinder => ([1.0, 1.0, 0.0], 0.0, -1.0),
            QuadricForm::Cone => ([1.0, 1.0, -1.0], 0.0, 0.0),
            QuadricForm::Paraboloid => ([1.0, 1.0, 0.0], -0.5, 0.0),
            QuadricForm::Hyperboloid => ([1.0, 1.0, -1.0], 0.0, -1.0),
            QuadricForm::Hyperboloid2 => ([1.0, 1.0, -1.0], 0.0, 1.0),
            QuadricForm::General => ([0.0; 3], 0.0, 0.0),
        }
    }

    /// The largest `u² + v²` on the surface for `w in [w0, w1]`; every
    /// radial profile here is convex in `w`, so the maximum is at an end.
    fn radial_max(self, w0: f64, w1: f64) -> Option<f64> {
        let g = |w: f64| -> f64 {
            match self {
                QuadricForm::Ellipsoid => 1.0 - w * w,
                QuadricForm::Cylinder => 1.0,
                QuadricForm::Cone => w * w,
                QuadricForm::Paraboloid => w,
                QuadricForm::Hyperboloid => 1.0 + w * w,
                QuadricForm::Hyperboloid2 => w * w - 1.0,
                QuadricForm::General => f64::NAN,
            }
        };
        match self {
            QuadricForm::General => None,
            QuadricForm::Ellipsoid => Some(1.0),
            _ => Some(g(w0).max(g(w1)).max(0.0)),
        }
    }

    pub fn is_bounded(self) -> bool {
        self == QuadricForm::Ellipsoid
    }
}

/// Why a quadric cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum QuadricError {
    /// Unbounded and no clip box/slab was given.
    Unbounded,
    /// Nothing of the surface is inside the clip region (or it has no real
    /// points at all).
    Empty,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Quadric {
    pub form: QuadricForm,
    a: DMat3,
    b: DVec3,
    c: f64,
    /// `|A|`, `|b|` entrywise, for the evaluation error bound.
    abs_a: DMat3,
    bounds: Aabb,
    /// Whether the solid `{F < 0}` is cut by the bounds (for CSG).
    clipped: bool,
}

impl Quadric {
    /// From a (symmetrised) homogeneous 4x4 matrix, rows `[A b; bᵀ c]`.
    pub fn from_matrix(m: [[f64; 4]; 4], clip: Option<Aabb>) -> Result<Self, QuadricError> {
        let s = |i: usize, j: usize| 0.5 * (m[i][j] + m[j][i]);
        let a = DMat3::from_cols(
            DVec3::new(s(0, 0), s(1, 0), s(2, 0)),
            DVec3::new(s(0, 1), s(1, 1), s(2, 1)),
            DVec3::new(s(0, 2), s(1, 2), s(2, 2)),
        );
        let b = DVec3::new(s(0, 3), s(1, 3), s(2, 3));
        Self::build(QuadricForm::General, a, b, s(3, 3), None, clip)
    }

    /// From POV-Ray's ten coefficients
    /// `A x² + B y² + C z² + D xy + E xz + F yz + G x + H y + I z + J`.
    pub fn from_coefficients(k: [f64; 10], clip: Option<Aabb>) -> Result<Self, QuadricError> {
        let [a, b, c, d, e, f, g, h, i, j] = k;
        Self::from_matrix(
            [
                [a, 0.5 * d, 0.5 * e, 0.5 * g],
                [0.5 * d, b, 0.5 * f, 0.5 * h],
                [0.5 * e, 0.5 * f, c, 0.5 * i],
                [0.5 * g, 0.5 * h, 0.5 * i, j],
            ],
            clip,
        )
    }

    /// A named form with `x = center + radii * u` (componentwise), clipped
    /// by an optional world box and an optional slab `z in [z0, z1]`.
    pub fn named(
        form: QuadricForm,
        center: DVec3,
        radii: DVec3,
        clip: Option<Aabb>,
        clip_z: Option<(f64, f64)>,
    ) -> Result<Self, QuadricError> {
        let (diag, bw, c) = form.unit();
        // u = (x - center) / radii: F(x) = Σ diag_i (x_i - c_i)² / r_i²
        // + 2 bw (z - c_z) / r_z + c.
        let inv2 = DVec3::from_array(diag) / (radii * radii);
        let a = DMat3::from_diagonal(inv2);
        let lin = DVec3::new(0.0, 0.0, bw / radii.z);
        let b = -inv2 * center + lin;
        let cc = (inv2 * center * center).element_sum() - 2.0 * lin.z * center.z + c;
        // Analytic bounds of the surface inside the slab (w from z).
        let natural = match clip_z {
            Some((z0, z1)) => {
                let (w0, w1) = ((z0 - center.z) / radii.z, (z1 - center.z) / radii.z);
                let (w0, w1) = match form {
                    QuadricForm::Paraboloid => (w0.max(0.0), w1),
                    QuadricForm::Ellipsoid => (w0.max(-1.0), w1.min(1.0)),
                    _ => (w0, w1),
                };
                if w0 > w1 {
                    return Err(QuadricError::Empty);
                }
                let r = form.radial_max(w0, w1).unwrap_or(0.0).sqrt();
                Some(Aabb::new(
                    center + DVec3::new(-r * radii.x, -r * radii.y, w0 * radii.z),
                    center + DVec3::new(r * radii.x, r * radii.y, w1 * radii.z),
                ))
            }
            None if form.is_bounded() => Some(Aabb::new(center - radii, center + radii)),
            None => None,
        };
        let q = Self::build(form, a, b, cc, natural, clip)?;
        Ok(Self {
            clipped: clip.is_some() || clip_z.is_some(),
            ..q
        })
    }

    fn build(
        form: QuadricForm,
        a: DMat3,
        b: DVec3,
        c: f64,
        natural: Option<Aabb>,
        clip: Option<Aabb>,
    ) -> Result<Self, QuadricError> {
        let natural = natural.or_else(|| ellipsoid_bounds(&a, b, c));
        let bounds = match (natural, clip) {
            (Some(n), Some(c)) => n.intersection(c),
            (Some(n), None) => n,
            (None, Some(c)) => c,
            (None, None) => return Err(QuadricError::Unbounded),
        };
        if bounds.is_empty() || !bounds.is_finite() {
            return Err(QuadricError::Empty);
        }
        let abs = |m: DMat3| DMat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
        Ok(Self {
            form,
            a,
            b,
            c,
            abs_a: abs(a),
            bounds,
            clipped: clip.is_some(),
        })
    }

    /// The symmetric homogeneous matrix `[A b; bᵀ c]`.
    pub fn matrix(&self) -> DMat4 {
        DMat4::from_cols(
            self.a.x_axis.extend(self.b.x),
            self.a.y_axis.extend(self.b.y),
            self.a.z_axis.extend(self.b.z),
            DVec4::new(self.b.x, self.b.y, self.b.z, self.c),
        )
    }

    /// `F(p)`, its evaluation error bound and its gradient.
    pub fn eval(&self, p: DVec3) -> Eval {
        let ap = self.a * p;
        let f = p.dot(ap) + 2.0 * self.b.dot(p) + self.c;
        let pa = p.abs();
        let mag = pa.dot(self.abs_a * pa) + 2.0 * self.b.abs().dot(pa) + self.c.abs();
        Eval {
            f,
            f_bound: crate::math::float::gamma(8) * mag,
            grad: 2.0 * (ap + self.b),
        }
    }

    /// `F(o + s d) = (dᵀAd) s² + 2 dᵀ(Ao + b) s + F(o)` on the conditioned
    /// segment.
    #[inline]
    fn ray_poly(&self, seg: &RaySegment) -> Poly {
        let (o, d) = (seg.o, seg.d);
        let ad = self.a * d;
        Poly::new(&[
            o.dot(self.a * o) + 2.0 * self.b.dot(o) + self.c,
            2.0 * (ad.dot(o) + self.b.dot(d)),
            d.dot(ad),
        ])
    }
}

/// Bounds of a quadric with definite `A` (an ellipsoid), else `None`:
/// center `x0 = -A⁻¹b`, `F = (x-x0)ᵀA(x-x0) - k` with `k = bᵀA⁻¹b - c`, and
/// the half-extent along axis i is `sqrt(k (A⁻¹)_ii)`; padded by a relative
/// 1e-9 for the rounding of the inverse.
fn ellipsoid_bounds(a: &DMat3, b: DVec3, c: f64) -> Option<Aabb> {
    let sign = if a.x_axis.x < 0.0 { -1.0 } else { 1.0 };
    let (a, b, c) = (*a * sign, b * sign, c * sign);
    // Positive definite iff the leading principal minors are positive.
    let m1 = a.x_axis.x;
    let m2 = a.x_axis.x * a.y_axis.y - a.x_axis.y * a.y_axis.x;
    let m3 = a.determinant();
    if !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0) {
        return None;
    }
    let inv = a.inverse();
    let x0 = -(inv * b);
    let k = b.dot(inv * b) - c;
    if k.is_nan() || k <= 0.0 {
        return None;
    }
    let h = DVec3::new(inv.x_axis.x, inv.y_axis.y, inv.z_axis.z) * k;
    let h = DVec3::new(
        h.x.max(0.0).sqrt(),
        h.y.max(0.0).sqrt(),
        h.z.max(0.0).sqrt(),
    );
    Some(Aabb::new(x0 - h, x0 + h).padded(1e-9, 0.0))
}

impl PolynomialSurface for Quadric {
    const KIND: &'static str = "quadric";

    #[inline]
    fn bounds(&self) -> Aabb {
        self.bounds
    }

    #[inline(always)]
    fn segment_poly(&self, seg: &RaySegment) -> Poly {
        self.ray_poly(seg)
    }

    /// One shared implementation of the quadratic (see the module docs).
    #[inline]
    fn solver(&self) -> Solver {
        Solver::Analytic
    }

    fn clip(&self) -> Option<Clip> {
        self.clipped.then_some(Clip {
            aabb: self.bounds,
            radius: None,
        })
    }

    fn hit_at(&self, ray: &Ray, t: f64) -> SurfaceHit {
        let p = ray.at(t);
        let e = self.eval(p);
        let n = e.grad;
        SurfaceHit::new(
            t,
            n,
            raypoly::hit_error(&e, ray, t, self.bounds.diagonal().length()),
        )
    }

    fn contains(&self, p: DVec3) -> bool {
        self.eval(p).f <= 0.0 && (!self.clipped || self.bounds.contains(p))
    }
}
