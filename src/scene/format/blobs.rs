//! Decoder of `blob` (metaballs, soft objects, BlobTrees; keys in
//! `docs/scene-format.md`, section "Blobs"). Any number in a blob may be
//! keyframed: `center interpolation="catmull-rom" { key 0 0 0 0; key 1 0 1 0 }`
//! (each `key` is a time followed by the value), sampled at the scene time
//! (`frame / fps`) when the scene is loaded.

use std::cell::RefCell;
use std::sync::Arc;

use crate::scene::kdl::Node;

use super::fields::{Field, Fields};
use super::instance::{Line, LINES};
use super::materials::Materials;
use super::primitives::{Context, SceneClock, ShapeDesc};
use super::source::Source;
use super::Result;
use crate::blob::animation::{Interp, Track};
use crate::blob::skeleton::{check_polygon, Similarity};
use crate::blob::tree::{BlendOp, NodeDesc, Operand};
use crate::blob::{Blob, Component, ImplicitLeaf, Kernel, March, Skeleton};
use crate::math::{DMat3, DVec3};

/// A member of a blob node: a component (with the reader of its skeleton),
/// an implicit leaf, or a nested node.
#[derive(Clone, Copy)]
enum Member {
    Component(SkeletonOf),
    Leaf,
    Node(BlendOp),
}

/// The members a blob node may hold, by key.
const MEMBERS: &[(&str, Member)] = &[
    ("point", Member::Component(point)),
    ("segment", Member::Component(segment)),
    ("triangle", Member::Component(triangle)),
    ("polygon", Member::Component(polygon)),
    ("ellipsoid", Member::Component(ellipsoid)),
    ("sum", Member::Node(BlendOp::Sum)),
    ("max", Member::Node(BlendOp::Max)),
    ("min", Member::Node(BlendOp::Min)),
    ("difference", Member::Node(BlendOp::Difference)),
    ("implicit", Member::Leaf),
];

/// A component's skeleton, from its keys.
type SkeletonOf = for<'a> fn(&Cx<'a>, &Fields<'a>) -> Result<Skeleton>;

pub const KERNELS: &[&str] = &[
    "inverse-square",
    "gaussian",
    "wyvill",
    "soft-object",
    "rational",
    "quartic",
];

/// Kernel settings inherited from enclosing nodes.
#[derive(Clone, Copy, Default)]
struct KernelSpec<'a> {
    kernel: Option<&'a str>,
    radius: Option<f64>,
    b: Option<f64>,
    d: Option<f64>,
    cutoff: Option<f64>,
}

struct Cx<'a> {
    src: &'a Source<'a>,
    clock: &'a SceneClock,
    materials: &'a Materials,
    /// Materials of the parts `1..` named so far.
    parts: RefCell<Vec<Option<u32>>>,
    tau: f64,
}

impl<'a> Cx<'a> {
    /// A value's numbers, sampling keyframes at the scene time.
    fn numbers(&self, field: Field<'a>, key: &str) -> Result<Vec<f64>> {
        let Field::Child(n) = field else {
            return field.numbers(self.src, key);
        };
        let Some(block) = n.children.as_deref() else {
            return field.numbers(self.src, key);
        };
        let err = |off: usize, m: String| self.src.error(off, key, m);
        let mut interp = Interp::Linear;
        for e in &n.entries {
            match e.name() {
                Some("interpolation") => {
                    let s = e.value.as_string().unwrap_or("");
                    interp = Interp::parse(s).ok_or_else(|| {
                        err(e.span.start, format!("`interpolation` must be \"linear\", \"catmull-rom\" or \"step\", found {}", e.value))
                    })?;
                }
                _ => {
                    return Err(err(
                        e.span.start,
                        format!("keyframed `{key}` takes only `interpolation=...` and a block of `key TIME VALUES...`"),
                    ))
                }
            }
        }
        let mut keys: Vec<(f64, Vec<f64>)> = Vec::new();
        for k in block {
            if k.name() != "key" {
                return Err(err(
                    k.span.start,
                    format!(
                        "unknown `{}` in keyframed `{key}`; expected `key TIME VALUES...`",
                        k.name()
                    ),
                ));
            }
            let v = Field::Child(k).numbers(self.src, "key")?;
            if v.len() < 2 {
                return Err(err(k.span.start, "a `key` needs a time and a value".into()));
            }
            if let Some((t_prev, prev)) = keys.last() {
                if v[0] <= *t_prev {
                    return Err(err(k.span.start, "key times must increase".into()));
                }
                if prev.len() != v.len() - 1 {
                    return Err(err(
                        k.span.start,
                        format!("every key of `{key}` needs {} values", prev.len()),
                    ));
                }
            }
            keys.push((v[0], v[1..].to_vec()));
        }
        if keys.is_empty() {
            return Err(err(n.span.start, format!("keyframed `{key}` has no `key`")));
        }
        Ok(self.clock.sample(&Track::new(interp, keys)))
    }

