//! Building a [`Scene`] in code, without a scene file: camera, lights,
//! materials, shapes placed once, and objects placed by instances.
//!
//! ```
//! use rootray::math::{DVec3, Transform};
//! use rootray::scene::{Material, SceneBuilder};
//! use rootray::shapes::sphere::Sphere;
//!
//! let mut b = SceneBuilder::new();
//! let red = b.material("red", Material { color: DVec3::new(0.8, 0.1, 0.1), ..Material::default() });
//! b.camera(DVec3::new(0.0, 1.0, 6.0), DVec3::ZERO)
//!     .size(64, 48)
//!     .point_light(DVec3::new(3.0, 5.0, 4.0), DVec3::ONE)
//!     .shape(Sphere::new(DVec3::ZERO, 1.0), red);
//! let ball = b.object("ball", [(Sphere::new(DVec3::ZERO, 0.3), red)]);
//! b.instance(ball, Transform::translate(DVec3::new(1.5, 0.0, 0.0)));
//! let scene = b.build();
//! assert_eq!(scene.world.prototypes.len(), 2);
//! assert_eq!(scene.world.instances.len(), 2);
//! assert_eq!(scene.material_names, ["default", "red"]);
//! ```

use std::path::PathBuf;
use std::sync::Arc;

use crate::math::{DVec3, Transform};
use crate::shapes::Shape;
use crate::world::{Geometry, GeometryKind, Instance, Prototype, World};

use super::{Camera, Light, Material, RenderOptions, Scene};

/// A material of the scene being built (index into [`Scene::materials`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MaterialId(pub u32);

/// An object (prototype) of the scene being built, to be placed by
/// [`SceneBuilder::instance`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObjectId(pub u32);

/// Collects a scene; [`SceneBuilder::build`] makes it. Shapes given to
/// [`SceneBuilder::shape`] form one object placed once where they are, as
/// a scene file's top-level primitives do.
#[derive(Debug)]
pub struct SceneBuilder {
    camera: Camera,
    lights: Vec<Light>,
    materials: Vec<Material>,
    material_names: Vec<String>,
    background: DVec3,
    options: RenderOptions,
    top_level: Vec<Geometry>,
    prototypes: Vec<Prototype>,
    instances: Vec<Instance>,
}

impl Default for SceneBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl SceneBuilder {
    /// The defaults of a scene file: camera at (0, 0, 5) looking at the
    /// origin, 640x480, 1 spp, black background, no lights, the material
    /// `default` ([`MaterialId`] 0).
    pub fn new() -> Self {
        Self {
            camera: Camera::default(),
            lights: Vec::new(),
            materials: vec![Material::default()],
            material_names: vec!["default".into()],
            background: DVec3::ZERO,
            options: RenderOptions::default(),
            top_level: Vec::new(),
            prototypes: Vec::new(),
            instances: Vec::new(),
        }
    }

    /// The material every shape gets unless told otherwise.
    pub const DEFAULT_MATERIAL: MaterialId = MaterialId(0);

    /// A pinhole camera at `position` looking at `look_at`, +y up.
    pub fn camera(&mut self, position: DVec3, look_at: DVec3) -> &mut Self {
        self.camera.position = position;
        self.camera.look_at = look_at;
        self
    }

    /// The whole camera (up vector, field of view and its axis).
    pub fn camera_with(&mut self, camera: Camera) -> &mut Self {
        self.camera = camera;
        self
    }

    /// Vertical field of view in degrees.
    pub fn fov(&mut self, degrees: f64) -> &mut Self {
        self.camera.fov = degrees;
        self
    }

    /// Image size in pixels.
    pub fn size(&mut self, width: u32, height: u32) -> &mut Self {
        self.options.width = width;
        self.options.height = height;
        self
    }

    /// Samples per pixel.
    pub fn spp(&mut self, spp: u32) -> &mut Self {
        self.options.spp = spp;
        self
    }

    /// Linear RGB where a ray hits nothing.
    pub fn background(&mut self, color: DVec3) -> &mut Self {
        self.background = color;
        self
    }

    /// A point light of intensity `color`, falling off with 1/r².
    pub fn point_light(&mut self, position: DVec3, color: DVec3) -> &mut Self {
        self.lights.push(Light::Point {
            position,
            color,
            falloff: true,
        });
        self
    }

    /// Light travelling along `direction`.
    pub fn directional_light(&mut self, direction: DVec3, color: DVec3) -> &mut Self {
        self.lights.push(Light::Directional { direction, color });
        self
    }

    /// Adds a material under `name`.
    pub fn material(&mut self, name: &str, material: Material) -> MaterialId {
        self.materials.push(material);
        self.material_names.push(name.into());
        MaterialId(self.materials.len() as u32 - 1)
    }

    /// A shape placed once as it is.
    pub fn shape(&mut self, shape: impl Shape + 'static, material: MaterialId) -> &mut Self {
        self.top_level.push(geometry(Arc::new(shape), material));
        self
    }

    /// A shape already shared (the same `Arc` may be in several objects).
    pub fn shared_shape(&mut self, shape: Arc<dyn Shape>, material: MaterialId) -> &mut Self {
        self.top_level.push(geometry(shape, material));
        self
    }

    /// An object of shapes, placed by [`SceneBuilder::instance`] (not by
    /// itself).
    pub fn object<S: Shape + 'static>(
        &mut self,
        name: &str,
        shapes: impl IntoIterator<Item = (S, MaterialId)>,
    ) -> ObjectId {
        self.prototypes.push(Prototype {
            name: name.into(),
            geometries: shapes
                .into_iter()
                .map(|(s, m)| geometry(Arc::new(s), m))
                .collect(),
        });
        ObjectId(self.prototypes.len() as u32 - 1)
    }

    /// Places `object` by `transform` (object to world).
    pub fn instance(&mut self, object: ObjectId, transform: Transform) -> &mut Self {
        self.instances.push(Instance {
            prototype: object.0,
            transform,
            material: None,
        });
        self
    }

    /// The scene. Its `path` is empty: nothing was read.
    pub fn build(self) -> Scene {
        let mut prototypes = self.prototypes;
        let mut instances = self.instances;
        if !self.top_level.is_empty() {
            prototypes.push(Prototype {
                name: "scene".into(),
                geometries: self.top_level,
            });
            instances.push(Instance {
                prototype: prototypes.len() as u32 - 1,
                transform: Transform::IDENTITY,
                material: None,
            });
        }
        Scene {
            path: PathBuf::new(),
            camera: self.camera,
            lights: self.lights,
            materials: self.materials,
            material_names: self.material_names,
            background: self.background,
            options: self.options,
            world: Arc::new(World {
                prototypes,
                instances: instances.into(),
            }),
        }
    }
}

fn geometry(shape: Arc<dyn Shape>, material: MaterialId) -> Geometry {
    Geometry {
        kind: GeometryKind::Shape(shape),
        material: material.0,
    }
}
