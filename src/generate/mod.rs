//! Scene generators: procedural content written out as ordinary scene files
//! and meshes, so that what they make is loaded, counted and rendered by
//! the same code as a hand-written scene (and can be read and edited).
//!
//! - [`forest`]: procedural plants instanced over a fractal terrain, up to
//!   Moana-sized instanced triangle counts.

pub mod forest;
