//! Decoder of `blob` (metaballs, soft objects, BlobTrees; keys in
//! `docs/scene-format.md`, section "Blobs"). Any number in a blob may be
//! keyframed: `center interpolation="catmull-rom" { key 0 0 0 0; key 1 0 1 0 }`
//! (each `key` is a time followed by the value), sampled at the scene time
//! (`frame / fps`) when the scene is loaded.

use std::cell::RefCell;
use std::sync::Arc;

use kdl::KdlNode;

use super::fields::{Field, Fields};
use super::materials::Materials;
use super::primitives::{Context, ShapeDesc};
use super::source::Source;
use super::Result;
use crate::blob::animation::{Interp, Track};
use crate::blob::skeleton::{check_polygon, Similarity};
use crate::blob::tree::{BlendOp, NodeDesc, Operand};
use crate::blob::{Blob, Component, ImplicitLeaf, Kernel, March, Skeleton};
use crate::math::{DMat3, DVec3};

const COMPONENTS: &[&str] = &["point", "segment", "triangle", "polygon", "ellipsoid"];
const GROUPS: &[&str] = &["sum", "max", "min", "difference", "implicit"];
const IMPLICIT_LEAF_KEYS: &[&str] = &["equation", "params", "bounds", "weight", "material"];
const KERNEL_KEYS: &[&str] = &["kernel", "radius", "b", "d", "cutoff", "weight"];
/// The transform lines of `instance` but `matrix`: blob transforms are
/// similarities.
const TRANSFORM_KEYS: &[&str] = super::instance::KEYS.split_at(6).0;
const ROTATE_KEYS: &[&str] = &["rotate", "rotate-x", "rotate-y", "rotate-z"];

