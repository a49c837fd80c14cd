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
mod instance_file;
pub mod language;
mod materials;
pub mod memory;
mod meshes;
pub mod names;
mod pigments;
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
use self::meshes::{InstancedPart, MeshCache, MeshFile, MeshImport};
use self::primitives::{Context, PrimitiveDesc, SceneClock, ShapeDesc};
use self::source::Source;
use crate::accel::group::Group;
use crate::csg::{self, Csg};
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
pub use self::settings::{MAX_PIXELS, MAX_SIDE, MAX_SPP};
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
    /// The files the scene includes (read on the first decode).
    included: Option<Vec<(PathBuf, String)>>,
    meshes: MeshCache,
    /// The last decode and its time, while the scene has no keyframes.
    still: Option<Scene>,
    overrides: Overrides,
    /// The primitive kinds (node names) of the last decode.
    kinds: BTreeSet<&'static str>,
    times: DecodeTimes,
    memory_limit: u64,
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

/// Scene bytes as text; invalid UTF-8 is reported at its byte offset and
/// `line:col` (counted in the valid text before it).
fn utf8_scene(bytes: Vec<u8>, path: &Path) -> Result<String> {
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let valid = std::str::from_utf8(&bytes[..offset]).unwrap_or_default();
        let (line, col) = Source::new(path, valid).position(offset);
        SceneError {
            file: path.to_path_buf(),
            line,
            col,
            key: None,
            message: format!(
                "invalid UTF-8 at byte {offset} (0x{:02x}): scene files are UTF-8",
                bytes[offset]
            ),
        }
    })
}

