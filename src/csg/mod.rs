//! Constructive solid geometry on ray interval lists (the lecture's method).
//!
//! Every leaf reports *all* its boundary crossings along the ray within its
//! own bounding box ([`crate::shapes::Shape::crossings`]); [`spans`] turns
//! them into sorted, disjoint inside-intervals and combines two lists with a
//! boolean operation in one merge sweep, keeping for every boundary the
//! surface hit that made it (so the hit carries the contributing leaf's normal
//! and part, flipped where it bounds a subtracted solid). A [`node::Csg`] is
//! itself a `Shape`, so trees nest to any depth and a whole tree is one user
//! geometry in Embree and one leaf in the BVH backend.

pub mod node;
pub mod spans;

pub use node::{Csg, CsgOp};

/// Deepest composite shape ([`crate::shapes::Shape::depth`]) a scene may
/// hold. A ray recurses once per level (node, spans, operand crossings:
/// about 410 bytes of stack a level, measured in a release build), and
/// operands fold left to right, so `union` of n children is n deep. The
/// render threads get a stack sized for this depth (`render::driver`),
/// and the loader refuses deeper trees where they pass it.
pub const MAX_DEPTH: u32 = 8192;
pub use spans::{Boundary, Span, Spans};
