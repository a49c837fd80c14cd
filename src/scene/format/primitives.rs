//! The primitive registry: the node names that make geometry, each with its
//! keys and a decoder to a [`ShapeDesc`]. Decoding is separate from building
//! (turning a description into `world::Geometry`, which may load files), so a
//! composite primitive later (CSG `union { ... }`, `group`) decodes its
//! children with [`decode`] and builds them with the same code.
//!
//! To add a primitive: add a [`ShapeDesc`] variant, a decoder, a row in
//! [`PRIMITIVES`], and its build arm in `super::build`.

use std::path::PathBuf;

use kdl::KdlNode;

use super::fields::Fields;
use super::materials::Materials;
use super::source::Source;
use super::Result;
use crate::shapes::plane::Plane;
use crate::shapes::sphere::Sphere;

/// Default edge length of a `plane` (a plane must be finite to live in a BVH).
pub const DEFAULT_PLANE_SIZE: f64 = 100.0;

/// A decoded primitive, before building.
#[derive(Clone, Debug)]
pub enum ShapeDesc {
    Sphere(Sphere),
    Plane(Plane),
    /// A mesh file, resolved against the scene's directory.
    Mesh {
        path: PathBuf,
    },
}

#[derive(Clone, Debug)]
pub struct PrimitiveDesc {
    pub shape: ShapeDesc,
    /// The `material` key, resolved; `None` means the default (or, for a
    /// mesh, the file's own materials).
    pub material: Option<u32>,
    /// Where the node is, for errors found while building.
    pub offset: usize,
}

struct Kind {
    name: &'static str,
    /// Keys besides `material`, which every primitive takes.
    keys: &'static [&'static str],
    /// Positional arguments of the node itself (a path for `mesh`).
    arity: usize,
    decode: fn(&Fields, &Context) -> Result<ShapeDesc>,
}

/// What decoders may need from the scene.
pub struct Context<'a> {
    pub src: &'a Source<'a>,
    pub materials: &'a Materials,
}

const PRIMITIVES: &[Kind] = &[
    Kind {
        name: "sphere",
        keys: &["center", "radius", "material"],
        arity: 0,
        decode: sphere,
    },
    Kind {
        name: "plane",
        keys: &["point", "normal", "size", "material"],
        arity: 0,
        decode: plane,
    },
    Kind {
        name: "mesh",
        keys: &["material"],
        arity: 1,
        decode: mesh,
    },
];

pub fn is_primitive(name: &str) -> bool {
    PRIMITIVES.iter().any(|k| k.name == name)
}

pub fn names() -> impl Iterator<Item = &'static str> {
    PRIMITIVES.iter().map(|k| k.name)
}

/// Decodes a primitive node; `None` if the name is not a primitive.
pub fn decode(cx: &Context, node: &KdlNode) -> Option<Result<PrimitiveDesc>> {
    let kind = PRIMITIVES.iter().find(|k| k.name == node.name().value())?;
    Some((|| {
        let f = Fields::new(cx.src, node, kind.keys, kind.arity)?;
        Ok(PrimitiveDesc {
            shape: (kind.decode)(&f, cx)?,
            material: cx.materials.resolve(&f, "material")?,
            offset: node.span().offset(),
        })
    })())
}

fn sphere(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let center = f.vec3("center")?.unwrap_or_default();
    let radius = f.number("radius")?.unwrap_or(1.0);
    f.check("radius", radius > 0.0, "positive")?;
    Ok(ShapeDesc::Sphere(Sphere::new(center, radius)))
}

fn plane(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let point = f.vec3("point")?.unwrap_or_default();
    let normal = f.direction("normal")?.unwrap_or(crate::math::DVec3::Y);
    let size = f.number("size")?.unwrap_or(DEFAULT_PLANE_SIZE);
    f.check("size", size > 0.0, "positive")?;
    Ok(ShapeDesc::Plane(Plane::new(point, normal, 0.5 * size)))
}

fn mesh(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let rel = f.argument(0, "path")?;
    let dir = cx.src.path.parent().unwrap_or(std::path::Path::new(""));
    Ok(ShapeDesc::Mesh {
        path: dir.join(rel),
    })
}
