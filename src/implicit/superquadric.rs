//! Superquadrics (the lecture's formulas, `|x|^p` throughout), as implicit
//! surfaces over the tape machinery of [`crate::implicit`]:
//!
//! - super-ellipsoid `|x/a|^p + |y/b|^q + |z/c|^r = 1`;
//! - super-hyperboloid `|x/a|^p + |y/b|^q - |z/c|^r = 1`, clipped by a box
//!   (its faces cap the solid);
//! - super-toroid `|d - (|x/a|^m + |y/b|^n)^q|^r + |z/c|^p = e²`.
//!
//! `F < 0` inside. Intersection is the interval root isolation of
//! [`crate::implicit::solve`]: no fixed step, and the cusps of exponents
//! `<= 1` (where `F'` is unbounded) only make the derivative enclosure wide,
//! which makes the solver subdivide, never skip. Exponents are accepted in
//! `[0.01, 100]`.

use crate::implicit::tape::{Node, TapeBuilder};
use crate::implicit::ImplicitSurface;
use crate::math::{Aabb, DVec3};

pub const MIN_EXPONENT: f64 = 0.01;
pub const MAX_EXPONENT: f64 = 100.0;

/// `|v / s|^p`.
fn term(b: &mut TapeBuilder, v: Node, s: f64, p: f64) -> Node {
    let k = b.konst(1.0 / s);
    let u = b.mul(v, k);
    let a = b.abs(u);
    b.powc(a, p)
}

/// A box that strictly contains the zero set, so no cap shows: the surface
/// touches `[-a, a]` where `F = 0` exactly; a relative 1e-9 is far above the
/// rounding of a box entry point.
fn padded(r: DVec3) -> Aabb {
    Aabb::new(-r, r).padded(1e-9, 0.0)
}

pub fn superellipsoid(radii: DVec3, p: DVec3) -> ImplicitSurface {
    let mut b = TapeBuilder::new();
    let (x, y, z) = (b.x(), b.y(), b.z());
    let tx = term(&mut b, x, radii.x, p.x);
    let ty = term(&mut b, y, radii.y, p.y);
    let tz = term(&mut b, z, radii.z, p.z);
    let s = b.add(tx, ty);
    let s = b.add(s, tz);
    let one = b.konst(1.0);
    let f = b.sub(s, one);
    ImplicitSurface::new("superellipsoid", b.finish(f), padded(radii))
}

/// Barr's (and POV-Ray's `superellipsoid { <e, n> }`) form with two shape
/// exponents: `(|x/a|^(2/e) + |y/b|^(2/e))^(e/n) + |z/c|^(2/n) = 1`; small
/// `e, n` are boxy, 1 is the sphere, 2 the octahedron, larger pinch into
/// stars (cusps once `2/e <= 1`).
pub fn superellipsoid_en(radii: DVec3, e: f64, n: f64) -> ImplicitSurface {
    let mut b = TapeBuilder::new();
    let (x, y, z) = (b.x(), b.y(), b.z());
    let tx = term(&mut b, x, radii.x, 2.0 / e);
    let ty = term(&mut b, y, radii.y, 2.0 / e);
    let s = b.add(tx, ty);
    let s = b.powc(s, e / n);
    let tz = term(&mut b, z, radii.z, 2.0 / n);
    let s = b.add(s, tz);
    let one = b.konst(1.0);
    let f = b.sub(s, one);
    ImplicitSurface::new("superellipsoid", b.finish(f), padded(radii))
}

pub fn superhyperboloid(radii: DVec3, p: DVec3, clip: Aabb) -> ImplicitSurface {
    let mut b = TapeBuilder::new();
    let (x, y, z) = (b.x(), b.y(), b.z());
    let tx = term(&mut b, x, radii.x, p.x);
    let ty = term(&mut b, y, radii.y, p.y);
    let tz = term(&mut b, z, radii.z, p.z);
    let s = b.add(tx, ty);
    let s = b.sub(s, tz);
    let one = b.konst(1.0);
    let f = b.sub(s, one);
    ImplicitSurface::new("superhyperboloid", b.finish(f), clip)
}

/// Parameters of the lecture's super-toroid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Supertoroid {
    pub radii: DVec3,
    pub m: f64,
    pub n: f64,
    pub q: f64,
    pub r: f64,
    pub p: f64,
    pub d: f64,
    pub e: f64,
}

pub fn supertoroid(s: &Supertoroid) -> ImplicitSurface {
    let mut b = TapeBuilder::new();
    let (x, y, z) = (b.x(), b.y(), b.z());
    let tx = term(&mut b, x, s.radii.x, s.m);
    let ty = term(&mut b, y, s.radii.y, s.n);
    let rho = b.add(tx, ty);
    let rho = b.powc(rho, s.q);
    let d = b.konst(s.d);
    let ring = b.sub(d, rho);
    let ring = b.abs(ring);
    let ring = b.powc(ring, s.r);
    let tz = term(&mut b, z, s.radii.z, s.p);
    let sum = b.add(ring, tz);
    let e2 = b.konst(s.e * s.e);
    let f = b.sub(sum, e2);
    // On the surface |d - rho|^r <= e², so rho <= d + e^(2/r), hence
    // |x/a|^m <= rho^(1/q); and |z/c|^p <= e².
    let rho_max = s.d + (s.e * s.e).powf(1.0 / s.r);
    let ext = DVec3::new(
        s.radii.x * rho_max.powf(1.0 / (s.q * s.m)),
        s.radii.y * rho_max.powf(1.0 / (s.q * s.n)),
        s.radii.z * (s.e * s.e).powf(1.0 / s.p),
    );
    ImplicitSurface::new("supertoroid", b.finish(f), padded(ext))
}
