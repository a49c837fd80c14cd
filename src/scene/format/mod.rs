//! The KDL scene format (reference: `docs/scene-format.md`).
//!
//! KDL because scenes are written by hand: it has comments, nests as deep as
//! CSG trees will need, and our reader ([`crate::scene::kdl`]) gives every
//! node and value its source span, so every error names `file:line:col` and
//! the key.
//!
//! The decoder is typed and strict: unknown, repeated and missing keys are
//! errors, numbers must be finite and sane, and nothing on any input panics.
//! It reads the document in three passes, so the order of top-level nodes
//! does not matter: scene-wide nodes and materials, then objects (and
//! primitives written at top level), then instances.
//!
//! Layout: [`source`] (positions, errors, parsing), [`fields`] (typed values),
//! [`settings`] (scene-wide nodes), [`materials`], [`primitives`] (the
//! registry of geometry nodes), [`instance`] (transforms).

mod blobs;
mod fields;
mod fractals;
mod implicits;
mod instance;
mod materials;
mod primitives;
mod scatter;
mod settings;
mod source;
mod surfaces;
mod terrain;

use std::cell::RefCell;
use std::collections::{BTreeSet, HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::scene::kdl::{Document, Node};

use self::fields::Fields;
use self::materials::Materials;
use self::primitives::{Context, PrimitiveDesc, SceneClock, ShapeDesc};
use self::source::Source;
use crate::accel::group::Group;
use crate::csg::Csg;
use crate::math::{DVec3, Transform};
use crate::scene::camera::{Camera, FovAxis};
use crate::scene::light::Light;
use crate::scene::overrides::Overrides;
use crate::scene::{import, RenderOptions, Scene, SceneError};
use crate::shapes::mesh::TriangleMesh;
use crate::shapes::mesh_solid::MeshSolid;
use crate::shapes::placed::Placed;
use crate::shapes::Shape;
use crate::world::{
    Affine32, Geometry, GeometryKind, Instance, InstanceRun, Instances, Prototype, World,
};

pub use self::fields::MAX_COORD;
pub use self::primitives::DEFAULT_PLANE_SIZE;
pub use self::settings::{MAX_PIXELS, MAX_SPP};
pub use self::source::MAX_NESTING;

type Result<T> = std::result::Result<T, SceneError>;

/// Instances are addressed by u32 in hits and by the backends; stay well
/// inside that.
pub const MAX_INSTANCES: usize = 1 << 31;

/// A scene file read once and decoded at any scene time (the frames of an
/// animation): the text is kept, mesh files are imported on the first decode
/// only, and a scene without keyframed values is decoded once for all times.
pub struct SceneFile {
    path: PathBuf,
    text: String,
    meshes: MeshCache,
    /// The last decode and its time, while the scene has no keyframes.
    still: Option<Scene>,
    overrides: Overrides,
    /// The primitive kinds (node names) of the last decode.
    kinds: BTreeSet<&'static str>,
    times: DecodeTimes,
}

/// How long the last [`SceneFile::at`] spent in each stage (zero when it
/// reused a still scene).
#[derive(Clone, Copy, Debug, Default)]
pub struct DecodeTimes {
    /// The KDL text into a document.
    pub parse: std::time::Duration,
    /// The document into a world, mesh files imported.
    pub load: std::time::Duration,
}

impl SceneFile {
    /// Reads the file; errors name the path.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            file: path.to_path_buf(),
            line: 0,
            col: 0,
            key: None,
            message: format!("cannot read the scene: {e}"),
        })?;
        Ok(Self::from_text(text, path))
    }

    /// Scene text; `path` names the file in errors and is the base of
    /// relative mesh paths.
    pub fn from_text(text: String, path: &Path) -> Self {
        Self {
            path: path.to_path_buf(),
            text,
            meshes: HashMap::new(),
            still: None,
            overrides: Overrides::default(),
            kinds: BTreeSet::new(),
            times: DecodeTimes::default(),
        }
    }

    /// Decodes with `overrides` replacing the file's key values from the
    /// next [`SceneFile::at`] on (a decoded still scene is dropped; mesh
    /// files stay imported).
    pub fn with_overrides(mut self, overrides: Overrides) -> Self {
        self.set_overrides(overrides);
        self
    }

    /// [`SceneFile::with_overrides`] in place.
    pub fn set_overrides(&mut self, overrides: Overrides) {
        if overrides != self.overrides {
            self.still = None;
        }
        self.overrides = overrides;
    }

    /// The primitive kinds (node names such as `torus`, `implicit`) the
    /// last decode met, nested ones (CSG operands, `transform`, objects)
    /// included; empty before the first.
    pub fn primitive_kinds(&self) -> &BTreeSet<&'static str> {
        &self.kinds
    }

    /// The stage times of the last [`SceneFile::at`].
    pub fn times(&self) -> DecodeTimes {
        self.times
    }

    /// The scene at scene time `time` seconds (an animation frame is at
    /// `frame / fps`), keyframed values (blobs) sampled there.
    pub fn at(&mut self, time: f64) -> Result<Scene> {
        self.times = DecodeTimes::default();
        if let Some(scene) = &self.still {
            return Ok(scene.clone());
        }
        let start = std::time::Instant::now();
        let clock = SceneClock::at(time);
        let src = Source::new(&self.path, &self.text);
        let doc = src.parse()?;
        let parsed = std::time::Instant::now();
        let mut l = Loader::new(
            &src,
            &clock,
            &self.overrides,
            std::mem::take(&mut self.meshes),
        );
        let decoded = l.decode_document(&doc);
        self.meshes = std::mem::take(&mut l.meshes);
        self.kinds = l.kinds.take();
        decoded?;
        let scene = l.finish();
        self.times = DecodeTimes {
            parse: parsed - start,
            load: parsed.elapsed(),
        };
        if !clock.sampled() {
            self.still = Some(scene.clone());
        }
        Ok(scene)
    }
}

