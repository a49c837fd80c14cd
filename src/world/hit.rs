//! A hit in the world: which primitive, and its object-space surface hit.

use crate::shapes::SurfaceHit;

/// The address of a primitive: an instance, one of its prototype's
/// geometries, and a primitive of that geometry (a triangle; 0 for shapes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PrimRef {
    pub instance: u32,
    pub geometry: u32,
    pub prim: u32,
}

/// A hit in the world: the primitive and its object-space surface hit
/// (the ray parameter `t` is the same in both spaces).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub prim: PrimRef,
    pub surface: SurfaceHit,
}

impl Hit {
    pub fn t(&self) -> f64 {
        self.surface.t
    }

    /// Whether this hit wins over `other` as the closest hit: the smaller
    /// `t`, and at equal `t` (a shared triangle edge, coincident surfaces)
    /// the smaller address, so the winner does not depend on the order in
    /// which a backend happens to visit the two. Both backends decide with
    /// this one rule.
    #[inline]
    pub fn precedes(&self, other: &Hit) -> bool {
        self.t() < other.t() || (self.t() == other.t() && self.prim < other.prim)
    }

    /// [`Hit::precedes`] against the best hit so far, if any.
    #[inline]
    pub fn improves(&self, best: &Option<Hit>) -> bool {
        best.as_ref().is_none_or(|b| self.precedes(b))
    }
}
