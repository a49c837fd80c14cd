//! A shape under an affine transform, optionally with its own material: the
//! lecture's instancing by ray transformation, for places where a transform must
//! live inside one primitive (CSG operands). The ray goes into object space
//! by the inverse (t is unchanged because the direction is not renormalised),
//! normals come back by the inverse transpose.

use std::sync::Arc;

use crate::math::{Aabb, DVec3, Ray, Transform};
use crate::shapes::{Crossing, GroupRay, NotSolid, Shape, SurfaceHit, GROUP_MAX};

#[derive(Debug)]
pub struct Placed {
    shape: Arc<dyn Shape>,
    transform: Transform,
    material: Option<u32>,
    bounds: Aabb,
}

impl Placed {
    pub fn new(shape: Arc<dyn Shape>, transform: Transform, material: Option<u32>) -> Self {
        let bounds = shape.bounds().transformed(&transform);
        Self {
            shape,
            transform,
            material,
            bounds,
        }
    }

    /// Up to [`GROUP_MAX`] rays of a group in object space (the rest of
    /// the array idle).
    fn local_group(&self, rays: &[GroupRay]) -> [GroupRay; GROUP_MAX] {
        let mut local = [GroupRay::IDLE; GROUP_MAX];
        for (l, r) in local.iter_mut().zip(rays) {
            *l = GroupRay {
                ray: self.transform.ray_to_object(&r.ray),
                ..*r
            };
        }
        local
    }
}

impl Shape for Placed {
    fn kind(&self) -> &'static str {
        self.shape.kind()
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let local = self.transform.ray_to_object(ray);
        self.shape
            .intersect(&local, t_min, t_max)
            .map(|h| h.to_outer_space(&self.transform, ray))
    }

    fn intersect_before(&self, ray: &Ray, t_min: f64, t_max: f64, keep: f64) -> Option<SurfaceHit> {
        let local = self.transform.ray_to_object(ray);
        self.shape
            .intersect_before(&local, t_min, t_max, keep)
            .map(|h| h.to_outer_space(&self.transform, ray))
    }

    fn intersect_group(&self, rays: &[GroupRay], out: &mut [Option<SurfaceHit>]) {
        for (rays, out) in rays.chunks(GROUP_MAX).zip(out.chunks_mut(GROUP_MAX)) {
            let local = self.local_group(rays);
            self.shape.intersect_group(&local[..rays.len()], out);
            for (hit, r) in out.iter_mut().zip(rays) {
                *hit = hit.map(|h| h.to_outer_space(&self.transform, &r.ray));
            }
        }
    }

    fn occluded_group(&self, rays: &[GroupRay], out: &mut [bool]) {
        for (rays, out) in rays.chunks(GROUP_MAX).zip(out.chunks_mut(GROUP_MAX)) {
            let local = self.local_group(rays);
            self.shape.occluded_group(&local[..rays.len()], out);
        }
    }

    fn traces_groups(&self) -> bool {
        self.shape.traces_groups()
    }

    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.shape
            .occluded(&self.transform.ray_to_object(ray), t_min, t_max)
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        let start = out.len();
        self.shape
            .crossings(&self.transform.ray_to_object(ray), t_min, t_max, out)?;
        for c in &mut out[start..] {
            c.hit = c.hit.to_outer_space(&self.transform, ray);
        }
        Ok(())
    }

    fn contains(&self, p: DVec3) -> Option<bool> {
        self.shape.contains(self.transform.inv.transform_point3(p))
    }

    fn uv(&self, p: DVec3) -> Option<[f64; 2]> {
        self.shape.uv(self.transform.inv.transform_point3(p))
    }

    fn part_count(&self) -> u32 {
        self.shape.part_count()
    }

    fn part_material(&self, part: u32) -> Option<u32> {
        self.shape.part_material(part).or(self.material)
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.shape.memory_bytes()
    }

    fn depth(&self) -> u32 {
        self.shape.depth() + 1
    }
}
