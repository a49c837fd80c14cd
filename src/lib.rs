//! rootray: a ray tracer for modelling beyond polygons.
//!
//! The modules stand on floors, and a module imports only from its own floor
//! or below (`tests/layers.rs` fails on an upward `use`), so a ray can be
//! followed from the renderer down to the root finder without ever looking
//! up:
//!
//! | floor | modules | what they hold |
//! |---|---|---|
//! | 0 | [`math`] | rays, boxes, transforms, floating-point error bounds |
//! | 1 | [`poly`] | polynomials and the root finders |
//! | 2 | [`shapes`] | the [`shapes::Shape`] interface and the primitives |
//! | 3 | [`implicit`], [`csg`], [`fractal`], [`terrain`], [`world`] | implicit surfaces, CSG, recursive fractals, heightfield terrain, prototypes and instances |
//! | 4 | [`blob`], [`accel`] | metaballs and BlobTrees; the Embree and obvhs backends |
//! | 5 | [`scene`], [`generate`] | the scene model and its KDL format; scene generators (a procedural forest) |
//! | 6 | [`render`] | shading, AOVs, film, the parallel driver |
//! | 7 | [`bench`](mod@bench) | run time against error: root finders, whole renders |
//!
//! The `rootray` command (`src/main.rs`, `src/cli/`, cargo feature `cli`) is a
//! thin layer on top; the library knows nothing of it.

// Module docs are written for the library's developers too, and link the
// private items they explain (`cargo doc --document-private-items`).
#![allow(rustdoc::private_intra_doc_links)]

pub mod accel;
pub mod bench;
pub mod blob;
pub mod csg;
pub mod fractal;
pub mod generate;
pub mod implicit;
pub mod math;
pub mod poly;
pub mod render;
pub mod scene;
pub mod shapes;
pub mod terrain;
pub mod world;
