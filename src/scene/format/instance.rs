//! `instance "object" { transforms...; material "m" }`: transforms compose in
//! the order written, each line applied after the ones above it, so
//! `scale 2; translate 1 0 0` scales about the object's origin and then moves.

use kdl::KdlNode;

use super::fields::{Field, Fields};
use super::source::Source;
use super::Result;
use crate::math::{DVec3, Transform};

/// Keys of an instance body (all but `material` repeatable, in order).
pub const KEYS: &[&str] = &[
    "translate",
    "rotate",
    "rotate-x",
    "rotate-y",
    "rotate-z",
    "scale",
    "matrix",
    "material",
];

/// The transform lines (repeatable, applied in order): all of [`KEYS`] but
/// `material`.
pub const TRANSFORM_KEYS: &[&str] = KEYS.split_at(7).0;

/// The keys of a `transform` node besides its primitive child.
pub const TRANSFORM_KEYS_AND_MATERIAL: &[&str] = KEYS;

/// One transform line.
fn step(src: &Source, node: &KdlNode) -> Result<Option<Transform>> {
    let key = node.name().value();
    let field = Field::Child(node);
    let bad = |what: &str| src.error(node.span().offset(), key, format!("`{key}` {what}"));
    let axis_rotation = |axis: DVec3| -> Result<Option<Transform>> {
        let [deg] = field.array::<1>(src, key)?;
        Ok(Transform::rotate(axis, deg))
    };
    let t = match key {
        "translate" => Some(Transform::translate(DVec3::from_array(
            field.array::<3>(src, key)?,
        ))),
        "rotate" => {
            let [x, y, z, deg] = field.array::<4>(src, key)?;
            Some(
                Transform::rotate(DVec3::new(x, y, z), deg)
                    .ok_or_else(|| bad("needs a non-zero axis"))?,
            )
        }
        "rotate-x" => axis_rotation(DVec3::X)?,
        "rotate-y" => axis_rotation(DVec3::Y)?,
        "rotate-z" => axis_rotation(DVec3::Z)?,
        "scale" => {
            let s = match field.numbers(src, key)?.as_slice() {
                [s] => DVec3::splat(*s),
                [x, y, z] => DVec3::new(*x, *y, *z),
                v => return Err(bad(&format!("takes 1 or 3 numbers, found {}", v.len()))),
            };
            Some(Transform::scale(s).ok_or_else(|| bad("must not be zero on any axis"))?)
        }
        "matrix" => {
            let v = field.array::<16>(src, key)?;
            let rows = [0, 1, 2, 3].map(|r| [v[4 * r], v[4 * r + 1], v[4 * r + 2], v[4 * r + 3]]);
            Some(Transform::from_rows(rows).ok_or_else(|| {
                bad("must be an invertible affine matrix (row-major, last row 0 0 0 1)")
            })?)
        }
        _ => None,
    };
    Ok(t)
}

/// A decoded instance: the object's name, the composed transform, and the
/// fields (for the `material` override, resolved by the caller).
pub struct InstanceDesc<'a> {
    pub object: &'a str,
    pub transform: Transform,
    pub fields: Fields<'a>,
}

/// The transform lines among a node's children, composed in order (each
/// applies after the ones above it); other children are ignored here.
pub fn compose(src: &Source, node: &KdlNode) -> Result<Transform> {
    let mut transform = Transform::IDENTITY;
    for child in node.children().into_iter().flat_map(|d| d.nodes()) {
        if let Some(t) = step(src, child)? {
            transform = t.then(&transform);
        }
    }
    if Transform::from_affine(transform.m).is_none() {
        return Err(src.error(
            node.span().offset(),
            node.name().value(),
            "the composed transform is singular or not finite",
        ));
    }
    Ok(transform)
}

pub fn decode<'a>(src: &'a Source<'a>, node: &'a KdlNode) -> Result<InstanceDesc<'a>> {
    // Fields checks the keys and the argument; the transform lines are
    // repeatable, so they are then read in order from the children.
    let fields = Fields::new_repeatable(src, node, KEYS, 1, TRANSFORM_KEYS)?;
    let transform = compose(src, node)?;
    Ok(InstanceDesc {
        object: fields.argument(0, "object name")?,
        transform,
        fields,
    })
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
/// element index.
pub struct ArrayDesc<'a> {
    pub object: &'a str,
    pub transforms: Vec<Transform>,
    pub fields: Fields<'a>,
}

/// Keys of `instance-array` besides those of `instance`.
const ARRAY_KEYS: &[&str] = &[
    "count",
    "spacing",
    "origin",
    "jitter",
    "random-rotate-y",
    "seed",
];

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Uniform in [-1, 1) from a hash.
fn signed_unit(h: u64) -> f64 {
    (h >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
}

pub fn decode_array<'a>(src: &'a Source<'a>, node: &'a KdlNode) -> Result<ArrayDesc<'a>> {
    let keys: Vec<&str> = KEYS.iter().chain(ARRAY_KEYS).copied().collect();
    let fields = Fields::new_repeatable(src, node, &keys, 1, TRANSFORM_KEYS)?;
    let base = compose(src, node)?;
    let count = match fields.get("count") {
        None => return Err(fields.error("count", "`instance-array` needs `count nx [ny nz]`")),
        Some(c) => c.numbers(src, "count")?,
    };
    let counts: [f64; 3] = match count.as_slice() {
        [n] => [*n, 1.0, 1.0],
        [x, y, z] => [*x, *y, *z],
        v => {
            return Err(fields.error(
                "count",
                format!("`count` takes 1 or 3 numbers, found {}", v.len()),
            ))
        }
    };
    if counts.iter().any(|&c| c < 1.0 || c.fract() != 0.0) {
        return Err(fields.error("count", "`count` must be positive whole numbers"));
    }
    let total = counts.iter().product::<f64>();
    if total > MAX_ARRAY as f64 {
        return Err(fields.error(
            "count",
            format!("`count` asks for {total:e} instances; at most {MAX_ARRAY}"),
        ));
    }
    let spacing = fields.vec3("spacing")?.unwrap_or(DVec3::ONE);
    let origin = fields.vec3("origin")?.unwrap_or(DVec3::ZERO);
    let jitter = fields.non_negative("jitter", 0.0)?;
    let spin = fields.boolean("random-rotate-y")?.unwrap_or(false);
    let seed = fields.integer("seed", 0, u32::MAX)?.unwrap_or(0) as u64;
    let [nx, ny, nz] = counts.map(|c| c as u64);
    let mut transforms = Vec::with_capacity(total as usize);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let index = (k * ny + j) * nx + i;
                let h = mix(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ index);
                let offset = DVec3::new(
                    signed_unit(h),
                    signed_unit(mix(h ^ 1)),
                    signed_unit(mix(h ^ 2)),
                );
                let at = origin
                    + DVec3::new(i as f64, j as f64, k as f64) * spacing
                    + jitter * offset * spacing;
                let mut t = base;
                if spin {
                    let deg = 180.0 * signed_unit(mix(h ^ 3));
                    t = Transform::rotate(DVec3::Y, deg)
                        .unwrap_or_default()
                        .then(&t);
                }
                transforms.push(Transform::translate(at).then(&t));
            }
        }
    }
    Ok(ArrayDesc {
        object: fields.argument(0, "object name")?,
        transforms,
        fields,
    })
}
