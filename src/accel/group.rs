//! A group placed as one primitive: the alternative to flattening nested
//! instances. The group's own placements live in an inner [`World`] with its
//! own BVH, held once however often the group is placed; a ray reaching the
//! group is forwarded into that BVH in the group's space (the lecture's ray
//! transformation, one level down). This keeps memory at one copy of each
//! definition for arbitrarily deep nesting, where flattening stores one
//! instance record per leaf placement; `benches/instancing.rs` measures both.

use std::sync::Arc;

use crate::accel::bvh::BvhAccel;
use crate::accel::Accel;
use crate::math::{Aabb, Ray};
use crate::shapes::{Shape, SurfaceHit};
use crate::world::World;

pub struct Group {
    world: Arc<World>,
    accel: BvhAccel,
    bounds: Aabb,
}

impl std::fmt::Debug for Group {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Group")
            .field("instances", &self.world.instances.len())
            .field("bounds", &self.bounds)
            .finish()
    }
}

impl Group {
    pub fn new(world: Arc<World>) -> Self {
        let bounds = world.bounds();
        let accel = BvhAccel::build(world.clone());
        Self {
            world,
            accel,
            bounds,
        }
    }
}

impl Shape for Group {
    fn kind(&self) -> &'static str {
        "group"
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let hit = self.accel.intersect(ray, t_min, t_max)?;
        // From the inner instance's object space into group space; the part
        // carries the inner material.
        let xf = self.world.instances.transform(hit.prim.instance as usize);
        let mut s = hit.surface.to_outer_space(&xf, ray);
        s.part = self.world.material_of(&hit);
        Some(s)
    }

    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.accel.occluded(ray, t_min, t_max)
    }

    fn part_count(&self) -> u32 {
        u32::MAX
    }

    fn part_material(&self, part: u32) -> Option<u32> {
        Some(part)
    }

    fn triangle_counts(&self) -> (usize, usize) {
        self.world.triangle_count()
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.world.instances.memory_bytes()
    }
}
