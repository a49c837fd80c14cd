//! `instance "object" { transforms...; material "m" }`: transforms compose in
//! the order written, each line applied after the ones above it, so
//! `scale 2; translate 1 0 0` scales about the object's origin and then moves.

use crate::math::hash::{mix64, signed_unit};
use crate::scene::kdl::Node;

use super::fields::{Field, Fields};
use super::materials::Materials;
use super::source::Source;
use super::Result;
use crate::math::{DVec3, Transform};
use crate::world::Affine32;
use glam::DAffine3;
use rayon::prelude::*;

/// What a transform line does. Blob nodes read the same lines as
/// similarities (`super::blobs`).
#[derive(Clone, Copy)]
pub enum Line {
    Translate,
    Rotate,
    /// `rotate-x`, `rotate-y`, `rotate-z`: about a coordinate axis.
    AxisRotation(DVec3),
    Scale,
    Matrix,
}

impl Line {
    pub fn is_rotation(self) -> bool {
        matches!(self, Line::Rotate | Line::AxisRotation(_))
    }
}

/// The transform lines, by key.
pub const LINES: &[(&str, Line)] = &[
    ("translate", Line::Translate),
    ("rotate", Line::Rotate),
    ("rotate-x", Line::AxisRotation(DVec3::X)),
    ("rotate-y", Line::AxisRotation(DVec3::Y)),
    ("rotate-z", Line::AxisRotation(DVec3::Z)),
    ("scale", Line::Scale),
    ("matrix", Line::Matrix),
];

/// One transform line's transform.
fn step(src: &Source, line: Line, field: Field, key: &str) -> Result<Transform> {
    let bad = |what: &str| src.error(field.offset(), key, format!("`{key}` {what}"));
    let rotation = |axis: DVec3, deg: f64| {
        Transform::rotate(axis, deg).ok_or_else(|| bad("needs a non-zero axis"))
    };
    match line {
        Line::Translate => Ok(Transform::translate(DVec3::from_array(
            field.array::<3>(src, key)?,
        ))),
        Line::Rotate => {
            let [x, y, z, deg] = field.array::<4>(src, key)?;
            rotation(DVec3::new(x, y, z), deg)
        }
        Line::AxisRotation(axis) => rotation(axis, field.array::<1>(src, key)?[0]),
        Line::Scale => {
            let s = match field.numbers(src, key)?.as_slice() {
                [s] => DVec3::splat(*s),
                [x, y, z] => DVec3::new(*x, *y, *z),
                v => return Err(bad(&format!("takes 1 or 3 numbers, found {}", v.len()))),
            };
            Transform::scale(s).ok_or_else(|| bad("must not be zero on any axis"))
        }
        Line::Matrix => {
            let v = field.array::<16>(src, key)?;
            let rows = [0, 1, 2, 3].map(|r| [v[4 * r], v[4 * r + 1], v[4 * r + 2], v[4 * r + 3]]);
            Transform::from_rows(rows).ok_or_else(|| {
                bad("must be an invertible affine matrix (row-major, last row 0 0 0 1)")
            })
        }
    }
}

/// The node's transform lines, composed in order (each applies after the
/// ones above it).
pub fn compose(f: &Fields) -> Result<Transform> {
    let mut transform = Transform::IDENTITY;
    for (field, line) in f.lines(LINES) {
        transform = step(f.src, line, field, field.key())?.then(&transform);
    }
    if Transform::from_affine(transform.m).is_none() {
        return Err(f.src.error(
            f.node.span.start,
            f.kind(),
            "the composed transform is singular or not finite",
        ));
    }
    Ok(transform)
}

/// One placement: the object's name, the composed transform, and the
/// `material` override.
pub struct Placement<'a> {
    pub object: &'a str,
    pub transform: Transform,
    pub material: Option<u32>,
}

/// What `instance` and `instance-array` share: the object's name, the
/// transform lines and `material`.
pub(super) fn placement<'a>(f: &Fields<'a>, materials: &Materials) -> Result<Placement<'a>> {
    Ok(Placement {
        object: f.argument(0, "object name")?,
        transform: compose(f)?,
        material: materials.resolve(f, "material")?,
    })
}

