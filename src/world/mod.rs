//! The geometry of a loaded scene, in the form both backends build from:
//! prototypes (objects defined once: meshes and shapes, each with a material)
//! placed by instances (a prototype and an object-to-world transform).
//!
//! A primitive is addressed by (instance, geometry, prim) ([`PrimRef`]).
//! [`World::intersect_primitive`] is the one intersection routine that both
//! backends call, so they cannot disagree about what a primitive is: it takes
//! the world ray into the instance's object space, and
//! [`World::interaction`] takes the hit back to world space
//! ([`Interaction`]), so both directions of the transform live here.

mod hit;
mod instances;
mod interaction;

use std::sync::Arc;

use crate::math::{Aabb, Ray};
use crate::shapes::mesh::TriangleMesh;
use crate::shapes::{Shape, SurfaceHit};

pub use hit::{ClosestHit, Hit, PrimRef};
pub use instances::{Affine32, Instance, InstanceRun, Instances, Placement, Slot};
pub use interaction::Interaction;

#[derive(Clone, Debug)]
pub enum GeometryKind {
    Mesh(Arc<TriangleMesh>),
    Shape(Arc<dyn Shape>),
}

#[derive(Clone, Debug)]
pub struct Geometry {
    pub kind: GeometryKind,
    pub material: u32,
}

impl Geometry {
    pub fn prim_count(&self) -> usize {
        match &self.kind {
            GeometryKind::Mesh(m) => m.triangle_count(),
            GeometryKind::Shape(_) => 1,
        }
    }

    pub fn prim_bounds(&self, prim: usize) -> Aabb {
        match &self.kind {
            GeometryKind::Mesh(m) => m.triangle_bounds(prim),
            GeometryKind::Shape(s) => s.bounds(),
        }
    }

    pub fn bounds(&self) -> Aabb {
        match &self.kind {
            GeometryKind::Mesh(m) => m.bounds(),
            GeometryKind::Shape(s) => s.bounds(),
        }
    }

    /// Object-space intersection of one primitive.
    #[inline]
    pub fn intersect(&self, prim: usize, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        match &self.kind {
            GeometryKind::Mesh(m) => m.intersect_triangle(prim, ray, t_min, t_max),
            GeometryKind::Shape(s) => s.intersect(ray, t_min, t_max),
        }
    }

    /// [`Shape::intersect_before`] of one primitive (triangles are cheap
    /// to finish, so they are tested whole).
    #[inline]
    pub fn intersect_before(
        &self,
        prim: usize,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        keep: f64,
    ) -> Option<SurfaceHit> {
        match &self.kind {
            GeometryKind::Mesh(m) => m
                .intersect_triangle(prim, ray, t_min, t_max)
                .filter(|h| h.t <= keep),
            GeometryKind::Shape(s) => s.intersect_before(ray, t_min, t_max, keep),
        }
    }

    #[inline]
    pub fn occluded(&self, prim: usize, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        match &self.kind {
            GeometryKind::Mesh(m) => m.intersect_triangle(prim, ray, t_min, t_max).is_some(),
            GeometryKind::Shape(s) => s.occluded(ray, t_min, t_max),
        }
    }
}

/// An object defined once.
#[derive(Clone, Debug, Default)]
pub struct Prototype {
    pub name: String,
    pub geometries: Vec<Geometry>,
}

impl Prototype {
    pub fn bounds(&self) -> Aabb {
        self.geometries
            .iter()
            .fold(Aabb::EMPTY, |b, g| b.union(g.bounds()))
    }
}

#[derive(Clone, Debug, Default)]
pub struct World {
    pub prototypes: Vec<Prototype>,
    pub instances: Instances,
}

impl World {
    /// The world box of one instance. It computes its prototype's box (for
    /// a mesh, from all its vertices): for many instances use
    /// [`World::instance_bounds_all`].
    pub fn instance_bounds(&self, instance: usize) -> Aabb {
        let p = self.instances.get(instance);
        self.prototypes[p.prototype as usize]
            .bounds()
            .transformed(&p.transform)
    }