    fn array<const N: usize>(&self, field: Field<'a>, key: &str) -> Result<[f64; N]> {
        let v = self.numbers(field, key)?;
        v.as_slice().try_into().map_err(|_| {
            self.src.error(
                field.offset(),
                key,
                format!("`{key}` takes {N} numbers, found {}", v.len()),
            )
        })
    }

    fn get<const N: usize>(&self, f: &Fields<'a>, key: &'static str) -> Result<Option<[f64; N]>> {
        f.field(key)?.map(|fl| self.array::<N>(fl, key)).transpose()
    }

    fn number(&self, f: &Fields<'a>, key: &'static str) -> Result<Option<f64>> {
        Ok(self.get::<1>(f, key)?.map(|[v]| v))
    }

    fn vec3(&self, f: &Fields<'a>, key: &'static str) -> Result<Option<DVec3>> {
        Ok(self.get::<3>(f, key)?.map(DVec3::from_array))
    }

    fn spec(&self, f: &Fields<'a>, up: KernelSpec<'a>) -> Result<KernelSpec<'a>> {
        let kernel = match f.string("kernel")? {
            Some(k) if !KERNELS.contains(&k) => {
                return Err(f.error(
                    "kernel",
                    format!(
                        "unknown kernel \"{k}\"; expected one of: {}",
                        KERNELS.join(", ")
                    ),
                ))
            }
            Some(k) => Some(k),
            None => up.kernel,
        };
        let s = KernelSpec {
            kernel,
            radius: self.number(f, "radius")?.or(up.radius),
            b: self.number(f, "b")?.or(up.b),
            d: self.number(f, "d")?.or(up.d),
            cutoff: self.number(f, "cutoff")?.or(up.cutoff),
        };
        if let Some(r) = self.number(f, "radius")? {
            f.check("radius", r > 0.0, "positive")?;
        }
        if let Some(b) = self.number(f, "b")? {
            f.check("b", b > 0.0, "positive")?;
        }
        if let Some(d) = self.number(f, "d")? {
            f.check("d", d >= 0.0, "non-negative")?;
        }
        if let Some(c) = self.number(f, "cutoff")? {
            f.check("cutoff", c > 0.0 && c < 1.0, "in (0, 1)")?;
        }
        Ok(s)
    }

    /// The node's transform lines of `table`, composed in order (each
    /// applies after the lines above it).
    fn similarity(&self, f: &Fields<'a>, table: &[(&'static str, Line)]) -> Result<Similarity> {
        let mut t = Similarity::IDENTITY;
        for (field, line) in f.lines(table) {
            t = self.step(line, field, field.key())?.then(&t);
        }
        Ok(t)
    }

    /// One transform line as a similarity: blob transforms are baked into
    /// the skeletons, so they must keep distances Euclidean.
    fn step(&self, line: Line, field: Field<'a>, key: &str) -> Result<Similarity> {
        let bad = |m: &str| self.src.error(field.offset(), key, format!("`{key}` {m}"));
        let turn = |axis: DVec3, deg: f64| Similarity {
            rot: DMat3::from_axis_angle(axis, deg.to_radians()),
            ..Similarity::IDENTITY
        };
        Ok(match line {
            Line::Translate => Similarity {
                translate: DVec3::from_array(self.array::<3>(field, key)?),
                ..Similarity::IDENTITY
            },
            Line::Rotate => {
                let [x, y, z, deg] = self.array::<4>(field, key)?;
                let axis = DVec3::new(x, y, z)
                    .try_normalize()
                    .ok_or_else(|| bad("needs a non-zero axis"))?;
                turn(axis, deg)
            }
            Line::AxisRotation(axis) => turn(axis, self.array::<1>(field, key)?[0]),
            Line::Scale => {
                let v = self.numbers(field, key)?;
                let [s] = v.as_slice() else {
                    return Err(bad("takes one number: blob transforms are similarities (uniform scale), which keep distances Euclidean"));
                };
                if *s <= 0.0 {
                    return Err(bad("must be positive"));
                }
                Similarity {
                    scale: *s,
                    ..Similarity::IDENTITY
                }
            }
            Line::Matrix => return Err(bad("is not allowed in a blob: blob transforms are similarities (translate, rotate, uniform scale), which keep distances Euclidean")),
        })
    }

    fn kernel(&self, f: &Fields<'a>, s: KernelSpec) -> Result<Kernel> {
        let radius = s.radius.unwrap_or(1.0);
        Ok(match s.kernel.unwrap_or("soft-object") {
            "inverse-square" => Kernel::InverseSquare { radius },
            "gaussian" => Kernel::Gaussian {
                b: s.b.unwrap_or(1.0),
                cutoff: s.cutoff.unwrap_or(0.01),
            },
            "wyvill" => Kernel::Wyvill { radius },
            "rational" => Kernel::Rational {
                radius,
                d: s.d.unwrap_or(10.0),
            },
            "quartic" => Kernel::Quartic { radius },
            "soft-object" => Kernel::SoftObject { radius },
            other => return Err(f.error("kernel", format!("unknown kernel \"{other}\""))),
        })
    }

    /// The part of a node or component: a new one when it names a
    /// material, else the enclosing one.
    fn part(&self, f: &Fields<'a>, up: u32) -> Result<u32> {
        match self.materials.resolve(f, "material")? {
            Some(m) => {
                let mut p = self.parts.borrow_mut();
                p.push(Some(m));
                Ok(p.len() as u32)
            }
            None => Ok(up),
        }
    }

    /// `implicit { equation "..."; params ...; bounds ...; weight w }`: a
    /// general implicit leaf (potential `w (τ - F)` in its box).
    fn implicit_leaf(&self, f: &Fields<'a>, xf: &Similarity, part: u32) -> Result<Component> {
        let expr = super::implicits::equation(f)?;
        let bounds = f.aabb("bounds")?;
        let bounds = f.required("bounds", bounds).map_err(|mut e| {
            e.message
                .push_str(" (`bounds x0 y0 z0 x1 y1 z1`: the leaf is { F < 0 } inside this box)");
            e
        })?;
        let weight = self.number(f, "weight")?.unwrap_or(1.0);
        let leaf = ImplicitLeaf::new(&expr, bounds, xf, self.tau);
        let mut c = Component::implicit(leaf, weight);
        c.part = self.part(f, part)?;
        Ok(c)
    }

    /// A component: the kernel keys, `weight`, `material` and the keys of
    /// its skeleton.
    fn component(
        &self,
        f: &Fields<'a>,
        skeleton_of: SkeletonOf,
        up: KernelSpec<'a>,
        xf: &Similarity,
        part: u32,
    ) -> Result<Component> {
        let spec = self.spec(f, up)?;
        let weight = self.number(f, "weight")?.unwrap_or(1.0);
        let skeleton = skeleton_of(self, f)?;
        let kernel = self.kernel(f, spec)?;
        let kernel = if skeleton.metric_scales() {
            kernel.scaled(xf.scale)
        } else {
            kernel
        };
        let mut c = Component::new(skeleton.transformed(xf), kernel, weight);
        c.part = self.part(f, part)?;
        Ok(c)
    }

    /// A blend node's kernel keys, `weight`, lines and members (its
    /// `material`, if any, is read by the caller: the root's is the
    /// geometry's, not a part).
    fn group(
        &self,
        f: &Fields<'a>,
        op: BlendOp,
        up: KernelSpec<'a>,
        outer: &Similarity,
        part: u32,
    ) -> Result<NodeDesc> {
        let spec = self.spec(f, up)?;
        let weight = self.number(f, "weight")?.unwrap_or(1.0);
        let xf = outer.then(&self.similarity(f, LINES)?);
        let mut operands = Vec::new();
        for (field, member) in f.lines(MEMBERS) {
            operands.push(self.operand(field.node(self.src)?, member, spec, &xf, part)?);
        }
        let min = if op == BlendOp::Difference { 2 } else { 1 };
        if operands.len() < min {
            let kind = f.kind();
            return Err(self.src.error(
                f.node.span.start,
                kind,
                format!("`{kind}` needs at least {min} component or node"),
            ));
        }
        Ok(NodeDesc {
            op,
            weight,
            operands,
        })
    }

    /// One member of a node, decoded with its own keys.
    fn operand(
        &self,
        node: &'a Node<'a>,
        member: Member,
        spec: KernelSpec<'a>,
        xf: &Similarity,
        part: u32,
    ) -> Result<Operand> {
        Fields::decode(self.src, node, |f| {
            Ok(match member {
                Member::Component(skeleton_of) => {
                    Operand::Component(self.component(f, skeleton_of, spec, xf, part)?)
                }
                Member::Leaf => Operand::Component(self.implicit_leaf(f, xf, part)?),
                Member::Node(op) => {
                    let part = self.part(f, part)?;
                    Operand::Node(self.group(f, op, spec, xf, part)?)
                }
            })
        })
    }
}

