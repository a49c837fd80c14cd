//! Decoders of the polynomial primitives: `quadric`, `torus`, `algebraic`
//! (rows in `primitives::PRIMITIVES`; keys in `docs/scene-format.md`).

use std::sync::Arc;

use super::fields::Fields;
use super::primitives::{Context, ShapeDesc};
use super::Result;
use crate::math::{Aabb, DVec3};
use crate::poly::Solver;
use crate::scene::overrides::AlgebraicNormal;
use crate::shapes::algebraic::{parse, Algebraic, NormalMethod};
use crate::shapes::quadric::{Quadric, QuadricError, QuadricForm};
use crate::shapes::torus::Torus;

/// The `solver` key, checked as written, then replaced by `forced` if the
/// scene is loaded with an override for this kind.
fn solver(f: &Fields, forced: Option<Solver>) -> Result<Solver> {
    let written = match f.string("solver")? {
        None => Solver::Auto,
        Some(s) => s.parse().map_err(|e: String| f.error("solver", e))?,
    };
    Ok(forced.unwrap_or(written))
}

pub fn quadric(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let form_name = f.string("form")?;
    let clip = f.aabb("clip")?;
    let clip_z = f.array::<2>("clip-z")?;
    if let Some([z0, z1]) = clip_z {
        f.check("clip-z", z0 < z1, "`z0 z1` with z0 < z1")?;
    }
    let general = f.has("matrix")? || f.has("coefficients")?;
    let form_name = form_name.unwrap_or(if general { "general" } else { "sphere" });
    let form = QuadricForm::NAMED
        .iter()
        .find(|(n, _)| *n == form_name)
        .map(|&(_, v)| v)
        .ok_or_else(|| {
            let names: Vec<&str> = QuadricForm::NAMED.iter().map(|(n, _)| *n).collect();
            f.error(
                "form",
                format!(
                    "unknown form `{form_name}`; expected one of: {}",
                    names.join(", ")
                ),
            )
        })?;
    let built = if form == QuadricForm::General {
        for k in ["center", "radii", "radius", "clip-z"] {
            if f.has(k)? {
                return Err(f.error(k, format!("`{k}` is for the named forms, not `general`")));
            }
        }
        match (f.array::<16>("matrix")?, f.array::<10>("coefficients")?) {
            (Some(m), None) => {
                let rows = [
                    [m[0], m[1], m[2], m[3]],
                    [m[4], m[5], m[6], m[7]],
                    [m[8], m[9], m[10], m[11]],
                    [m[12], m[13], m[14], m[15]],
                ];
                Quadric::from_matrix(rows, clip)
            }
            (None, Some(k)) => Quadric::from_coefficients(k, clip),
            (Some(_), Some(_)) => {
                return Err(f.error("coefficients", "give `matrix` or `coefficients`, not both"))
            }
            (None, None) => {
                return Err(f.error("form", "`general` needs `matrix` or `coefficients`"))
            }
        }
    } else {
        for k in ["matrix", "coefficients"] {
            if f.has(k)? {
                return Err(f.error(k, format!("`{k}` needs form \"general\"")));
            }
        }
        let center = f.vec3("center")?.unwrap_or_default();
        let radii = match (f.vec3("radii")?, f.number("radius")?) {
            (Some(_), Some(_)) => {
                return Err(f.error("radius", "give `radius` or `radii`, not both"))
            }
            (Some(r), None) => r,
            (None, Some(r)) => DVec3::splat(r),
            (None, None) => DVec3::ONE,
        };
        let key = if f.has("radii")? { "radii" } else { "radius" };
        f.check(key, radii.min_element() > 0.0, "positive")?;
        if form_name == "sphere" && (radii.x != radii.y || radii.y != radii.z) {
            return Err(f.error("radii", "a sphere has one radius; use form \"ellipsoid\""));
        }
        Quadric::named(form, center, radii, clip, clip_z.map(|[a, b]| (a, b)))
    };
    match built {
        Ok(q) => Ok(ShapeDesc::Shape(Arc::new(q))),
        Err(QuadricError::Unbounded) => Err(f.error(
            "clip",
            format!(
                "`quadric` form \"{form_name}\" is unbounded: give `clip x0 y0 z0 x1 y1 z1`{}",
                if form == QuadricForm::General {
                    ""
                } else {
                    " or `clip-z z0 z1`"
                }
            ),
        )),
        Err(QuadricError::Empty) => Err(f.error(
            if clip.is_some() { "clip" } else { "form" },
            "nothing of the quadric lies inside its clip region (or it has no real points)",
        )),
    }
}