/// Reads and decodes a scene file at scene time `time` (seconds).
pub fn load_at(path: &Path, time: f64) -> Result<Scene> {
    SceneFile::read(path)?.at(time)
}

/// Reads and decodes a scene file at scene time 0.
pub fn load(path: &Path) -> Result<Scene> {
    load_at(path, 0.0)
}

/// Decodes scene text at scene time 0; `path` names the file in errors and
/// is the base of relative mesh paths.
pub fn load_str(text: &str, path: &Path) -> Result<Scene> {
    load_str_at(text, path, 0.0)
}

/// Decodes scene text with keyframed values (blobs) sampled at `time`
/// seconds (an animation frame is at `frame / fps`).
pub fn load_str_at(text: &str, path: &Path, time: f64) -> Result<Scene> {
    SceneFile::from_text(text.to_string(), path).at(time)
}

/// Top-level keys besides the primitives.
const TOP_LEVEL: &[&str] = &[
    "settings",
    "background",
    "camera",
    "point-light",
    "directional-light",
    "material",
    "object",
    "instance",
    "instance-array",
    "scatter",
];

/// Nodes that place objects (at the top level, or inside an object to make
/// a group).
const PLACEMENTS: &[&str] = &["instance", "instance-array", "scatter"];

/// The name of the prototype holding the primitives written at the top
/// level.
const TOP_LEVEL_OBJECT: &str = "(top level)";

/// Deepest nesting of groups (objects placing objects).
pub const MAX_GROUP_DEPTH: usize = 64;

/// What a placement node places ([`Loader::placements_of`]).
enum Placements<'a> {
    One {
        object: &'a str,
        transform: Transform,
        material: Option<u32>,
    },
    Bulk {
        object: &'a str,
        placements: Vec<Affine32>,
        material: Option<u32>,
    },
}

