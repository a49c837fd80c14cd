//! obvhs on its own: a tree over the world's triangles (`pre_split` of the
//! preset honoured), traversed with obvhs's triangle test.

use glam::Vec3A;
use obvhs::ray::{Ray as BvhRay, RayHit};
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;

use crate::accel::bvh::obvhs_direction;
use crate::accel::tree::Tree;
use crate::bench::bvh::raw::{f32_range, triangles, RawTracer, WorldMesh};
use crate::bench::bvh::rays::Query;
use crate::world::PrimRef;

pub struct RawObvhs<T> {
    bvh: T,
    tris: Vec<Triangle>,
    refs: Vec<PrimRef>,
}

impl<T: Tree> RawObvhs<T> {
    pub fn build(meshes: &[WorldMesh], params: BvhBuildParams) -> Self {
        let (tris, refs) = triangles(meshes);
        let bvh = T::build_triangles(&tris, params);
        Self { bvh, tris, refs }
    }

    fn ray(q: &Query) -> BvhRay {
        let (t0, t1) = f32_range(q);
        BvhRay::new(
            Vec3A::from(q.ray.origin.as_vec3()),
            obvhs_direction(q.ray.dir),
            t0,
            t1,
        )
    }
}

impl<T: Tree> RawTracer for RawObvhs<T> {
    fn intersect(&self, q: &Query) -> Option<PrimRef> {
        let mut hit = RayHit::none();
        let idx = self.bvh.primitive_indices();
        self.bvh
            .ray_traverse(Self::ray(q), &mut hit, |r, id| {
                self.tris[idx[id] as usize].intersect(r)
            })
            .then(|| self.refs[idx[hit.primitive_id as usize] as usize])
    }

    fn occluded(&self, q: &Query) -> bool {
        let idx = self.bvh.primitive_indices();
        !self.bvh.ray_traverse_miss(Self::ray(q), |r, id| {
            self.tris[idx[id] as usize].intersect(r)
        })
    }

    fn memory_bytes(&self) -> usize {
        self.bvh.bytes() + std::mem::size_of_val(self.tris.as_slice())
    }
}
