//! Scenes: the KDL text format ([`format`](mod@format), documented in
//! `docs/scene-format.md`), mesh importers ([`import`]) and the loaded form,
//! [`Scene`]: camera, lights and materials ([`camera`], [`light`], [`material`])
//! and the geometry, a [`World`] of prototypes and instances; [`overrides`]
//! replaces key values on every primitive of a kind while a scene loads.

pub mod builder;
pub mod camera;
pub mod error;
pub mod format;
pub mod import;
pub mod kdl;
pub mod light;
pub mod material;
pub mod overrides;
pub mod pigment;

use std::path::PathBuf;
use std::sync::Arc;

use crate::math::DVec3;
use crate::world::World;

pub use builder::{MaterialId, ObjectId, SceneBuilder};
pub use camera::Camera;
pub use light::Light;
pub use material::Material;

pub use error::SceneError;
pub use format::load;
pub use overrides::Overrides;

/// Render settings a scene may set and the command line may override.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    /// Mirror reflection depth limit.
    pub max_depth: u32,
    /// Frames per second of an animation: frame `n` is the scene at time
    /// `n / fps` (keyframed blob values, `render --frames`).
    pub fps: f64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            spp: 1,
            max_depth: 4,
            fps: 24.0,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Scene {
    pub path: PathBuf,
    pub camera: Camera,
    pub lights: Vec<Light>,
    pub materials: Vec<Material>,
    pub material_names: Vec<String>,
    pub background: DVec3,
    pub options: RenderOptions,
    pub world: Arc<World>,
}