    /// Each prototype's box, computed once.
    pub fn prototype_bounds(&self) -> Vec<Aabb> {
        self.prototypes.iter().map(Prototype::bounds).collect()
    }

    /// The world box of every instance, each prototype's box computed once:
    /// time in prototype size plus instances, not their product.
    pub fn instance_bounds_all(&self) -> Vec<Aabb> {
        let proto = self.prototype_bounds();
        self.instances.world_boxes(&proto).collect()
    }

    pub fn bounds(&self) -> Aabb {
        let proto = self.prototype_bounds();
        self.instances
            .world_boxes(&proto)
            .fold(Aabb::EMPTY, Aabb::union)
    }

    pub fn geometry(&self, prim: PrimRef) -> &Geometry {
        let proto = self.instances.prototype(prim.instance as usize) as usize;
        &self.prototypes[proto].geometries[prim.geometry as usize]
    }

    /// The material of a hit: the instance's override, else the hit part's
    /// own (CSG leaves), else the geometry's.
    pub fn material_of(&self, hit: &Hit) -> u32 {
        let geometry = self.geometry(hit.prim);
        self.instances
            .material(hit.prim.instance as usize)
            .or_else(|| match &geometry.kind {
                GeometryKind::Shape(s) => s.part_material(hit.surface.part),
                GeometryKind::Mesh(_) => None,
            })
            .unwrap_or(geometry.material)
    }

    /// The world ray in the instance's object space, in f64 (never Embree's
    /// f32 transform, so both backends see the same object-space ray).
    #[inline]
    pub fn object_ray(&self, instance: u32, ray: &Ray) -> Ray {
        self.instances.object_ray(instance as usize, ray)
    }

    /// The one primitive intersection both backends call.
    #[inline]
    pub fn intersect_primitive(
        &self,
        prim: PrimRef,
        world_ray: &Ray,
        t_min: f64,
        t_max: f64,
    ) -> Option<Hit> {
        let ray = self.object_ray(prim.instance, world_ray);
        self.geometry(prim)
            .intersect(prim.prim as usize, &ray, t_min, t_max)
            .map(|surface| Hit { prim, surface })
    }

    #[inline]
    pub fn occluded_primitive(
        &self,
        prim: PrimRef,
        world_ray: &Ray,
        t_min: f64,
        t_max: f64,
    ) -> bool {
        let ray = self.object_ray(prim.instance, world_ray);
        self.geometry(prim)
            .occluded(prim.prim as usize, &ray, t_min, t_max)
    }

    /// The world-space interaction of a hit found for the world ray `ray`.
    #[inline]
    pub fn interaction(&self, ray: &Ray, hit: &Hit) -> Interaction {
        Interaction::new(
            &self.instances.transform(hit.prim.instance as usize),
            ray,
            hit,
        )
    }

    /// `(unique, instanced)` triangles: a placed prototype's triangles count
    /// once as unique and once per placement as instanced, including those
    /// inside forwarded groups ([`Shape::triangle_counts`]).
    pub fn triangle_count(&self) -> (usize, usize) {
        let per_proto: Vec<(usize, usize)> = self
            .prototypes
            .iter()
            .map(|p| {
                p.geometries
                    .iter()
                    .map(|g| match &g.kind {
                        GeometryKind::Mesh(m) => (m.triangle_count(), m.triangle_count()),
                        GeometryKind::Shape(s) => s.triangle_counts(),
                    })
                    .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1))
            })
            .collect();
        // Unique: prototypes placed here (one defined for a group only
        // lives on inside that group's count).
        let mut placed = vec![false; self.prototypes.len()];
        for p in self.instances.prototypes() {
            placed[p as usize] = true;
        }
        let unique = per_proto
            .iter()
            .zip(&placed)
            .filter(|(_, &p)| p)
            .map(|(c, _)| c.0)
            .sum();
        let instanced = self
            .instances
            .prototypes()
            .map(|p| per_proto[p as usize].1)
            .sum();
        (unique, instanced)
    }
}
