//! Fractal terrain (Carpenter's midpoint displacement, fBm noise, or a DEM
//! read from a 16-bit PNG) as a regular heightfield, traced directly by a
//! descent of its min/max mipmap (Tevs, Ihrke & Seidel 2008) or handed to the
//! backends as a triangle mesh. Both ways see the same triangles: a cell's
//! two triangles are built by [`HeightGrid::cell_triangles`] for the tracer
//! and for [`HeightGrid::to_mesh`], from the same f32 vertices.
//!
//! Generation is a pure function of its parameters and uses only integer
//! hashing and IEEE basic operations (no `powf`, no library RNG), so a seed
//! gives the same heights on every machine.

pub mod dem;
pub mod diamond_square;
pub mod error;
pub mod gain;
pub mod grid;
pub mod hash;
pub mod mipmap;
pub mod noise;
pub mod shape;
pub mod source;

pub use error::TerrainError;
pub use grid::HeightGrid;
pub use mipmap::MinMaxMipmap;
pub use shape::Terrain;
pub use source::HeightSource;

/// Largest number of cells along a side: 8193² f32 heights are 256 MiB.
pub const MAX_RESOLUTION: u32 = 8192;