pub fn torus(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let major = f.number("major")?.unwrap_or(1.0);
    let minor = f.number("minor")?.unwrap_or(0.25);
    f.check("major", major > 0.0, "positive")?;
    f.check("minor", minor > 0.0, "positive")?;
    Ok(ShapeDesc::Shape(Arc::new(Torus::new(
        major,
        minor,
        solver(f, cx.overrides.torus_solver)?,
    ))))
}

pub fn algebraic(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let equation = f.string("equation")?;
    let equation = f.required("equation", equation)?;
    let params: Vec<(String, f64)> = f.params()?.into_iter().collect();
    let poly = parse::parse(equation, &params).map_err(|e| {
        let at = f.string_start("equation", equation) + e.offset;
        f.src.error(at, "equation", e.message)
    })?;
    let bounds = f.aabb("bounds")?;
    let bounds = f.required("bounds", bounds).map_err(|mut e| {
        e.message.push_str(
            " (`bounds x0 y0 z0 x1 y1 z1`: an algebraic surface's extent is not derived; it clips the surface)",
        );
        e
    })?;
    let clip_radius = f.number("clip-radius")?;
    if let Some(r) = clip_radius {
        f.check("clip-radius", r > 0.0, "positive")?;
        let inter = bounds.intersection(Aabb::new(DVec3::splat(-r), DVec3::splat(r)));
        f.check(
            "clip-radius",
            !inter.is_empty(),
            "large enough to meet `bounds`",
        )?;
    }
    let normals = match normal_kind(f)? {
        NormalKind::Gradient => {
            if f.has("normal-step")? {
                return Err(f.error(
                    "normal-step",
                    "`normal-step` needs normal \"central-difference\"",
                ));
            }
            NormalMethod::Gradient
        }
        NormalKind::CentralDifference => {
            let h = f
                .number("normal-step")?
                .unwrap_or_else(|| NormalMethod::default_step(&bounds));
            f.check("normal-step", h > 0.0, "positive")?;
            NormalMethod::CentralDifference { h }
        }
    };
    let normals = match (cx.overrides.algebraic_normal, normals) {
        (None, n) => n,
        (Some(AlgebraicNormal::Gradient), _) => NormalMethod::Gradient,
        (Some(AlgebraicNormal::CentralDifference), n @ NormalMethod::CentralDifference { .. }) => n,
        (Some(AlgebraicNormal::CentralDifference), NormalMethod::Gradient) => {
            NormalMethod::CentralDifference {
                h: NormalMethod::default_step(&bounds),
            }
        }
    };
    Ok(ShapeDesc::Shape(Arc::new(Algebraic::new(
        poly,
        bounds,
        clip_radius,
        solver(f, cx.overrides.algebraic_solver)?,
        normals,
    ))))
}

/// How a surface's normal is taken, as the `normal` key of `algebraic` and
/// `implicit` spells it: one vocabulary for both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum NormalKind {
    /// `"gradient"` (alias `"autodiff"`): the exact gradient, of the
    /// expanded polynomial or by forward-mode AD on the tape.
    Gradient,
    /// `"central-difference"` (alias `"central"`): the lecture's central
    /// differences.
    CentralDifference,
}

/// The `normal` key, `gradient` when absent.
pub(super) fn normal_kind(f: &Fields) -> Result<NormalKind> {
    match f.string("normal")?.unwrap_or("gradient") {
        "gradient" | "autodiff" => Ok(NormalKind::Gradient),
        "central-difference" | "central" => Ok(NormalKind::CentralDifference),
        other => Err(f.error(
            "normal",
            format!(
                "unknown normal `{other}`; expected gradient or central-difference \
                 (autodiff and central are accepted for them)"
            ),
        )),
    }
}
