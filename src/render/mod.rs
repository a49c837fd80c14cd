//! The renderer: camera, lights, materials, Whitted-style shading with hard
//! shadows and mirror reflection, AOVs, film and the tiled parallel driver.

pub mod camera;
pub mod light;
pub mod material;