fn point<'a>(cx: &Cx<'a>, f: &Fields<'a>) -> Result<Skeleton> {
    Ok(Skeleton::Point(cx.vec3(f, "center")?.unwrap_or_default()))
}

fn segment<'a>(cx: &Cx<'a>, f: &Fields<'a>) -> Result<Skeleton> {
    let from = cx.vec3(f, "from")?;
    let from = f.required("from", from)?;
    let to = cx.vec3(f, "to")?;
    Ok(Skeleton::Segment(from, f.required("to", to)?))
}

fn triangle<'a>(cx: &Cx<'a>, f: &Fields<'a>) -> Result<Skeleton> {
    polygon_of(cx, f, Some(3))
}

fn polygon<'a>(cx: &Cx<'a>, f: &Fields<'a>) -> Result<Skeleton> {
    polygon_of(cx, f, None)
}

/// `vertices x y z ...`: a planar convex polygon of `corners` vertices, or
/// of any number from three.
fn polygon_of<'a>(cx: &Cx<'a>, f: &Fields<'a>, corners: Option<usize>) -> Result<Skeleton> {
    let v = f.required("vertices", f.field("vertices")?)?;
    let v = cx.numbers(v, "vertices")?;
    let n = corners.map_or(v.len(), |c| 3 * c);
    if v.len() != n || !n.is_multiple_of(3) || n < 9 {
        let wanted = corners.map_or("3n, n >= 3,".to_string(), |c| (3 * c).to_string());
        return Err(f.error(
            "vertices",
            format!(
                "`vertices` of a `{}` takes {wanted} numbers (x y z per vertex), found {}",
                f.kind(),
                v.len()
            ),
        ));
    }
    let pts: Vec<DVec3> = v.chunks(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
    check_polygon(&pts).map_err(|m| f.error("vertices", m))?;
    Ok(Skeleton::Polygon(pts))
}

