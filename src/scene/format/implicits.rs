//! Decoders of the non-polynomial implicit primitives: `superellipsoid`,
//! `superhyperboloid`, `supertoroid`, `ratioellipsoid`, `implicit`,
//! `implicit-2d` (rows in `primitives::PRIMITIVES`; keys in
//! `docs/scene-format.md`).

use std::sync::Arc;

use super::fields::Fields;
use super::primitives::{Context, ShapeDesc};
use super::Result;
use crate::implicit::extrude::Extruded2d;
use crate::implicit::solve::{Method, MAX_EVALS};
use crate::implicit::superellipsoid::Superellipsoid;
use crate::implicit::superquadric::{self, Supertoroid, MAX_EXPONENT, MIN_EXPONENT};
use crate::implicit::{parse, NormalMode};
use crate::math::{DVec2, DVec3};
use crate::shapes::ratioquadric::RatioEllipsoid;

fn radii(f: &Fields) -> Result<DVec3> {
    let r = f.vec3("radii")?.unwrap_or(DVec3::ONE);
    f.check("radii", r.min_element() > 0.0, "three positive numbers")?;
    Ok(r)
}

fn exponent_ok(p: f64) -> bool {
    (MIN_EXPONENT..=MAX_EXPONENT).contains(&p)
}

fn exponents(f: &Fields) -> Result<DVec3> {
    let p = f.vec3("exponents")?;
    let p = f.required("exponents", p)?;
    f.check(
        "exponents",
        p.to_array().iter().all(|&v| exponent_ok(v)),
        "three numbers in [0.01, 100]",
    )?;
    Ok(p)
}

fn exponent(f: &Fields, key: &'static str, default: f64) -> Result<f64> {
    let v = f.number(key)?.unwrap_or(default);
    f.check(key, exponent_ok(v), "in [0.01, 100]")?;
    Ok(v)
}

pub fn superellipsoid(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let s = match (f.has("exponents")?, f.array::<2>("shape")?) {
        (true, Some(_)) => {
            return Err(f.error("shape", "give `exponents p q r` or `shape e n`, not both"))
        }
        (false, Some([e, n])) => {
            f.check(
                "shape",
                exponent_ok(2.0 / e) && exponent_ok(2.0 / n),
                "two numbers in [0.02, 200] (Barr's e n)",
            )?;
            Superellipsoid::barr(radii(f)?, e, n)
        }
        _ => Superellipsoid::new(radii(f)?, exponents(f)?),
    };
    Ok(ShapeDesc::Shape(Arc::new(s)))
}

pub fn superhyperboloid(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let clip = f.aabb("box")?;
    let clip = f.required("box", clip).map_err(|mut e| {
        e.message
            .push_str(" (`box x0 y0 z0 x1 y1 z1`: a super-hyperboloid is unbounded; the box clips and caps it)");
        e
    })?;
    let s = superquadric::superhyperboloid(radii(f)?, exponents(f)?, clip);
    Ok(ShapeDesc::Shape(Arc::new(s)))
}

pub fn supertoroid(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let t = Supertoroid {
        radii: radii(f)?,
        m: exponent(f, "m", 2.0)?,
        n: exponent(f, "n", 2.0)?,
        q: exponent(f, "q", 0.5)?,
        r: exponent(f, "r", 2.0)?,
        p: exponent(f, "p", 2.0)?,
        d: f.number("d")?.unwrap_or(1.0),
        e: f.number("e")?.unwrap_or(0.25),
    };
    f.check("d", t.d > 0.0, "positive")?;
    f.check("e", t.e > 0.0, "positive")?;
    Ok(ShapeDesc::Shape(Arc::new(superquadric::supertoroid(&t))))
}

pub fn ratioellipsoid(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let r = RatioEllipsoid::new(radii(f)?, exponents(f)?);
    Ok(ShapeDesc::Shape(Arc::new(r)))
}

/// The `equation` string (with its `params`), parsed; errors point into the
/// string. Shared with the blob decoder's implicit leaves.
pub(super) fn equation(f: &Fields) -> Result<parse::Expr> {
    let eq = f.string("equation")?;
    let eq = f.required("equation", eq)?;
    let params = f.params()?;
    parse::parse(eq, &params).map_err(|e| {
        let at = f.string_start("equation", eq) + e.pos;
        f.src.error(at, "equation", e.message)
    })
}

/// Most tape evaluations a ray may be given (`budget`): 2^24 evaluations
/// of a long tape are already seconds for one ray.
pub const MAX_BUDGET: u32 = 1 << 24;

pub fn implicit(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let expr = equation(f)?;
    let bounds = f.aabb("bounds")?;
    let bounds = f.required("bounds", bounds).map_err(|mut e| {
        e.message
            .push_str(" (`bounds x0 y0 z0 x1 y1 z1`: the solid is { F < 0 } inside this box)");
        e
    })?;
    let method = match f.string("method")?.unwrap_or("interval") {
        "interval" => Method::Interval,
        "lipschitz" => Method::Lipschitz,
        other => {
            return Err(f.error(
                "method",
                format!("unknown method `{other}` (interval|lipschitz)"),
            ))
        }
    };
    let normals = match super::surfaces::normal_kind(f)? {
        super::surfaces::NormalKind::Gradient => NormalMode::AutoDiff,
        super::surfaces::NormalKind::CentralDifference => NormalMode::Central,
    };
    let budget = f.integer("budget", 1, MAX_BUDGET)?.unwrap_or(MAX_EVALS);
    let o = cx.overrides;
    let mut b = crate::implicit::TapeBuilder::new();
    let out = parse::emit(&mut b, &expr);
    let s = crate::implicit::ImplicitSurface::new("implicit", b.finish(out), bounds)
        .with_method(o.implicit_method.unwrap_or(method))
        .with_normals(o.implicit_normal.unwrap_or(normals))
        .with_budget(o.implicit_budget.unwrap_or(budget));
    Ok(ShapeDesc::Shape(Arc::new(s)))
}

pub fn implicit_2d(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let expr = equation(f)?;
    let v = f.array::<4>("bounds")?;
    let v = f.required("bounds", v)?;
    let (lo, hi) = (DVec2::new(v[0], v[1]), DVec2::new(v[2], v[3]));
    f.check(
        "bounds",
        lo.cmplt(hi).all(),
        "`x0 y0 x1 y1` with x0 < x1, y0 < y1",
    )?;
    let depth = f.number("depth")?.unwrap_or(1.0);
    f.check("depth", depth > 0.0, "positive")?;
    let s = Extruded2d::new(&expr, lo, hi, depth);
    f.check(
        "equation",
        s.piece_count() > 0,
        "a curve that meets `bounds`",
    )?;
    Ok(ShapeDesc::Shape(Arc::new(s)))
}
