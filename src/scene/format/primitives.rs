//! The primitive registry: the node names that make geometry, each with a
//! decoder to a [`ShapeDesc`]. A decoder reads its keys with the getters of
//! [`Fields`], and what it reads is what the node accepts: [`decode`] refuses
//! every other key once the decoder has returned. Decoding is separate from
//! building (turning a description into `world::Geometry`, which may load
//! files), so composite nodes (CSG, `transform`) decode their operands with
//! [`decode`] and build them with the same code.
//!
//! To add a primitive: write its decoder, returning [`ShapeDesc::Shape`], in
//! a file of this module (declared in `format/mod.rs`), and add its row to
//! [`PRIMITIVES`]. Only a kind that is not one shape when decoded needs more,
//! a [`ShapeDesc`] variant and its arms in `Loader::build` and
//! `Loader::shape_of`: `mesh` (a file, loaded while building), `terrain`
//! traced as a mesh (triangles for the backends), CSG and `transform`
//! (trees of other primitives).

use std::cell::{Cell, RefCell};
use std::collections::BTreeSet;
use std::path::PathBuf;

use crate::scene::kdl::Node;

use super::fields::Fields;
use super::materials::Materials;
use super::source::Source;
use super::Result;
use std::sync::Arc;

use crate::blob::animation::Track;
use crate::csg::CsgOp;
use crate::math::Transform;
use crate::scene::overrides::Overrides;
use crate::shapes::cuboid::Cuboid;
use crate::shapes::mesh::TriangleMesh;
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
    /// Triangles made while decoding (`terrain` with `trace "mesh"`),
    /// traced natively by the backends.
    Triangles(Arc<TriangleMesh>),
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

/// A primitive's decoder: the node's values to its description (`material`
/// is read by [`decode`] for every primitive).
type Decoder = fn(&Fields, &Context) -> Result<ShapeDesc>;

/// What decoders may need from the scene.
pub struct Context<'a> {
    pub src: &'a Source<'a>,
    pub materials: &'a Materials,
    pub clock: &'a SceneClock,
    /// Radians per pixel of the scene's camera at its `settings` size (the
    /// fractals' level of detail).
    pub pixel_angle: f64,
    /// Key values that replace the file's (see [`Overrides`]).
    pub overrides: &'a Overrides,
    /// The primitive kinds decoded so far (node names).
    pub kinds: &'a RefCell<BTreeSet<&'static str>>,
}

/// The scene time (seconds, `frame / fps`) at which keyframed values are
/// sampled, and whether the scene has any: a scene without them is the same
/// at every time, so an animation decodes it once.
#[derive(Debug, Default)]
pub struct SceneClock {
    pub time: f64,
    sampled: Cell<bool>,
}

impl SceneClock {
    pub fn at(time: f64) -> Self {
        Self {
            time,
            sampled: Cell::new(false),
        }
    }

    /// A keyframed value at the scene time.
    pub fn sample(&self, track: &Track) -> Vec<f64> {
        self.sampled.set(true);
        track.sample(self.time)
    }

    /// Whether any keyframed value was sampled.
    pub fn sampled(&self) -> bool {
        self.sampled.get()
    }
}

/// Every geometry node, by name.
const PRIMITIVES: &[(&str, Decoder)] = &[
    ("sphere", sphere),
    ("plane", plane),
    ("mesh", mesh),
    ("box", cuboid),
    ("quadric", super::surfaces::quadric),
    ("torus", super::surfaces::torus),
    ("algebraic", super::surfaces::algebraic),
    ("superellipsoid", super::implicits::superellipsoid),
    ("superhyperboloid", super::implicits::superhyperboloid),
    ("supertoroid", super::implicits::supertoroid),
    ("ratioellipsoid", super::implicits::ratioellipsoid),
    ("implicit", super::implicits::implicit),
    ("implicit-2d", super::implicits::implicit_2d),
    ("union", csg_union),
    ("intersection", csg_intersection),
    ("difference", csg_difference),
    ("blob", super::blobs::blob),
    ("sphereflake", super::fractals::sphereflake),
    ("menger-sponge", super::fractals::menger_sponge),
    ("sierpinski", super::fractals::sierpinski),
    ("mandelbulb", super::fractals::mandelbulb),
    ("julia", super::fractals::julia),
    ("terrain", super::terrain::terrain),
    ("transform", transformed),
];

pub fn is_primitive(name: &str) -> bool {
    names().any(|n| n == name)
}

pub fn names() -> impl Iterator<Item = &'static str> {
    PRIMITIVES.iter().map(|&(name, _)| name)
}

/// Decodes a primitive node; `None` if the name is not a primitive.
pub fn decode(cx: &Context, node: &Node) -> Option<Result<PrimitiveDesc>> {
    let &(name, decoder) = PRIMITIVES.iter().find(|(n, _)| *n == node.name())?;
    cx.kinds.borrow_mut().insert(name);
    Some(Fields::decode(cx.src, node, |f| {
        Ok(PrimitiveDesc {
            shape: decoder(f, cx)?,
            material: cx.materials.resolve(f, "material")?,
            offset: node.span.start,
        })
    }))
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
    let dir = cx.src.dir_at(f.node.span.start);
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
    f.nodes(names())?
        .into_iter()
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
    let transform = super::instance::compose(f)?;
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