/// `ellipsoid { center ..; radii ..; <rotation lines> }`: the rotations
/// turn its axes.
fn ellipsoid<'a>(cx: &Cx<'a>, f: &Fields<'a>) -> Result<Skeleton> {
    let rotations: Vec<(&str, Line)> = LINES
        .iter()
        .copied()
        .filter(|&(_, line)| line.is_rotation())
        .collect();
    let radii = cx.vec3(f, "radii")?.unwrap_or(DVec3::ONE);
    f.check("radii", radii.min_element() > 0.0, "three positive numbers")?;
    Ok(Skeleton::Ellipsoid {
        axes: cx.similarity(f, &rotations)?.rot,
        center: cx.vec3(f, "center")?.unwrap_or_default(),
        radii,
    })
}

/// `blob { threshold τ; kernel defaults; transform lines; components and
/// blend nodes }`: the root is a sum.
pub fn blob(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let mut c = Cx {
        src: cx.src,
        clock: cx.clock,
        materials: cx.materials,
        parts: RefCell::new(Vec::new()),
        tau: 0.5,
    };
    let tau = c.number(f, "threshold")?.unwrap_or(0.5);
    f.check(
        "threshold",
        tau > 0.0,
        "positive (the field is 0 far away, which must be outside)",
    )?;
    c.tau = tau;
    let march = match f.string("march")?.unwrap_or("auto") {
        "auto" => March::Auto,
        "robust" => March::Robust,
        other => return Err(f.error("march", format!("unknown march `{other}` (auto|robust)"))),
    };
    let march = cx.overrides.blob_march.unwrap_or(march);
    let root = c.group(
        f,
        BlendOp::Sum,
        KernelSpec::default(),
        &Similarity::IDENTITY,
        0,
    )?;
    let blob = Blob::from_tree(root, tau)
        .and_then(|b| b.with_part_materials(c.parts.into_inner()))
        .map_err(|m| f.error("blob", m))?
        .with_march(march);
    Ok(ShapeDesc::Shape(Arc::new(blob)))
}
