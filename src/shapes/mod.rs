//! The `Shape` interface: what every non-polygon primitive offers to both
//! acceleration backends (Embree user geometry, the obvhs BVH) and, later, to
//! CSG. Shapes work in their own object space; instancing transforms rays.
//!
//! Triangle meshes are not a `Shape`: they are many primitives that Embree
//! intersects natively; [`mesh::TriangleMesh`] offers the same per-triangle
//! f64 test to the BVH backend and to hit refinement.

pub mod algebraic;
pub mod convex;
pub mod cuboid;
pub mod group;
pub mod mesh;
pub mod mesh_solid;
pub mod nesting;
pub mod placed;
pub mod plane;
pub mod polygon;
pub mod quadric;
pub mod ratioquadric;
pub mod raypoly;
pub mod sphere;
pub mod tetrahedron;
pub mod torus;

use std::fmt::Debug;

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray, Transform};

pub use group::{GroupRay, GROUP_MAX};

/// A ray-surface intersection in object space.
///
/// It has no surface `(u, v)`: nothing reads one yet, and computing it
/// for every hit (an `atan2` and an `acos` for the spheres, quadrics, tori
/// and algebraic surfaces) is a large part of a quadric's intersection
/// cost. Textures or a `uv` output should compute it from the hit point
/// when a scene asks for them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceHit {
    pub t: f64,
    /// Geometric normal, not necessarily unit length, pointing outward for
    /// solids.
    pub normal: DVec3,
    /// Shading normal (interpolated for meshes, = `normal` otherwise).
    pub shading_normal: DVec3,
    /// Conservative bound on the absolute error of the hit point
    /// (per component), used to offset secondary rays without magic epsilons.
    pub error: f64,
    /// Which part of a composite shape was hit (a CSG leaf, a blob group);
    /// 0 for simple shapes. See [`Shape::part_material`].
    pub part: u32,
}

impl SurfaceHit {
    /// A hit of a simple shape (part 0) whose shading normal is its
    /// geometric normal.
    #[inline]
    pub fn new(t: f64, normal: DVec3, error: f64) -> SurfaceHit {
        SurfaceHit {
            t,
            normal,
            shading_normal: normal,
            error,
            part: 0,
        }
    }

    /// The hit in the space outside `xf` (object to outer), for the outer
    /// ray `ray` that was taken into object space by `xf`'s inverse: normals
    /// by the inverse transpose (not renormalised), and the error bound grown
    /// by the matrix's [`Transform::error_scale`] plus the rounding of the
    /// outer point `ray.at(t)` itself. `t` is the same in both spaces.
    #[inline]
    pub fn to_outer_space(mut self, xf: &Transform, ray: &Ray) -> SurfaceHit {
        self.normal = xf.normal(self.normal);
        self.shading_normal = xf.normal(self.shading_normal);
        let p = ray.at(self.t);
        self.error = self.error * xf.error_scale() + gamma(3) * p.abs().max_element();
        self
    }
}

/// One place where a ray crosses a solid's boundary (for CSG).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    pub hit: SurfaceHit,
    /// True where the ray goes from outside to inside.
    pub entering: bool,
}

/// Returned by shapes that do not bound a volume (planes, open meshes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotSolid;

/// (`Any`: a CSG node recognises CSG operands, whose spans it takes as they
/// are instead of through their crossings.)
pub trait Shape: Send + Sync + Debug + std::any::Any {
    /// A short name for `info` and error messages ("sphere", "torus", ...).
    fn kind(&self) -> &'static str;

    /// Object-space bounds. Every hit lies inside them.
    fn bounds(&self) -> Aabb;

    /// Nearest hit with `t_min <= t <= t_max`.
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit>;

    /// [`Shape::intersect`] searched up to `t_max`, with the hit built only
    /// when `t <= keep` (a backend's cull bound: a hit beyond it cannot win).
    /// The search itself must not depend on `keep`, so that every backend
    /// computes the same bits for the same surface.
    #[inline]
    fn intersect_before(&self, ray: &Ray, t_min: f64, t_max: f64, keep: f64) -> Option<SurfaceHit> {
        self.intersect(ray, t_min, t_max).filter(|h| h.t <= keep)
    }

    /// [`Shape::intersect_before`] of each ray of a group (at most
    /// [`GROUP_MAX`]), `out[i]` for `rays[i]`. Shapes whose work runs in
    /// SIMD lanes across rays override it; each answer must be the bits the
    /// ray alone gets.
    fn intersect_group(&self, rays: &[GroupRay], out: &mut [Option<SurfaceHit>]) {
        for (r, hit) in rays.iter().zip(out) {
            *hit = self.intersect_before(&r.ray, r.t_min, r.t_max, r.keep);
        }
    }

    /// [`Shape::occluded`] of each ray of a group over its `[t_min,
    /// t_max]` (`keep` unused), `out[i]` for `rays[i]`; overridden where
    /// [`Shape::intersect_group`] is.
    fn occluded_group(&self, rays: &[GroupRay], out: &mut [bool]) {
        for (r, blocked) in rays.iter().zip(out) {
            *blocked = self.occluded(&r.ray, r.t_min, r.t_max);
        }
    }