impl SceneFile {
    /// Reads the file; errors name the path.
    pub fn read(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|e| SceneError {
            file: path.to_path_buf(),
            line: 0,
            col: 0,
            key: None,
            message: format!("cannot read the scene: {e}"),
        })?;
        Ok(Self::from_text(utf8_scene(bytes, path)?, path))
    }

    /// Scene text; `path` names the file in errors and is the base of
    /// relative mesh paths.
    pub fn from_text(text: String, path: &Path) -> Self {
        Self {
            path: path.to_path_buf(),
            text,
            included: None,
            meshes: HashMap::new(),
            still: None,
            overrides: Overrides::default(),
            kinds: BTreeSet::new(),
            times: DecodeTimes::default(),
            memory_limit: memory::default_limit(),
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

    /// Decodes refuse scenes whose estimated memory passes `bytes`
    /// (default: [`memory::default_limit`]).
    pub fn with_memory_limit(mut self, bytes: u64) -> Self {
        if bytes != self.memory_limit {
            self.still = None;
        }
        self.memory_limit = bytes;
        self
    }

    /// The stage times of the last [`SceneFile::at`].
    pub fn times(&self) -> DecodeTimes {
        self.times
    }

    /// The scene at scene time `time` seconds (an animation frame is at
    /// `frame / fps`): keyframed values (blobs) sampled there, and `clock`
    /// bound to it in expressions. Mesh files are not read again.
    pub fn at(&mut self, time: f64) -> Result<Scene> {
        self.times = DecodeTimes::default();
        if let Some(scene) = &self.still {
            return Ok(scene.clone());
        }
        let start = std::time::Instant::now();
        let clock = SceneClock::at(time);
        if self.included.is_none() {
            self.included = Some(language::gather(&self.path, &self.text)?);
        }
        let mut files = source::Files::one(&self.path, &self.text);
        for (path, text) in self.included.iter().flatten() {
            files.add(path, text);
        }
        let docs = (0..files.texts().len())
            .map(|i| files.parse(i))
            .collect::<Result<Vec<_>>>()?;
        let (doc, scopes) = language::expand(&files, docs, time)?;
        let src = Source::with(files, scopes);
        let parsed = std::time::Instant::now();
        let mut l = Loader::new(
            &src,
            &clock,
            &self.overrides,
            std::mem::take(&mut self.meshes),
        );
        l.memory_limit = self.memory_limit;
        let decoded = l.decode_document(&doc);
        self.meshes = std::mem::take(&mut l.meshes);
        self.kinds = l.kinds.take();
        decoded?;
        let scene = l.finish();
        self.times = DecodeTimes {
            parse: parsed - start,
            load: parsed.elapsed(),
        };
        if !clock.sampled() && !src.scopes.clock_read() {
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
///
/// ```
/// use std::path::Path;
/// use rootray::scene::format::load_str;
///
/// let scene = load_str("camera { position 0 0 5 }\nsphere { radius 1 }\n", Path::new("s.kdl")).unwrap();
/// assert_eq!(scene.world.instances.len(), 1);
/// let e = load_str("sphere { raduis 1 }\n", Path::new("s.kdl")).unwrap_err();
/// assert_eq!((e.line, e.col, e.key.as_deref()), (1, 10, Some("raduis")));
/// ```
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
    "area-light",
    "material",
    "object",
    "instance",
    "instance-array",
    "instance-file",
    "scatter",
];

/// Nodes that place objects (at the top level, or inside an object to make
/// a group).
const PLACEMENTS: &[&str] = &["instance", "instance-array", "instance-file", "scatter"];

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

/// A placement inside an object.
#[derive(Clone)]
enum Child<'a> {
    /// A placement node (`instance`, `instance-array`, ...).
    Node(&'a Node<'a>),
    /// A mesh file's part placed more than once, by the `mesh` node `at`.
    Part {
        at: &'a Node<'a>,
        prototype: u32,
        part: Arc<InstancedPart>,
    },
}

/// An object: its own geometry (if any) and the placements inside it.
struct ObjectDef<'a> {
    proto: Option<u32>,
    children: Vec<Child<'a>>,
    /// `nesting="forward"`: placed as one [`Group`] primitive whose inner
    /// BVH holds its contents once, instead of being flattened.
    forward: bool,
}

/// Every record of `outer` after every inner placement, outer-major: the
/// records of bulk-placed contents of a bulk-placed object (the caller
/// checks the count first).
fn products(
    outer: &[Affine32],
    inner: impl Iterator<Item = glam::DAffine3> + Clone,
) -> Vec<Affine32> {
    let mut out = Vec::with_capacity(outer.len() * inner.clone().count());
    for a in outer {
        let a = a.affine();
        out.extend(inner.clone().map(|b| Affine32::from_affine(&(a * b))));
    }
    out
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

/// What a primitive node builds: geometry for the object holding it, and
/// (a `mesh` file's reused parts) placements inside that object.
struct Built<'a> {
    geometries: Vec<Geometry>,
    parts: Vec<Child<'a>>,
}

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
    /// [`memory`]'s limit, and the estimate of what the placements so far
    /// commit.
    memory_limit: u64,
    committed: u64,
    /// The prototype of the primitives written at the top level, placed once
    /// (the first instance): one object of many geometries, not an instance
    /// per primitive, so a ray meets them in one acceleration structure
    /// without an instance transform per primitive. Their order, and so the
    /// order of hit addresses, is the order in the file.
    top_level: Option<u32>,
    meshes: MeshCache,
    /// The mesh files of this decode, their materials added.
    mesh_files: HashMap<PathBuf, Arc<MeshFile>>,
    /// The prototype of each instanced mesh-file part, by file, part and
    /// the `mesh` node's material.
    part_prototypes: HashMap<(PathBuf, usize, Option<u32>), u32>,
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
            part_prototypes: HashMap::new(),
            clock,
            overrides,
            kinds: RefCell::new(BTreeSet::new()),
            memory_limit: u64::MAX,
            committed: 0,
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
            "area-light" => self.lights.push(settings::area_light(src, node)?),
            "material" => {
                let (name, m) = settings::material(src, node)?;
                // `default` is preset at index 0 and may be redefined once.
                if !self.defined_materials.insert(name) {
                    return Err(self.error(node, format!("material `{name}` is defined twice")));
                }
                self.materials.add(name.to_string(), m);
            }
            "object" | "instance" | "instance-array" | "instance-file" | "scatter" => {}
            name if primitives::is_primitive(name) => {}
            name => {
                let expected: Vec<&str> = TOP_LEVEL
                    .iter()
                    .copied()
                    .chain(primitives::names())
                    .collect();
                let hint = crate::scene::error::did_you_mean(name, &expected)
                    .map_or(String::new(), |k| format!("; did you mean `{k}`?"));
                return Err(self.error(
                    node,
                    format!(
                        "unknown key `{name}` at the top level; expected one of: {}{hint}",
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
        let built = self.build(node, desc?)?;
        match self.top_level {
            Some(proto) => self.prototypes[proto as usize]
                .geometries
                .extend(built.geometries),
            None if built.geometries.is_empty() => {}
            None => {
                let proto = self.add_prototype(TOP_LEVEL_OBJECT.to_string(), built.geometries);
                self.top_level = Some(proto);
                self.add_instance(node, proto, Transform::IDENTITY, None)?;
            }
        }
        for part in &built.parts {
            self.place_child(part, &Transform::IDENTITY, None, &mut Vec::new())?;
        }
        Ok(())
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
                let built = self.build(child, desc?)?;
                geometries.extend(built.geometries);
                children.extend(built.parts);
            } else {
                children.push(Child::Node(child));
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

    /// Pass 3: a top-level placement node ([`PLACEMENTS`]).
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
    /// (`instance`), or many as f32 records (`instance-array`,
    /// `instance-file`, `scatter`).
    fn placements_of(&self, node: &'a Node<'a>) -> Result<Placements<'a>> {
        let (src, materials) = (self.src, &self.materials);
        let bulk = match node.name() {
            "scatter" => scatter::decode(src, materials, node, &|name: &str| self.ground(name))?,
            "instance-file" => instance_file::decode(src, materials, node)?,
            "instance-array" => {
                let reserve =
                    |n: u64| self.check_instances(node, n as u128, memory::BULK_INSTANCE_BYTES);
                instance::decode_array(src, materials, node, &reserve)?
            }
            _ => {
                let p = instance::decode(src, materials, node)?;
                return Ok(Placements::One {
                    object: p.object,
                    transform: p.transform,
                    material: p.material,
                });
            }
        };
        Ok(Placements::Bulk {
            object: bulk.object,
            placements: bulk.placements,
            material: bulk.material,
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
        for child in &children {
            self.place_child(child, &transform, material, stack)?;
        }
        stack.pop();
        Ok(())
    }

    /// One placement inside an object placed by `transform`, flattened.
    fn place_child(
        &mut self,
        child: &Child<'a>,
        transform: &Transform,
        material: Option<u32>,
        stack: &mut Vec<&'a str>,
    ) -> Result<()> {
        let outer = |placements: Vec<Affine32>| {
            if transform.is_identity() {
                placements
            } else {
                placements
                    .iter()
                    .map(|a| Affine32::from_affine(&(transform.m * a.affine())))
                    .collect()
            }
        };
        let child = match child {
            Child::Node(node) => *node,
            Child::Part {
                at,
                prototype,
                part,
            } => {
                let count = part.placement_count() as u128;
                self.check_instances(at, count, memory::BULK_INSTANCE_BYTES)?;
                for t in &part.one {
                    self.add_instance(at, *prototype, transform.then(t), material)?;
                }
                if !part.bulk.is_empty() {
                    self.add_run(at, *prototype, outer(part.bulk.clone()), material)?;
                }
                return Ok(());
            }
        };
        match self.placements_of(child)? {
            Placements::One {
                object: inner,
                transform: t,
                material: m,
            } => self.flatten(child, inner, transform.then(&t), m.or(material), stack),
            Placements::Bulk {
                object: inner,
                placements,
                material: m,
            } => self.flatten_bulk(child, inner, outer(placements), m.or(material), stack),
        }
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
            let child = match child {
                Child::Node(node) => node,
                Child::Part {
                    at,
                    prototype,
                    part,
                } => {
                    // Every placement of the part in one run.
                    let count = placements.len() as u128 * part.placement_count() as u128;
                    self.check_instances(at, count, memory::BULK_INSTANCE_BYTES)?;
                    let inner = part
                        .one
                        .iter()
                        .map(|t| t.m)
                        .chain(part.bulk.iter().map(Affine32::affine));
                    self.add_run(at, prototype, products(&placements, inner), material)?;
                    continue;
                }
            };
            let (inner, composed, m) = match self.placements_of(child)? {
                Placements::One {
                    object: inner,
                    transform: t,
                    material: m,
                } => {
                    let count = placements.len() as u128;
                    self.check_instances(child, count, memory::BULK_INSTANCE_BYTES)?;
                    let composed = placements
                        .iter()
                        .map(|a| Affine32::from_affine(&(a.affine() * t.m)))
                        .collect();
                    (inner, composed, m)
                }
                Placements::Bulk {
                    object: inner,
                    placements: own,
                    material: m,
                } => {
                    let count = placements.len() as u128 * own.len() as u128;
                    self.check_instances(child, count, memory::BULK_INSTANCE_BYTES)?;
                    (
                        inner,
                        products(&placements, own.iter().map(Affine32::affine)),
                        m,
                    )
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

    /// Turns the description of primitive `node` into geometry, loading
    /// mesh files.
    fn build(&mut self, node: &'a Node<'a>, desc: PrimitiveDesc) -> Result<Built<'a>> {
        let material = desc.material.unwrap_or(0);
        let shape = |kind: GeometryKind| Built {
            geometries: vec![Geometry { kind, material }],
            parts: Vec::new(),
        };
        Ok(match desc.shape {
            ShapeDesc::Mesh { path } => self.mesh_parts(node, &path, desc.material, desc.offset)?,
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

    /// `s`, or the error at `offset` if it nests deeper than render threads
    /// can trace ([`csg::MAX_DEPTH`]).
    fn within_depth(&self, s: Arc<dyn Shape>, offset: usize, key: &str) -> Result<Arc<dyn Shape>> {
        if s.depth() > csg::MAX_DEPTH {
            return Err(self.src.error(
                offset,
                key,
                format!(
                    "CSG nodes and transforms nest deeper than {} levels here \
                     (operands fold left to right, so `union` of n children is n deep; \
                     group many solids in a nested `union`)",
                    csg::MAX_DEPTH
                ),
            ));
        }
        Ok(s)
    }

    /// A `mesh` node: the file's parts placed once as geometry of the
    /// holding object, the others as a prototype each, placed inside it
    /// ([`meshes`]).
    fn mesh_parts(
        &mut self,
        node: &'a Node<'a>,
        path: &Path,
        material: Option<u32>,
        offset: usize,
    ) -> Result<Built<'a>> {
        let file = self.mesh_file(path, offset)?;
        let geometry = |(mesh, own): &(Arc<TriangleMesh>, Option<usize>)| Geometry {
            kind: GeometryKind::Mesh(mesh.clone()),
            material: material.or(file.material(*own)).unwrap_or(0),
        };
        let geometries = file.import.baked.iter().map(geometry).collect();
        let mut parts = Vec::new();
        for (k, part) in file.import.instanced.iter().enumerate() {
            let key = (path.to_path_buf(), k, material);
            let prototype = match self.part_prototypes.get(&key) {
                Some(&p) => p,
                None => {
                    let p = self.add_prototype(
                        format!("{}:{}", path.display(), part.name),
                        part.meshes.iter().map(geometry).collect(),
                    );
                    self.part_prototypes.insert(key, p);
                    p
                }
            };
            parts.push(Child::Part {
                at: node,
                prototype,
                part: part.clone(),
            });
        }
        Ok(Built { geometries, parts })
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
                self.within_depth(Arc::new(Placed::new(s, transform, m)), offset, "transform")?
            }
            ShapeDesc::Csg { op, operands } => {
                let mut it = operands.into_iter();
                let first = it
                    .next()
                    .ok_or_else(|| self.src.error(offset, "csg", "a CSG node needs operands"))?;
                let mut acc = operand(self, first)?;
                for d in it {
                    let at = d.offset;
                    let rhs = operand(self, d)?;
                    acc = self.within_depth(Arc::new(Csg::new(op, acc, rhs)), at, op.name())?;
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
                let copies = file.import.copies().map_err(|e| {
                    self.src.error(
                        offset,
                        "mesh",
                        format!("cannot use the mesh as a solid: {e}"),
                    )
                })?;
                let mut merged = TriangleMesh {
                    name: path.display().to_string(),
                    ..TriangleMesh::default()
                };
                for (m, _) in &copies {
                    let base = merged.positions.len() as u32;
                    merged.positions.extend_from_slice(&m.positions);
                    merged
                        .indices
                        .extend(m.indices.iter().map(|t| t.map(|i| i + base)));
                }
                let file_material = copies.first().and_then(|(_, own)| file.material(*own));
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
    fn mesh_file(&mut self, path: &Path, offset: usize) -> Result<Arc<MeshFile>> {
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
        let file = Arc::new(MeshFile {
            import: imported,
            ids,
        });
        self.mesh_files.insert(path.to_path_buf(), file.clone());
        Ok(file)
    }

    /// Reads a mesh file (once per [`SceneFile`]).
    fn import_mesh(&self, path: &Path, offset: usize) -> Result<MeshImport> {
        let fail = |msg: String| self.src.error(offset, "mesh", msg);
        if !path.is_file() {
            return Err(fail(format!("mesh file `{}` not found", path.display())));
        }
        let cannot = |e: String| fail(format!("cannot import `{}`: {e}", path.display()));
        let imported = import::import(path).map_err(|e| cannot(e.to_string()))?;
        MeshImport::new(imported).map_err(cannot)
    }

    fn add_prototype(&mut self, name: String, geometries: Vec<Geometry>) -> u32 {
        self.prototypes.push(Prototype { name, geometries });
        (self.prototypes.len() - 1) as u32
    }

    /// Refuses `more` placements of `each` estimated bytes beyond
    /// [`MAX_INSTANCES`] or the memory limit, before anything is allocated
    /// for them.
    fn check_instances(&self, node: &Node, more: u128, each: u64) -> Result<()> {
        if self.instances.len() as u128 + more > MAX_INSTANCES as u128 {
            return Err(self.error(
                node,
                format!(
                    "{} instances and {more} more: at most {MAX_INSTANCES}",
                    self.instances.len()
                ),
            ));
        }
        let need = (self.committed as u128).saturating_add(more.saturating_mul(each as u128));
        if need > self.memory_limit as u128 {
            let need = u64::try_from(need).unwrap_or(u64::MAX);
            return Err(self.error(
                node,
                format!(
                    "the instances need an estimated {} ({more} more at about {each} B each), more than the memory limit of {} (`--memory-limit`)",
                    memory::human(need),
                    memory::human(self.memory_limit)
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
        self.check_instances(node, 1, memory::EXPLICIT_INSTANCE_BYTES)?;
        self.committed += memory::EXPLICIT_INSTANCE_BYTES;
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
        let n = placements.len() as u64;
        self.check_instances(node, n as u128, memory::BULK_INSTANCE_BYTES)?;
        self.committed += n * memory::BULK_INSTANCE_BYTES;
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
