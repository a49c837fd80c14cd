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

/// The transform lines (repeatable, applied in order).
pub const TRANSFORM_KEYS: &[&str] = &["translate", "rotate", "rotate-x", "rotate-y", "rotate-z", "scale", "matrix"];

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
