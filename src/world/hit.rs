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

/// The closest hit of one query, chosen by one rule whatever order a backend
/// offers its candidates in.
///
/// Two hits whose `t` agree within their error bounds cannot be told apart
/// by position (coincident surfaces, a shared triangle edge). Each hit `h`
/// vouches that nothing beyond `t_h + 2 e_h` is in front of it (`e_h` the
/// error bound of `t_h`); the window ends at the smallest such bound `B`, and
/// of the hits with `t <= B` the one with the smallest address wins, so a
/// region of coincident surfaces shows one surface, not noise. The nearest
/// hit is always inside. `B` is a function of the set of hits, and it only
/// shrinks as hits arrive, so culling at the current `B` never drops a hit
/// that could still win: both backends, in any traversal order, give the
/// same winner.
///
/// Backends ask each primitive for its nearest hit up to `t_max` of the
/// query, never up to the current cull bound: a shape's root can depend in
/// its last bits on the interval it is sought in (a conditioned segment, a
/// span list), and the cull bound depends on what a backend met first.
#[derive(Clone, Debug)]
pub struct ClosestHit {
    t_max: f64,
    bound: f64,
    /// The hits with `t <= bound`.
    kept: smallvec::SmallVec<[Hit; 4]>,
}

impl ClosestHit {
    pub fn new(t_max: f64) -> Self {
        Self {
            t_max,
            bound: t_max,
            kept: smallvec::SmallVec::new(),
        }
    }

    /// Hits beyond this `t` cannot change the result: traversal may cull
    /// the boxes beyond it.
    #[inline]
    pub fn cull_bound(&self) -> f64 {
        self.bound
    }

    /// The query's own end, which primitives are searched up to.
    #[inline]
    pub fn t_max(&self) -> f64 {
        self.t_max
    }

    /// Offers a candidate found for a ray whose direction has length
    /// `dir_len` in the space of the hit's error bound (its object space);
    /// returns whether it is kept.
    pub fn offer(&mut self, hit: Hit, dir_len: f64) -> bool {
        // (NaN is never kept.)
        if hit.t().partial_cmp(&self.bound).is_none_or(|o| o.is_gt()) {
            return false;
        }
        // The point error bounds each component: across three, along the
        // direction.
        let t_error = hit.surface.error * 3f64.sqrt() / dir_len.max(f64::MIN_POSITIVE);
        let vouched = hit.t() + 2.0 * t_error;
        if vouched < self.bound {
            self.bound = vouched;
            let bound = self.bound;
            self.kept.retain(|h| h.t() <= bound);
        }
        self.kept.push(hit);
        true
    }

    pub fn is_empty(&self) -> bool {
        self.kept.is_empty()
    }

    /// The winner: the smallest address inside the window.
    pub fn finish(&self) -> Option<Hit> {
        self.kept.iter().copied().min_by_key(|h| h.prim)
    }
}