    /// Whether [`Shape::intersect_group`] and [`Shape::occluded_group`] do
    /// more than loop over their rays (callers gather a group only then).
    fn traces_groups(&self) -> bool {
        false
    }

    /// Any hit in `[t_min, t_max]` (shadow rays); shapes override it when they
    /// can stop earlier than a closest-hit search. A solid may assume that
    /// the segment starts or ends outside it, as a shadow ray's does (it
    /// leaves a surface toward a light).
    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.intersect(ray, t_min, t_max).is_some()
    }

    /// Every boundary crossing in `[t_min, t_max]`, in increasing t (CSG needs
    /// all of them). `Err(NotSolid)` for surfaces without an inside.
    fn crossings(
        &self,
        _ray: &Ray,
        _t_min: f64,
        _t_max: f64,
        _out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        Err(NotSolid)
    }

    /// Point membership; `None` for surfaces without an inside.
    fn contains(&self, _p: DVec3) -> Option<bool> {
        None
    }

    /// Surface coordinates in [0, 1]² of the object-space point `p` on
    /// the surface, for shapes with a natural parametrisation (image
    /// pigments). Computed on demand, never during intersection.
    fn uv(&self, _p: DVec3) -> Option<[f64; 2]> {
        None
    }

    /// How many parts [`SurfaceHit::part`] can name (CSG leaves).
    fn part_count(&self) -> u32 {
        1
    }

    /// The material of a part (see [`SurfaceHit::part`]), if the part has
    /// its own; otherwise the geometry's material applies.
    fn part_material(&self, _part: u32) -> Option<u32> {
        None
    }

    /// Triangles inside the shape, `(unique, instanced)`: nonzero for a
    /// shape that holds meshes (a forwarded group), for `rootray info`.
    fn triangle_counts(&self) -> (usize, usize) {
        (0, 0)
    }

    /// Heap and inline bytes, for `rootray info`.
    fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self)
    }

    /// How many composite shapes (CSG nodes, transformed shapes) nest
    /// inside this one, itself included: a ray recurses that deep, so the
    /// render threads' stack bounds it (the CSG depth limit).
    fn depth(&self) -> u32 {
        0
    }
}

/// A surface intersected in two steps (pbrt-v4's `BasicIntersect` and
/// `InteractionFromIntersection`): a root search that finds only the ray
/// parameter, and the hit (normal, error bound) built at that parameter.
/// Closest-hit and shadow rays share the one search, so they cannot
/// disagree, and a shadow ray never pays for the hit; the [`Shape`]
/// methods follow from these by the blanket implementation below.
pub trait RootSurface: Send + Sync + Debug + 'static {
    /// See [`Shape::kind`].
    const KIND: &'static str;

    /// See [`Shape::bounds`].
    fn bounds(&self) -> Aabb;

    /// The ray parameter of the nearest surface point with
    /// `t_min <= t <= t_max`.
    fn nearest_root(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64>;

    /// [`RootSurface::nearest_root`], or `None` early where no root can be
    /// at or before `keep` (the search must not otherwise depend on `keep`;
    /// see [`Shape::intersect_before`]).
    #[inline]
    fn nearest_root_before(&self, ray: &Ray, t_min: f64, t_max: f64, keep: f64) -> Option<f64> {
        self.nearest_root(ray, t_min, t_max).filter(|&t| t <= keep)
    }

    /// The hit at a root found by [`RootSurface::nearest_root`] (or among
    /// the crossings).
    fn hit_at(&self, ray: &Ray, t: f64) -> SurfaceHit;

    /// See [`Shape::crossings`]; every such surface bounds a solid.
    fn crossings(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<Crossing>);

    /// See [`Shape::contains`].
    fn contains(&self, p: DVec3) -> bool;

    /// See [`Shape::memory_bytes`].
    fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self)
    }

    /// See [`Shape::uv`].
    fn uv(&self, _p: DVec3) -> Option<[f64; 2]> {
        None
    }
}

impl<S: RootSurface> Shape for S {
    fn kind(&self) -> &'static str {
        S::KIND
    }

    fn bounds(&self) -> Aabb {
        RootSurface::bounds(self)
    }

    #[inline]
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let t = self.nearest_root(ray, t_min, t_max)?;
        Some(self.hit_at(ray, t))
    }

    #[inline]
    fn intersect_before(&self, ray: &Ray, t_min: f64, t_max: f64, keep: f64) -> Option<SurfaceHit> {
        let t = self.nearest_root_before(ray, t_min, t_max, keep)?;
        Some(self.hit_at(ray, t))
    }

    /// Any hit: the nearest root decides, without the hit's normal and
    /// error bound.
    #[inline]
    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.nearest_root(ray, t_min, t_max).is_some()
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        RootSurface::crossings(self, ray, t_min, t_max, out);
        Ok(())
    }

    fn contains(&self, p: DVec3) -> Option<bool> {
        Some(RootSurface::contains(self, p))
    }

    fn memory_bytes(&self) -> usize {
        RootSurface::memory_bytes(self)
    }

    fn uv(&self, p: DVec3) -> Option<[f64; 2]> {
        RootSurface::uv(self, p)
    }
}
