//! The renderer: camera, lights, materials, Whitted-style shading with hard
//! shadows and mirror reflection, AOVs, film and the tiled parallel driver.

pub mod aov;
pub mod camera;
pub mod driver;
pub mod film;
pub mod integrator;
pub mod light;
pub mod material;
pub mod sampler;

pub use driver::{render, RenderRequest, RenderStats};