/// `instance "object" { <transform lines>; material "m" }`.
pub fn decode<'a>(
    src: &'a Source<'a>,
    materials: &Materials,
    node: &'a Node<'a>,
) -> Result<Placement<'a>> {
    Fields::decode(src, node, |f| placement(f, materials))
}

/// Largest `instance-array`: beyond this the flattened instance table alone
/// would need tens of gigabytes.
pub const MAX_ARRAY: u64 = 1 << 27;

/// A decoded `instance-array "object" { count nx ny nz; spacing dx dy dz;
/// origin x y z; jitter f; random-rotate-y #true; seed n; <transform lines>;
/// material "m" }`: element (i, j, k) is the object under the transform
/// lines, then (optionally) a random rotation about y, then moved to
/// `origin + (i, j, k) * spacing` plus a random offset of up to `jitter`
/// times the spacing. The randomness is a fixed function of `seed` and the
/// element index. Elements are computed in f64 and stored as f32 records
/// ([`Affine32`]), in parallel, straight into the one list the world keeps.
pub struct ArrayDesc<'a> {
    pub object: &'a str,
    pub placements: Vec<Affine32>,
    pub material: Option<u32>,
}

pub fn decode_array<'a>(
    src: &'a Source<'a>,
    materials: &Materials,
    node: &'a Node<'a>,
) -> Result<ArrayDesc<'a>> {
    Fields::decode(src, node, |f| {
        let base = placement(f, materials)?;
        Ok(ArrayDesc {
            object: base.object,
            placements: grid(f, &base.transform)?,
            material: base.material,
        })
    })
}

/// `count nx [ny nz]`: the grid's size on each axis.
fn counts(f: &Fields) -> Result<[u64; 3]> {
    let count = match f.field("count")? {
        None => return Err(f.error("count", "`instance-array` needs `count nx [ny nz]`")),
        Some(c) => c.numbers(f.src, "count")?,
    };
    let counts: [f64; 3] = match count.as_slice() {
        [n] => [*n, 1.0, 1.0],
        [x, y, z] => [*x, *y, *z],
        v => {
            return Err(f.error(
                "count",
                format!("`count` takes 1 or 3 numbers, found {}", v.len()),
            ))
        }
    };
    if counts.iter().any(|&c| c < 1.0 || c.fract() != 0.0) {
        return Err(f.error("count", "`count` must be positive whole numbers"));
    }
    let total = counts.iter().product::<f64>();
    if total > MAX_ARRAY as f64 {
        return Err(f.error(
            "count",
            format!("`count` asks for {total:e} instances; at most {MAX_ARRAY}"),
        ));
    }
    Ok(counts.map(|c| c as u64))
}

/// The grid's elements, each after `base`.
fn grid(f: &Fields, base: &Transform) -> Result<Vec<Affine32>> {
    let [nx, ny, nz] = counts(f)?;
    let spacing = f.vec3("spacing")?.unwrap_or(DVec3::ONE);
    let origin = f.vec3("origin")?.unwrap_or(DVec3::ZERO);
    let jitter = f.non_negative("jitter", 0.0)?;
    let spin = f.boolean("random-rotate-y")?.unwrap_or(false);
    let seed = f.integer("seed", 0, u32::MAX)?.unwrap_or(0) as u64;
    let element = |index: usize| {
        let index = index as u64;
        let (i, j, k) = (index % nx, (index / nx) % ny, index / (nx * ny));
        let h = mix64(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ index);
        let offset = DVec3::new(
            signed_unit(h),
            signed_unit(mix64(h ^ 1)),
            signed_unit(mix64(h ^ 2)),
        );
        let at =
            origin + DVec3::new(i as f64, j as f64, k as f64) * spacing + jitter * offset * spacing;
        let mut m = base.m;
        if spin {
            let deg = 180.0 * signed_unit(mix64(h ^ 3));
            m = DAffine3::from_axis_angle(DVec3::Y, deg.to_radians()) * m;
        }
        Affine32::from_affine(&(DAffine3::from_translation(at) * m))
    };
    let mut placements = Vec::new();
    (0..(nx * ny * nz) as usize)
        .into_par_iter()
        .map(element)
        .collect_into_vec(&mut placements);
    Ok(placements)
}