/// An object: its own geometry (if any) and the placements inside it.
struct ObjectDef<'a> {
    proto: Option<u32>,
    children: Vec<&'a Node<'a>>,
    /// `nesting="forward"`: placed as one [`Group`] primitive whose inner
    /// BVH holds its contents once, instead of being flattened.
    forward: bool,
}

/// `nesting` of an object: whether it is placed as one forwarded group.
fn nesting(f: &Fields) -> Result<bool> {
    match f.string("nesting")? {
        None | Some("flatten") => Ok(false),
        Some("forward") => Ok(true),
        Some(other) => Err(f.error(
            "nesting",
            format!("`nesting` is \"flatten\" or \"forward\", not `{other}`"),
        )),
    }
}

/// A mesh file's geometries with this decode's material ids, shared by
/// every `mesh` node naming it.
type MeshFile = Arc<Vec<(Arc<TriangleMesh>, Option<u32>)>>;

/// A mesh file as imported, kept across decodes: its meshes with indices
/// into its own materials, which each decode adds to its material list
/// afresh (a decode starts from an empty list, so ids from another decode
/// would point past it).
struct MeshImport {
    meshes: Vec<(Arc<TriangleMesh>, Option<usize>)>,
    materials: Vec<import::ImportedMaterial>,
}

type MeshCache = HashMap<PathBuf, Arc<MeshImport>>;

struct Loader<'a> {
    src: &'a Source<'a>,
    options: Option<RenderOptions>,
    background: Option<DVec3>,
    camera: Option<Camera>,
    lights: Vec<Light>,
    materials: Materials,
    /// Materials the scene defined (imported ones are not listed).
    defined_materials: HashSet<&'a str>,
    prototypes: Vec<Prototype>,
    objects: HashMap<String, ObjectDef<'a>>,
    /// Prototypes of forwarded groups, by object name.
    groups: HashMap<String, u32>,
    instances: Instances,
    /// The prototype of the primitives written at the top level, placed once
    /// (the first instance): one object of many geometries, not an instance
    /// per primitive, so a ray meets them in one acceleration structure
    /// without an instance transform per primitive. Their order, and so the
    /// order of hit addresses, is the order in the file.
    top_level: Option<u32>,
    meshes: MeshCache,
    /// The mesh files of this decode, their materials added.
    mesh_files: HashMap<PathBuf, MeshFile>,
    clock: &'a SceneClock,
    overrides: &'a Overrides,
    kinds: RefCell<BTreeSet<&'static str>>,
}

impl<'a> Loader<'a> {
    fn new(
        src: &'a Source<'a>,
        clock: &'a SceneClock,
        overrides: &'a Overrides,
        meshes: MeshCache,
    ) -> Self {
        Self {
            src,
            options: None,
            background: None,
            camera: None,
            lights: Vec::new(),
            materials: Materials::default(),
            defined_materials: HashSet::new(),
            prototypes: Vec::new(),
            objects: HashMap::new(),
            groups: HashMap::new(),
            instances: Instances::default(),
            top_level: None,
            meshes,
            mesh_files: HashMap::new(),
            clock,
            overrides,
            kinds: RefCell::new(BTreeSet::new()),
        }
    }

    /// The three passes over the document, so the order of top-level nodes
    /// does not matter (module docs).
    fn decode_document(&mut self, doc: &'a Document<'a>) -> Result<()> {
        for node in &doc.nodes {
            self.scene_node(node)?;
        }
        for node in &doc.nodes {
            self.geometry_node(node)?;
        }
        for node in &doc.nodes {
            if PLACEMENTS.contains(&node.name()) {
                self.placement(node)?;
            }
        }
        Ok(())
    }

    /// Radians per pixel along the camera's field-of-view axis, at the
    /// `settings` size (both known after pass 1).
    fn pixel_angle(&self) -> f64 {
        let camera = self.camera.clone().unwrap_or_default();
        let options = self.options.clone().unwrap_or_default();
        let pixels = match camera.fov_axis {
            FovAxis::Horizontal => options.width,
            FovAxis::Vertical => options.height,
        };
        camera.fov.to_radians() / pixels.max(1) as f64
    }

