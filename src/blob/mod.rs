//! Blobs: metaballs, soft objects and the BlobTree (the lecture's "blobby
//! modelling"). The surface is the isosurface `P(x) = τ` of
//! `P(x) = Σ a_i p(d_i(x))`: a potential function ([`kernel`]) of the
//! distance to a skeleton ([`skeleton`]: points, segments, convex polygons,
//! ellipsoids), weighted (`a_i < 0` carves), combined by the blend nodes of
//! a BlobTree ([`tree`]: sum, max, min, difference). [`field`] evaluates a
//! component and encloses it over ray segments, [`spans`] finds the
//! components a ray meets and cuts it into spans of constant active set,
//! [`shape`] solves each span (exactly with the polynomial engine where the
//! field is a polynomial in `t`, by Lipschitz-bounded isolation elsewhere)
//! and is the [`crate::shapes::Shape`]. [`animation`] keyframes parameters
//! for deformable models.

pub mod animation;
pub mod bvh;
pub mod chord;
pub mod field;
pub mod kernel;
mod lanes;
pub mod shape;
pub mod skeleton;
pub mod spans;
pub mod tree;

pub use field::Component;
pub use field::ImplicitLeaf;
pub use kernel::Kernel;
pub use shape::{Blob, March};
pub use skeleton::{Similarity, Skeleton};
pub use tree::{BlendOp, Node, Tree};
