//! The renderer: Whitted-style shading with hard shadows and mirror
//! reflection, AOVs (and their raw numbers, [`gbuffer`]), film and the tiled
//! parallel driver. What it renders
//! (camera, lights, materials, geometry) is the scene model, [`crate::scene`].

pub mod aov;
pub mod compare;
pub mod cost;
pub mod driver;
pub mod exr;
pub mod film;
pub mod format;
pub mod gbuffer;
pub mod integrator;
pub mod layers;
pub mod light_sample;
pub mod merge;
pub mod metadata;
pub mod output;
pub mod png;
pub mod sampler;
pub mod tiles;

pub use driver::{render, render_with_progress, RenderRequest, RenderStats};
