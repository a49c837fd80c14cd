//! The two obvhs trees the BVH backend can traverse behind one interface:
//! the compressed 8-wide [`CwBvh`] (the default) and the binary [`Bvh2`] it
//! is collapsed from. Both take the same closures (the closure returns the
//! new cull bound, `INFINITY` for no hit) and index primitives through
//! `primitive_indices`, so [`crate::accel::bvh::BvhAccel`] is written once.
//!
//! The BVH2 node test does not clamp a box's entry to obvhs's `EPSILON`
//! as the CWBVH's does; the backend's origin shift (`bvh.rs`) is harmless
//! for it: boxes behind the origin are visited and the shapes' own t range
//! keeps their hits out.

use std::time::Duration;

use obvhs::bvh2::Bvh2;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray, RayHit};
use obvhs::triangle::Triangle;
use obvhs::{Boundable, BvhBuildParams};

pub trait Tree: Send + Sync + Sized {
    /// Over the boxes of `prims` (obvhs ignores `pre_split` here).
    fn build<T: Boundable>(prims: &[T], params: BvhBuildParams) -> Self;
    /// Over triangles, `pre_split` honoured.
    fn build_triangles(tris: &[Triangle], params: BvhBuildParams) -> Self;
    fn primitive_indices(&self) -> &[u32];
    /// Closest hit; `visit(ray, leaf)` returns the new cull bound.
    fn ray_traverse<F: FnMut(&Ray, usize) -> f32>(
        &self,
        ray: Ray,
        hit: &mut RayHit,
        visit: F,
    ) -> bool;
    /// Whether `visit` returned a bound below `tmax` for no leaf (any hit).
    fn ray_traverse_miss<F: FnMut(&Ray, usize) -> f32>(&self, ray: Ray, visit: F) -> bool;
    /// Bytes of the nodes and the primitive index table.
    fn bytes(&self) -> usize;
}

/// The same calls on both: obvhs gives the two trees the same method
/// names and signatures, with a builder module each.
macro_rules! tree {
    ($t:ty, $boxes:path, $tris:path) => {
        impl Tree for $t {
            fn build<T: Boundable>(prims: &[T], params: BvhBuildParams) -> Self {
                $boxes(prims, params, &mut Duration::default())
            }
            fn build_triangles(tris: &[Triangle], params: BvhBuildParams) -> Self {
                $tris(tris, params, &mut Duration::default())
            }
            fn primitive_indices(&self) -> &[u32] {
                &self.primitive_indices
            }
            #[inline]
            fn ray_traverse<F: FnMut(&Ray, usize) -> f32>(
                &self,
                ray: Ray,
                hit: &mut RayHit,
                visit: F,
            ) -> bool {
                <$t>::ray_traverse(self, ray, hit, visit)
            }
            #[inline]
            fn ray_traverse_miss<F: FnMut(&Ray, usize) -> f32>(&self, ray: Ray, visit: F) -> bool {
                <$t>::ray_traverse_miss(self, ray, visit)
            }
            fn bytes(&self) -> usize {
                std::mem::size_of_val(self.nodes.as_slice())
                    + std::mem::size_of_val(self.primitive_indices.as_slice())
            }
        }
    };
}

tree!(
    CwBvh,
    obvhs::cwbvh::builder::build_cwbvh,
    obvhs::cwbvh::builder::build_cwbvh_from_tris
);
tree!(
    Bvh2,
    obvhs::bvh2::builder::build_bvh2,
    obvhs::bvh2::builder::build_bvh2_from_tris
);
