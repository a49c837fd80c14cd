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
use std::sync::Arc;

use crate::csg::CsgOp;
use crate::math::Transform;
use crate::shapes::cuboid::Cuboid;
use crate::shapes::plane::Plane;
use crate::shapes::sphere::Sphere;
use crate::shapes::Shape;

/// Default edge length of a `plane` (a plane must be finite to live in a BVH).
pub const DEFAULT_PLANE_SIZE: f64 = 100.0;

/// A decoded primitive, before building.
#[derive(Clone, Debug)]
pub enum ShapeDesc {
    /// Any analytic shape, ready to use (most primitives decode to this).
    Shape(Arc<dyn Shape>),
    /// A mesh file, resolved against the scene's directory.
    Mesh { path: PathBuf },
    /// A CSG node over two or more operands (folded left to right).
    Csg {
        op: CsgOp,
        operands: Vec<PrimitiveDesc>,
    },
    /// One primitive under a transform (`transform { translate ..; sphere {..} }`).
    Transformed {
        transform: Transform,
        child: Box<PrimitiveDesc>,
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
    /// Composite nodes (CSG, `transform`) also take primitives as children,
    /// any number of them, which their decoder reads in order.
    composite: bool,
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
    /// Scene time in seconds (`frame / fps`), for keyframed values.
    pub time: f64,
}

const PRIMITIVES: &[Kind] = &[
    Kind {
        name: "sphere",
        composite: false,
        keys: &["center", "radius", "material"],
        arity: 0,
        decode: sphere,
    },
    Kind {
        name: "plane",
        composite: false,
        keys: &["point", "normal", "size", "material"],
        arity: 0,
        decode: plane,
    },
    Kind {
        name: "mesh",
        composite: false,
        keys: &["material"],
        arity: 1,
        decode: mesh,
    },
    Kind {
        name: "box",
        composite: false,
        keys: &["min", "max", "material"],
        arity: 0,
        decode: cuboid,
    },
    Kind {
        name: "quadric",
        composite: false,
        keys: super::surfaces::QUADRIC_KEYS,
        arity: 0,
        decode: super::surfaces::quadric,
    },
    Kind {
        name: "torus",
        composite: false,
        keys: super::surfaces::TORUS_KEYS,
        arity: 0,
        decode: super::surfaces::torus,
    },
    Kind {
        name: "algebraic",
        composite: false,
        keys: super::surfaces::ALGEBRAIC_KEYS,
        arity: 0,
        decode: super::surfaces::algebraic,
    },
    Kind {
        name: "superellipsoid",
        composite: false,
        keys: super::implicits::SUPERELLIPSOID_KEYS,
        arity: 0,
        decode: super::implicits::superellipsoid,
    },
    Kind {
        name: "superhyperboloid",
        composite: false,
        keys: super::implicits::SUPERHYPERBOLOID_KEYS,
        arity: 0,
        decode: super::implicits::superhyperboloid,
    },
    Kind {
        name: "supertoroid",
        composite: false,
        keys: super::implicits::SUPERTOROID_KEYS,
        arity: 0,
        decode: super::implicits::supertoroid,
    },
    Kind {
        name: "ratioellipsoid",
        composite: false,
        keys: super::implicits::RATIOELLIPSOID_KEYS,
        arity: 0,
        decode: super::implicits::ratioellipsoid,
    },
    Kind {
        name: "implicit",
        composite: false,
        keys: super::implicits::IMPLICIT_KEYS,
        arity: 0,
        decode: super::implicits::implicit,
    },
    Kind {
        name: "implicit-2d",
        composite: false,
        keys: super::implicits::IMPLICIT_2D_KEYS,
        arity: 0,
        decode: super::implicits::implicit_2d,
    },
    Kind {
        name: "union",
        composite: true,
        keys: &["material"],
        arity: 0,
        decode: csg_union,
    },
    Kind {
        name: "intersection",
        composite: true,
        keys: &["material"],
        arity: 0,
        decode: csg_intersection,
    },
    Kind {
        name: "difference",
        composite: true,
        keys: &["material"],
        arity: 0,
        decode: csg_difference,
    },
    Kind {
        name: "blob",
        composite: false,
        keys: super::blobs::BLOB_KEYS,
        arity: 0,
        decode: super::blobs::blob,
    },
    Kind {
        name: "transform",
        composite: true,
        keys: super::instance::TRANSFORM_KEYS_AND_MATERIAL,
        arity: 0,
        decode: transformed,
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
        let f = if kind.composite {
            let keys: Vec<&str> = kind.keys.iter().copied().chain(names()).collect();
            let repeatable: Vec<&str> = names()
                .chain(super::instance::TRANSFORM_KEYS.iter().copied())
                .collect();
            Fields::new_repeatable(cx.src, node, &keys, kind.arity, &repeatable)?
        } else if kind.name == "blob" {
            Fields::new_repeatable(
                cx.src,
                node,
                kind.keys,
                kind.arity,
                super::blobs::BLOB_REPEATABLE,
            )?
        } else {
            Fields::new(cx.src, node, kind.keys, kind.arity)?
        };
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
    Ok(ShapeDesc::Shape(Arc::new(Sphere::new(center, radius))))
}

fn plane(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let point = f.vec3("point")?.unwrap_or_default();
    let normal = f.direction("normal")?.unwrap_or(crate::math::DVec3::Y);
    let size = f.number("size")?.unwrap_or(DEFAULT_PLANE_SIZE);
    f.check("size", size > 0.0, "positive")?;
    Ok(ShapeDesc::Shape(Arc::new(Plane::new(
        point,
        normal,
        0.5 * size,
    ))))
}

fn mesh(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let rel = f.argument(0, "path")?;
    let dir = cx.src.path.parent().unwrap_or(std::path::Path::new(""));
    Ok(ShapeDesc::Mesh {
        path: dir.join(rel),
    })
}

fn cuboid(f: &Fields, _: &Context) -> Result<ShapeDesc> {
    let min = f.vec3("min")?.unwrap_or(crate::math::DVec3::splat(-1.0));
    let max = f.vec3("max")?.unwrap_or(crate::math::DVec3::splat(1.0));
    f.check(
        "max",
        min.cmplt(max).all(),
        "greater than `min` on every axis",
    )?;
    Ok(ShapeDesc::Shape(Arc::new(Cuboid::new(min, max))))
}

/// The primitive children of a composite node, in order.
fn operands(f: &Fields, cx: &Context) -> Result<Vec<PrimitiveDesc>> {
    f.node
        .children()
        .into_iter()
        .flat_map(|d| d.nodes())
        .filter_map(|child| decode(cx, child))
        .collect()
}

fn csg(op: CsgOp, f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let operands = operands(f, cx)?;
    if operands.len() < 2 {
        return Err(f.error(
            f.kind(),
            format!(
                "`{}` needs at least two operands, found {}",
                f.kind(),
                operands.len()
            ),
        ));
    }
    Ok(ShapeDesc::Csg { op, operands })
}

fn csg_union(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    csg(CsgOp::Union, f, cx)
}

fn csg_intersection(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    csg(CsgOp::Intersection, f, cx)
}

fn csg_difference(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    csg(CsgOp::Difference, f, cx)
}

/// `transform { <transform lines>; <one primitive> }`: the lines compose as
/// in an instance.
fn transformed(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let transform = super::instance::compose(cx.src, f.node)?;
    let mut children = operands(f, cx)?;
    if children.len() != 1 {
        return Err(f.error(
            "transform",
            format!(
                "`transform` takes exactly one primitive, found {}",
                children.len()
            ),
        ));
    }
    Ok(ShapeDesc::Transformed {
        transform,
        child: Box::new(children.remove(0)),
    })
}