    fn error(&self, node: &Node, message: impl Into<String>) -> SceneError {
        self.src.error(node.span.start, node.name(), message)
    }

    /// Pass 1: scene-wide nodes and materials; refuses unknown top-level keys.
    fn scene_node(&mut self, node: &'a Node<'a>) -> Result<()> {
        let src = self.src;
        let once = |set: bool| {
            if set {
                Err(self.error(node, format!("`{}` is given twice", node.name())))
            } else {
                Ok(())
            }
        };
        match node.name() {
            "settings" => {
                once(self.options.is_some())?;
                self.options = Some(settings::settings(src, node)?);
            }
            "background" => {
                once(self.background.is_some())?;
                self.background = Some(settings::background(src, node)?);
            }
            "camera" => {
                once(self.camera.is_some())?;
                self.camera = Some(settings::camera(src, node)?);
            }
            "point-light" => self.lights.push(settings::point_light(src, node)?),
            "directional-light" => self.lights.push(settings::directional_light(src, node)?),
            "material" => {
                let (name, m) = settings::material(src, node)?;
                // `default` is preset at index 0 and may be redefined once.
                if !self.defined_materials.insert(name) {
                    return Err(self.error(node, format!("material `{name}` is defined twice")));
                }
                self.materials.add(name.to_string(), m);
            }
            "object" | "instance" | "instance-array" | "scatter" => {}
            name if primitives::is_primitive(name) => {}
            name => {
                let expected: Vec<&str> = TOP_LEVEL
                    .iter()
                    .copied()
                    .chain(primitives::names())
                    .collect();
                return Err(self.error(
                    node,
                    format!(
                        "unknown key `{name}` at the top level; expected one of: {}",
                        expected.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Pass 2: `object` definitions and top-level primitives.
    fn geometry_node(&mut self, node: &'a Node<'a>) -> Result<()> {
        if node.name() == "object" {
            return self.object(node);
        }
        let Some(desc) = self.decode_primitive(node) else {
            return Ok(());
        };
        let geometries = self.build(desc?)?;
        match self.top_level {
            Some(proto) => {
                self.prototypes[proto as usize]
                    .geometries
                    .extend(geometries);
                Ok(())
            }
            None => {
                let proto = self.add_prototype(TOP_LEVEL_OBJECT.to_string(), geometries);
                self.top_level = Some(proto);
                self.add_instance(node, proto, Transform::IDENTITY, None)
            }
        }
    }

    fn decode_primitive(&self, node: &Node) -> Option<Result<PrimitiveDesc>> {
        let cx = Context {
            src: self.src,
            materials: &self.materials,
            clock: self.clock,
            pixel_angle: self.pixel_angle(),
            overrides: self.overrides,
            kinds: &self.kinds,
        };
        primitives::decode(&cx, node)
    }

    fn object(&mut self, node: &'a Node<'a>) -> Result<()> {
        let (name, forward, contents) = Fields::decode(self.src, node, |f| {
            let name = f.argument(0, "name")?;
            let forward = nesting(f)?;
            let contents = f.nodes(primitives::names().chain(PLACEMENTS.iter().copied()))?;
            Ok((name, forward, contents))
        })?;
        if self.objects.contains_key(name) {
            return Err(self.error(node, format!("object `{name}` is defined twice")));
        }
        let mut geometries = Vec::new();
        let mut children = Vec::new();
        for child in contents {
            if let Some(desc) = self.decode_primitive(child) {
                geometries.extend(self.build(desc?)?);
            } else {
                children.push(child);
            }
        }
        if geometries.is_empty() && children.is_empty() {
            return Err(self.error(
                node,
                format!("object `{name}` has no primitives and no instances"),
            ));
        }
        let proto =
            (!geometries.is_empty()).then(|| self.add_prototype(name.to_string(), geometries));
        self.objects.insert(
            name.to_string(),
            ObjectDef {
                proto,
                children,
                forward,
            },
        );
        Ok(())
    }

    /// Pass 3: a top-level `instance`, `instance-array` or `scatter`.
    fn placement(&mut self, node: &'a Node<'a>) -> Result<()> {
        let mut stack = Vec::new();
        match self.placements_of(node)? {
            Placements::One {
                object,
                transform,
                material,
            } => self.flatten(node, object, transform, material, &mut stack),
            Placements::Bulk {
                object,
                placements,
                material,
            } => self.flatten_bulk(node, object, placements, material, &mut stack),
        }
    }

    /// The shapes of the object `name`, for `scatter` to stand on.
    fn ground(&self, name: &str) -> std::result::Result<scatter::Ground, String> {
        let proto = self
            .objects
            .get(name)
            .ok_or_else(|| format!("unknown object `{name}`"))?
            .proto
            .ok_or_else(|| format!("object `{name}` has no geometry of its own"))?;
        let mut shapes = Vec::new();
        let mut bounds = crate::math::Aabb::EMPTY;
        for g in &self.prototypes[proto as usize].geometries {
            match &g.kind {
                GeometryKind::Shape(s) => {
                    bounds = bounds.union(s.bounds());
                    shapes.push(s.clone());
                }
                GeometryKind::Mesh(_) => {
                    return Err(format!(
                        "object `{name}` holds a mesh; `scatter` stands on shapes (a terrain with trace \"dda\")"
                    ))
                }
            }
        }
        Ok(scatter::Ground { shapes, bounds })
    }

    /// What a placement node places: one object by an f64 transform
    /// (`instance`), or many as f32 records (`instance-array`, `scatter`).
    fn placements_of(&self, node: &'a Node<'a>) -> Result<Placements<'a>> {
        if node.name() == "scatter" {
            let ground = |name: &str| self.ground(name);
            let a = scatter::decode(self.src, &self.materials, node, &ground)?;
            return Ok(Placements::Bulk {
                object: a.object,
                placements: a.placements,
                material: a.material,
            });
        }
        if node.name() == "instance-array" {
            let a = instance::decode_array(self.src, &self.materials, node)?;
            return Ok(Placements::Bulk {
                object: a.object,
                placements: a.placements,
                material: a.material,
            });
        }
        let p = instance::decode(self.src, &self.materials, node)?;
        Ok(Placements::One {
            object: p.object,
            transform: p.transform,
            material: p.material,
        })
    }

    /// The definition of `object`, refusing unknown names, cycles and
    /// nesting deeper than [`MAX_GROUP_DEPTH`].
    fn definition(&self, at: &Node, object: &str, stack: &[&str]) -> Result<&ObjectDef<'a>> {
        let Some(def) = self.objects.get(object) else {
            let mut known: Vec<&str> = self.objects.keys().map(String::as_str).collect();
            known.sort_unstable();
            let known = if known.is_empty() {
                "none".to_string()
            } else {
                known.join(", ")
            };
            return Err(self.error(at, format!("unknown object `{object}`; defined: {known}")));
        };
        if stack.contains(&object) {
            let cycle: Vec<&str> = stack.iter().copied().chain([object]).collect();
            return Err(self.error(
                at,
                format!("instances form a cycle: {}", cycle.join(" -> ")),
            ));
        }
        if stack.len() >= MAX_GROUP_DEPTH {
            return Err(self.error(
                at,
                format!("groups nest deeper than {MAX_GROUP_DEPTH} levels"),
            ));
        }
        Ok(def)
    }

    /// Places `object` with `transform`: its own geometry as one instance,
    /// its nested placements recursively, composed into one level (this
    /// Embree build allows a single instance level, and the BVH backend is
    /// fastest on one level too). Inner material overrides win over outer.
    fn flatten(
        &mut self,
        at: &'a Node<'a>,
        object: &'a str,
        transform: Transform,
        material: Option<u32>,
        stack: &mut Vec<&'a str>,
    ) -> Result<()> {
        if self.definition(at, object, stack)?.forward {
            let group = self.group_prototype(at, object, stack)?;
            return self.add_instance(at, group, transform, material);
        }
        self.flatten_contents(at, object, transform, material, stack)
    }

    /// The object's own geometry and its placements, flattened.
    fn flatten_contents(
        &mut self,
        at: &'a Node<'a>,
        object: &'a str,
        transform: Transform,
        material: Option<u32>,
        stack: &mut Vec<&'a str>,
    ) -> Result<()> {
        let def = &self.objects[object];
        let (proto, children) = (def.proto, def.children.clone());
        if let Some(proto) = proto {
            self.add_instance(at, proto, transform, material)?;
        }
        stack.push(object);
        for child in children {
            match self.placements_of(child)? {
                Placements::One {
                    object: inner,
                    transform: t,
                    material: m,
                } => self.flatten(child, inner, transform.then(&t), m.or(material), stack)?,
                Placements::Bulk {
                    object: inner,
                    placements,
                    material: m,
                } => {
                    let placements = if transform.is_identity() {
                        placements
                    } else {
                        placements
                            .iter()
                            .map(|a| Affine32::from_affine(&(transform.m * a.affine())))
                            .collect()
                    };
                    self.flatten_bulk(child, inner, placements, m.or(material), stack)?
                }
            }
        }
        stack.pop();
        Ok(())
    }

    /// [`Self::flatten`] for many placements of one object given as f32
    /// records: they stay records, one run per prototype reached.
    fn flatten_bulk(
        &mut self,
        at: &'a Node<'a>,
        object: &'a str,
        placements: Vec<Affine32>,
        material: Option<u32>,
        stack: &mut Vec<&'a str>,
    ) -> Result<()> {
        let def = self.definition(at, object, stack)?;
        if def.forward {
            let group = self.group_prototype(at, object, stack)?;
            return self.add_run(at, group, placements, material);
        }
        let (proto, children) = (def.proto, def.children.clone());
        stack.push(object);
        for child in children {
            let (inner, composed, m) = match self.placements_of(child)? {
                Placements::One {
                    object: inner,
                    transform: t,
                    material: m,
                } => (
                    inner,
                    placements
                        .iter()
                        .map(|a| Affine32::from_affine(&(a.affine() * t.m)))
                        .collect(),
                    m,
                ),
                Placements::Bulk {
                    object: inner,
                    placements: own,
                    material: m,
                } => {
                    let count = placements.len() as u128 * own.len() as u128;
                    self.check_instance_count(child, count)?;
                    let mut composed = Vec::with_capacity(count as usize);
                    for a in &placements {
                        let outer = a.affine();
                        composed.extend(
                            own.iter()
                                .map(|b| Affine32::from_affine(&(outer * b.affine()))),
                        );
                    }
                    (inner, composed, m)
                }
            };
            self.flatten_bulk(child, inner, composed, m.or(material), stack)?;
        }
        stack.pop();
        if let Some(proto) = proto {
            self.add_run(at, proto, placements, material)?;
        }
        Ok(())
    }

    /// The prototype holding a forwarded group (built once per object): its
    /// contents flattened into an inner world with its own BVH.
    fn group_prototype(
        &mut self,
        at: &'a Node<'a>,
        object: &'a str,
        stack: &mut Vec<&'a str>,
    ) -> Result<u32> {
        if let Some(&p) = self.groups.get(object) {
            return Ok(p);
        }
        let outer = std::mem::take(&mut self.instances);
        stack.push(object);
        let inner = self.flatten_contents(at, object, Transform::IDENTITY, None, stack);
        stack.pop();
        let inner_instances = std::mem::replace(&mut self.instances, outer);
        inner?;
        let world = Arc::new(World {
            prototypes: self.prototypes.clone(),
            instances: inner_instances,
        });
        let group: Arc<dyn Shape> = Arc::new(Group::new(world));
        let proto = self.add_prototype(
            format!("{object} (group)"),
            vec![Geometry {
                kind: GeometryKind::Shape(group),
                material: 0,
            }],
        );
        self.groups.insert(object.to_string(), proto);
        Ok(proto)
    }

    /// Turns a description into geometry, loading mesh files.
    fn build(&mut self, desc: PrimitiveDesc) -> Result<Vec<Geometry>> {
        let material = desc.material.unwrap_or(0);
        let shape = |kind: GeometryKind| vec![Geometry { kind, material }];
        Ok(match desc.shape {
            ShapeDesc::Mesh { path } => self
                .mesh_file(&path, desc.offset)?
                .iter()
                .map(|(mesh, own)| Geometry {
                    kind: GeometryKind::Mesh(mesh.clone()),
                    material: desc.material.or(*own).unwrap_or(0),
                })
                .collect(),
            ShapeDesc::Triangles(mesh) => shape(GeometryKind::Mesh(mesh)),
            // The geometry's own material applies to every part without
            // one, so the shape needs no material wrapper of its own.
            other => shape(GeometryKind::Shape(self.shape_of(
                other,
                None,
                desc.offset,
            )?)),
        })
    }

    /// Builds a non-mesh description into one shape: CSG trees and
    /// transformed primitives recursively, each operand keeping its own
    /// material as a part of the tree.
    fn shape_of(
        &mut self,
        shape: ShapeDesc,
        material: Option<u32>,
        offset: usize,
    ) -> Result<Arc<dyn Shape>> {
        let operand = |l: &mut Self, d: PrimitiveDesc| -> Result<Arc<dyn Shape>> {
            let at = d.offset;
            let s = l.shape_of(d.shape, d.material, at)?;
            if Csg::check_solid(s.as_ref()).is_err() {
                return Err(l.src.error(
                    at,
                    s.kind(),
                    format!(
                        "`{}` has no inside, so it cannot be a CSG operand",
                        s.kind()
                    ),
                ));
            }
            Ok(s)
        };
        Ok(match shape {
            ShapeDesc::Shape(s) => match material {
                Some(m) => Arc::new(Placed::new(s, Transform::IDENTITY, Some(m))),
                None => s,
            },
            ShapeDesc::Transformed { transform, child } => {
                let m = child.material.or(material);
                let s = self.shape_of(child.shape, None, child.offset)?;
                Arc::new(Placed::new(s, transform, m))
            }
            ShapeDesc::Csg { op, operands } => {
                let mut it = operands.into_iter();
                let first = it
                    .next()
                    .ok_or_else(|| self.src.error(offset, "csg", "a CSG node needs operands"))?;
                let mut acc = operand(self, first)?;
                for d in it {
                    let rhs = operand(self, d)?;
                    acc = Arc::new(Csg::new(op, acc, rhs));
                }
                match material {
                    Some(m) => Arc::new(Placed::new(acc, Transform::IDENTITY, Some(m))),
                    None => acc,
                }
            }
            ShapeDesc::Triangles(_) => {
                return Err(self.src.error(
                    offset,
                    "trace",
                    "a terrain traced as a mesh cannot be transformed or a CSG operand; \
                     place it by an instance, or trace it \"dda\"",
                ))
            }
            ShapeDesc::Mesh { path } => {
                // A mesh as a solid (a CSG operand or a transformed
                // primitive): the file's meshes merged, closed and oriented.
                let file = self.mesh_file(&path, offset)?;
                let mut merged = TriangleMesh {
                    name: path.display().to_string(),
                    ..TriangleMesh::default()
                };
                for (m, _) in file.iter() {
                    let base = merged.positions.len() as u32;
                    merged.positions.extend_from_slice(&m.positions);
                    merged
                        .indices
                        .extend(m.indices.iter().map(|t| t.map(|i| i + base)));
                }
                let file_material = file.first().and_then(|(_, own)| *own);
                let solid = MeshSolid::new(Arc::new(merged)).map_err(|e| {
                    self.src.error(
                        offset,
                        "mesh",
                        format!("cannot use the mesh as a solid: {e}"),
                    )
                })?;
                Arc::new(Placed::new(
                    Arc::new(solid),
                    Transform::IDENTITY,
                    material.or(file_material),
                ))
            }
        })
    }

    /// Imports a mesh file once and registers its materials as
    /// `"<path from the scene's directory>:<material name>"`.
    fn mesh_file(&mut self, path: &Path, offset: usize) -> Result<MeshFile> {
        if let Some(m) = self.mesh_files.get(path) {
            return Ok(m.clone());
        }
        let imported = match self.meshes.get(path) {
            Some(m) => m.clone(),
            None => {
                let m = Arc::new(self.import_mesh(path, offset)?);
                self.meshes.insert(path.to_path_buf(), m.clone());
                m
            }
        };
        let dir = self.src.path.parent().unwrap_or(Path::new(""));
        let shown = path.strip_prefix(dir).unwrap_or(path).display().to_string();
        let ids: Vec<u32> = imported
            .materials
            .iter()
            .map(|m| {
                self.materials
                    .add_unique(format!("{shown}:{}", m.name), m.material.clone())
            })
            .collect();
        let file: MeshFile = Arc::new(
            imported
                .meshes
                .iter()
                .map(|(mesh, own)| (mesh.clone(), own.and_then(|i| ids.get(i).copied())))
                .collect(),
        );
        self.mesh_files.insert(path.to_path_buf(), file.clone());
        Ok(file)
    }

    /// Reads a mesh file (once per [`SceneFile`]).
    fn import_mesh(&self, path: &Path, offset: usize) -> Result<MeshImport> {
        let fail = |msg: String| self.src.error(offset, "mesh", msg);
        if !path.is_file() {
            return Err(fail(format!("mesh file `{}` not found", path.display())));
        }
        let imported = import::import(path)
            .map_err(|e| fail(format!("cannot import `{}`: {e}", path.display())))?;
        Ok(MeshImport {
            meshes: imported
                .meshes
                .into_iter()
                .map(|m| (Arc::new(m.mesh), m.material))
                .collect(),
            materials: imported.materials,
        })
    }

    fn add_prototype(&mut self, name: String, geometries: Vec<Geometry>) -> u32 {
        self.prototypes.push(Prototype { name, geometries });
        (self.prototypes.len() - 1) as u32
    }

    /// Refuses `more` placements beyond [`MAX_INSTANCES`], before anything
    /// is allocated for them.
    fn check_instance_count(&self, node: &Node, more: u128) -> Result<()> {
        if self.instances.len() as u128 + more > MAX_INSTANCES as u128 {
            return Err(self.error(
                node,
                format!(
                    "{} instances and {more} more: at most {MAX_INSTANCES}",
                    self.instances.len()
                ),
            ));
        }
        Ok(())
    }

    fn add_instance(
        &mut self,
        node: &Node,
        prototype: u32,
        transform: Transform,
        material: Option<u32>,
    ) -> Result<()> {
        self.check_instance_count(node, 1)?;
        self.instances.push(Instance {
            prototype,
            transform,
            material,
        });
        Ok(())
    }

    fn add_run(
        &mut self,
        node: &Node,
        prototype: u32,
        placements: Vec<Affine32>,
        material: Option<u32>,
    ) -> Result<()> {
        self.check_instance_count(node, placements.len() as u128)?;
        self.instances.push_run(InstanceRun {
            prototype,
            material,
            placements,
        });
        Ok(())
    }

    fn finish(self) -> Scene {
        Scene {
            path: self.src.path.to_path_buf(),
            camera: self.camera.unwrap_or_default(),
            lights: self.lights,
            materials: self.materials.list,
            material_names: self.materials.names,
            background: self.background.unwrap_or(DVec3::ZERO),
            options: self.options.unwrap_or_default(),
            world: Arc::new(World {
                prototypes: self.prototypes,
                instances: self.instances,
            }),
        }
    }
}
