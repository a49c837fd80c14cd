//! rootray: a ray tracer for modelling beyond polygons.
//!
//! Layout (one concept per module):
//! - [`math`]: rays, boxes, transforms, floating-point error bounds.
//! - [`shapes`]: the [`shapes::Shape`] interface and the primitives.
//! - [`accel`]: the Embree and obvhs backends behind [`accel::Accel`].
//! - [`scene`]: the scene format, mesh importers and the loaded [`scene::Scene`].
//! - [`render`]: camera, shading, AOVs, film, the parallel driver.
//! - [`cli`]: the thin command-line layer over the library.

// Module docs are written for the library's developers too, and link the
// private items they explain (`cargo doc --document-private-items`).
#![allow(rustdoc::private_intra_doc_links)]

pub mod accel;
pub mod blob;
pub mod cli;
pub mod csg;
pub mod implicit;
pub mod math;
pub mod poly;
pub mod render;
pub mod scene;
pub mod shapes;