/// Keys of `blob`, and those that may repeat (children, transform lines).
pub const BLOB_KEYS: &[&str] = &[
    "threshold",
    "material",
    "march",
    "kernel",
    "radius",
    "b",
    "d",
    "cutoff",
    "weight",
    "translate",
    "rotate",
    "rotate-x",
    "rotate-y",
    "rotate-z",
    "scale",
    "point",
    "segment",
    "triangle",
    "polygon",
    "ellipsoid",
    "sum",
    "max",
    "min",
    "difference",
    "implicit",
];
/// The repeatable keys: the tail of [`BLOB_KEYS`] after the blob's own
/// settings and the kernel keys (transform lines, components, nodes, leaves).
pub const BLOB_REPEATABLE: &[&str] = BLOB_KEYS.split_at(3 + 6).1;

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
    time: f64,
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
        let Some(block) = n.children() else {
            return field.numbers(self.src, key);
        };
        let err = |off: usize, m: String| self.src.error(off, key, m);
        let mut interp = Interp::Linear;
        for e in n.entries() {
            match e.name().map(|n| n.value()) {
                Some("interpolation") => {
                    let s = e.value().as_string().unwrap_or("");
                    interp = Interp::parse(s).ok_or_else(|| {
                        err(e.span().offset(), format!("`interpolation` must be \"linear\", \"catmull-rom\" or \"step\", found {}", e.value()))
                    })?;
                }
                _ => {
                    return Err(err(
                        e.span().offset(),
                        format!("keyframed `{key}` takes only `interpolation=...` and a block of `key TIME VALUES...`"),
                    ))
                }
            }
        }
        let mut keys: Vec<(f64, Vec<f64>)> = Vec::new();
        for k in block.nodes() {
            if k.name().value() != "key" {
                return Err(err(
                    k.span().offset(),
                    format!(
                        "unknown `{}` in keyframed `{key}`; expected `key TIME VALUES...`",
                        k.name().value()
                    ),
                ));
            }
            let v = Field::Child(k).numbers(self.src, "key")?;
            if v.len() < 2 {
                return Err(err(
                    k.span().offset(),
                    "a `key` needs a time and a value".into(),
                ));
            }
            if let Some((t_prev, prev)) = keys.last() {
                if v[0] <= *t_prev {
                    return Err(err(k.span().offset(), "key times must increase".into()));
                }
                if prev.len() != v.len() - 1 {
                    return Err(err(
                        k.span().offset(),
                        format!("every key of `{key}` needs {} values", prev.len()),
                    ));
                }
            }
            keys.push((v[0], v[1..].to_vec()));
        }
        if keys.is_empty() {
            return Err(err(
                n.span().offset(),
                format!("keyframed `{key}` has no `key`"),
            ));
        }
        Ok(Track::new(interp, keys).sample(self.time))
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

    fn get<const N: usize>(&self, f: &Fields<'a>, key: &str) -> Result<Option<[f64; N]>> {
        f.get(key).map(|fl| self.array::<N>(fl, key)).transpose()
    }

    fn number(&self, f: &Fields<'a>, key: &str) -> Result<Option<f64>> {
        Ok(self.get::<1>(f, key)?.map(|[v]| v))
    }

    fn vec3(&self, f: &Fields<'a>, key: &str) -> Result<Option<DVec3>> {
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

    /// The transform lines of a node, composed in order (similarities only).
    fn transform(&self, node: &'a KdlNode, keys: &[&str]) -> Result<Similarity> {
        let mut t = Similarity::IDENTITY;
        for c in node.children().into_iter().flat_map(|d| d.nodes()) {
            let key = c.name().value();
            if !keys.contains(&key) {
                continue;
            }
            let f = Field::Child(c);
            let bad = |m: &str| {
                self.src
                    .error(c.span().offset(), key, format!("`{key}` {m}"))
            };
            let rot = |axis: DVec3, deg: f64| Similarity {
                rot: DMat3::from_axis_angle(axis, deg.to_radians()),
                ..Similarity::IDENTITY
            };
            let step = match key {
                "translate" => Similarity {
                    translate: DVec3::from_array(self.array::<3>(f, key)?),
                    ..Similarity::IDENTITY
                },
                "rotate" => {
                    let [x, y, z, deg] = self.array::<4>(f, key)?;
                    let axis = DVec3::new(x, y, z)
                        .try_normalize()
                        .ok_or_else(|| bad("needs a non-zero axis"))?;
                    rot(axis, deg)
                }
                "rotate-x" => rot(DVec3::X, self.array::<1>(f, key)?[0]),
                "rotate-y" => rot(DVec3::Y, self.array::<1>(f, key)?[0]),
                "rotate-z" => rot(DVec3::Z, self.array::<1>(f, key)?[0]),
                "scale" => {
                    let v = self.numbers(f, key)?;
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
                _ => continue,
            };
            t = step.then(&t);
        }
        Ok(t)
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
    fn implicit_leaf(&self, node: &'a KdlNode, xf: &Similarity, part: u32) -> Result<Component> {
        let f = Fields::new(self.src, node, IMPLICIT_LEAF_KEYS, 0)?;
        let part = self.part(&f, part)?;
        let expr = super::implicits::equation(&f)?;
        let bounds = f.aabb("bounds")?;
        let bounds = f.required("bounds", bounds).map_err(|mut e| {
            e.message
                .push_str(" (`bounds x0 y0 z0 x1 y1 z1`: the leaf is { F < 0 } inside this box)");
            e
        })?;
        let weight = self.number(&f, "weight")?.unwrap_or(1.0);
        let leaf = ImplicitLeaf::new(&expr, bounds, xf, self.tau);
        let mut c = Component::implicit(leaf, weight);
        c.part = part;
        Ok(c)
    }

    fn component(
        &self,
        node: &'a KdlNode,
        up: KernelSpec<'a>,
        xf: &Similarity,
        part: u32,
    ) -> Result<Component> {
        let kind = node.name().value();
        let own: &[&str] = match kind {
            "point" => &["center"],
            "segment" => &["from", "to"],
            "triangle" | "polygon" => &["vertices"],
            _ => &[
                "center", "radii", "rotate", "rotate-x", "rotate-y", "rotate-z",
            ],
        };
        let keys: Vec<&str> = KERNEL_KEYS
            .iter()
            .chain(own)
            .chain(&["material"])
            .copied()
            .collect();
        let f = Fields::new_repeatable(self.src, node, &keys, 0, ROTATE_KEYS)?;
        let part = self.part(&f, part)?;
        let spec = self.spec(&f, up)?;
        let weight = self.number(&f, "weight")?.unwrap_or(1.0);
        let need = |key: &str| -> Result<DVec3> { f.required(key, self.vec3(&f, key)?) };
        let skeleton = match kind {
            "point" => Skeleton::Point(self.vec3(&f, "center")?.unwrap_or_default()),
            "segment" => Skeleton::Segment(need("from")?, need("to")?),
            "triangle" | "polygon" => {
                let v = f.required("vertices", f.get("vertices"))?;
                let v = self.numbers(v, "vertices")?;
                let n = if kind == "triangle" { 9 } else { v.len() };
                if v.len() != n || n % 3 != 0 || n < 9 {
                    return Err(f.error("vertices", format!("`vertices` of a `{kind}` takes {} numbers (x y z per vertex), found {}", if kind == "triangle" { "9" } else { "3n, n >= 3," }, v.len())));
                }
                let pts: Vec<DVec3> = v.chunks(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
                check_polygon(&pts).map_err(|m| f.error("vertices", m))?;
                Skeleton::Polygon(pts)
            }
            _ => {
                let radii = self.vec3(&f, "radii")?.unwrap_or(DVec3::ONE);
                f.check("radii", radii.min_element() > 0.0, "three positive numbers")?;
                let axes = self.transform(node, ROTATE_KEYS)?.rot;
                Skeleton::Ellipsoid {
                    center: self.vec3(&f, "center")?.unwrap_or_default(),
                    axes,
                    radii,
                }
            }
        };
        let kernel = self.kernel(&f, spec)?;
        let kernel = if skeleton.metric_scales() {
            kernel.scaled(xf.scale)
        } else {
            kernel
        };
        let mut c = Component::new(skeleton.transformed(xf), kernel, weight);
        c.part = part;
        Ok(c)
    }

    fn group(
        &self,
        node: &'a KdlNode,
        op: BlendOp,
        up: KernelSpec<'a>,
        outer: &Similarity,
        extra: &[&str],
        part: u32,
    ) -> Result<NodeDesc> {
        let keys: Vec<&str> = KERNEL_KEYS
            .iter()
            .chain(TRANSFORM_KEYS)
            .chain(COMPONENTS)
            .chain(GROUPS)
            .chain(extra)
            .chain(if extra.is_empty() {
                &["material"][..]
            } else {
                &[][..]
            })
            .copied()
            .collect();
        let f = Fields::new_repeatable(self.src, node, &keys, 0, BLOB_REPEATABLE)?;
        let spec = self.spec(&f, up)?;
        // The root's `material` is the geometry's, not a part.
        let part = if extra.is_empty() {
            self.part(&f, part)?
        } else {
            part
        };
        let weight = self.number(&f, "weight")?.unwrap_or(1.0);
        let xf = outer.then(&self.transform(node, TRANSFORM_KEYS)?);
        let mut operands = Vec::new();
        for c in node.children().into_iter().flat_map(|d| d.nodes()) {
            let name = c.name().value();
            if COMPONENTS.contains(&name) {
                operands.push(Operand::Component(self.component(c, spec, &xf, part)?));
            } else if name == "implicit" {
                operands.push(Operand::Component(self.implicit_leaf(c, &xf, part)?));
            } else if let Some(op) = group_op(name) {
                operands.push(Operand::Node(self.group(c, op, spec, &xf, &[], part)?));
            }
        }
        let min = if op == BlendOp::Difference { 2 } else { 1 };
        if operands.len() < min {
            return Err(self.src.error(
                node.span().offset(),
                node.name().value(),
                format!(
                    "`{}` needs at least {min} component or node",
                    node.name().value()
                ),
            ));
        }
        Ok(NodeDesc {
            op,
            weight,
            operands,
        })
    }
}

fn group_op(name: &str) -> Option<BlendOp> {
    match name {
        "sum" => Some(BlendOp::Sum),
        "max" => Some(BlendOp::Max),
        "min" => Some(BlendOp::Min),
        "difference" => Some(BlendOp::Difference),
        _ => None,
    }
}

/// `blob { threshold τ; kernel defaults; transform lines; components and
/// blend nodes }`: the root is a sum.
pub fn blob(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let mut c = Cx {
        src: cx.src,
        time: cx.time,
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
    let root = c.group(
        f.node,
        BlendOp::Sum,
        KernelSpec::default(),
        &Similarity::IDENTITY,
        &["threshold", "material", "march"],
        0,
    )?;
    let blob = Blob::from_tree(root, tau)
        .and_then(|b| b.with_part_materials(c.parts.into_inner()))
        .map_err(|m| f.error("blob", m))?
        .with_march(march);
    Ok(ShapeDesc::Shape(Arc::new(blob)))
}
