//! The cost AOV: how much work the shapes along a pixel's centre ray do.
//!
//! **Unit.** One unit per primitive tested plus the steps its search counts
//! ([`crate::math::cost`]): polynomial solves and the iterative solvers'
//! steps (Laguerre iterations, Sturm sequence members and evaluations,
//! regula-falsi steps), interval enclosures and Newton steps of an implicit
//! surface, march and bisection steps of a distance-estimated fractal, nodes
//! of a recursive fractal, mipmap blocks of a terrain, blob spans and their
//! enclosures, CSG span ends merged. A sphere, plane or triangle test is the
//! primitive's one unit.
//!
//! **Which work.** Every primitive whose own f64 box the ray `[0, ∞)`
//! enters is tested over the whole ray, nothing culled. A render's
//! closest-hit query does less: it shrinks its far bound as it finds hits,
//! and which primitive comes first is the accelerator's order, exactly what
//! differs between Embree and the BVH backend (and between their build
//! settings; Embree's triangles are not even offered to the shape code
//! unless its f32 test hits). Counting the unculled candidates makes the
//! value a function of the scene and the ray alone: the same for any thread
//! count and either `--backend`. On a ray that enters a single primitive's
//! box it is the work of the render's own query plus one.
//!
//! The candidates come from a BVH of this module's own (the pure-Rust
//! backend's traversal), built only when the AOV is asked for; the f64 box
//! test decides, so the tree's leaf grouping does not matter. Shadow rays
//! are not counted: the value describes the geometry a pixel looks at, not
//! the lights.
//!
//! A ray that enters no primitive's box costs 0; one that crosses a box
//! and misses the shape costs at least 1.

use std::sync::Arc;
use std::time::{Duration, Instant};

use obvhs::bvh2::Bvh2;

use crate::accel::bvh::BvhAccel;
use crate::math::{cost, DVec3, Ray};
use crate::world::World;

/// The candidates of every ray and the shapes to test them with.
pub struct CostProbe {
    world: Arc<World>,
    bvh: BvhAccel<Bvh2>,
    build_time: Duration,
}

impl CostProbe {
    pub fn new(world: Arc<World>) -> Self {
        let start = Instant::now();
        let bvh = BvhAccel::build(world.clone());
        Self {
            world,
            bvh,
            build_time: start.elapsed(),
        }
    }

    /// The time its BVH took to build (a stage of its own: the render's
    /// time covers the tracing only).
    pub fn build_time(&self) -> Duration {
        self.build_time
    }

    /// The units of work along `ray` (see the [module docs](self)).
    pub fn ray_cost(&self, ray: &Ray) -> u64 {
        let mut total = 0u64;
        self.bvh
            .for_each_candidate(ray, 0.0, f64::INFINITY, |prim, object_ray| {
                let geometry = self.world.geometry(prim);
                let p = prim.prim as usize;
                if geometry
                    .prim_bounds(p)
                    .ray_range(object_ray, 0.0, f64::INFINITY)
                    .is_none()
                {
                    return;
                }
                let (_, work) = cost::measure(|| {
                    geometry.intersect_before(p, object_ray, 0.0, f64::INFINITY, f64::INFINITY)
                });
                total = total.saturating_add(1).saturating_add(work);
            });
        total
    }
}

/// Per-image totals of a cost AOV.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CostTotals {
    /// The sum over the pixels.
    pub total: u64,
    /// The largest pixel's: the top of the false-colour scale.
    pub max: u64,
    /// [`CostProbe::build_time`].
    pub probe_build: Duration,
}

impl CostTotals {
    /// The totals of `costs`, counted with `probe`.
    pub fn of(probe: &CostProbe, costs: impl IntoIterator<Item = u64>) -> Self {
        let (total, max) = costs
            .into_iter()
            .fold((0u64, 0u64), |(t, m), c| (t.saturating_add(c), m.max(c)));
        Self {
            total,
            max,
            probe_build: probe.build_time(),
        }
    }
}

/// The false-colour ramp of a cost: black at 0, then blue, magenta, red,
/// yellow and white at `max` (linear in the cost, so twice the colour
/// distance is twice the work).
pub fn heat_color(cost: u64, max: u64) -> DVec3 {
    const STOPS: [DVec3; 6] = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(1.0, 1.0, 1.0),
    ];
    if max == 0 || cost == 0 {
        return STOPS[0];
    }
    let s = (cost.min(max) as f64 / max as f64) * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    STOPS[i].lerp(STOPS[i + 1], s - i as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::{build, Backend};
    use crate::poly::Solver;
    use crate::scene::SceneBuilder;
    use crate::shapes::sphere::Sphere;
    use crate::shapes::torus::Torus;

    /// Rays that enter the torus's box: hit, through the hole, grazing.
    #[test]
    fn a_lone_primitive_costs_what_the_render_query_does() {
        let mut b = SceneBuilder::new();
        b.shape(
            Torus::new(1.0, 0.3, Solver::Auto),
            SceneBuilder::DEFAULT_MATERIAL,
        );
        let world = b.build().world;
        let probe = CostProbe::new(world.clone());
        let accel = build(world, Backend::Bvh).unwrap();
        let from = DVec3::new(0.3, 4.0, 2.5);
        for target in [
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 0.9, 0.25),
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.31, 0.0, 0.2),
        ] {
            let ray = Ray::new(from, target - from);
            let (_, render) = cost::measure(|| accel.intersect(&ray, 0.0, f64::INFINITY));
            // The probe adds the primitive test itself.
            assert_eq!(probe.ray_cost(&ray), render + 1, "toward {target}");
            assert!(render >= 1, "a solve is counted");
        }
        // Nothing in the way: no work.
        let away = Ray::new(from, DVec3::new(0.0, 1.0, 0.0));
        assert_eq!(probe.ray_cost(&away), 0);
    }

    #[test]
    fn every_box_on_the_ray_counts_not_only_the_nearest() {
        let mut b = SceneBuilder::new();
        for z in [0.0, -3.0, -6.0] {
            b.shape(
                Sphere::new(DVec3::new(0.0, 0.0, z), 1.0),
                SceneBuilder::DEFAULT_MATERIAL,
            );
        }
        let probe = CostProbe::new(b.build().world);
        let down = Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, -1.0));
        assert_eq!(probe.ray_cost(&down), 3);
        // Inside the boxes' corners, outside the spheres: tested, missed.
        let corner = Ray::new(DVec3::new(0.9, 0.9, 5.0), DVec3::new(0.0, 0.0, -1.0));
        assert_eq!(probe.ray_cost(&corner), 3);
    }

    #[test]
    fn heat_ramp_ends() {
        assert_eq!(heat_color(0, 10), DVec3::ZERO);
        assert_eq!(heat_color(10, 10), DVec3::ONE);
        assert_eq!(heat_color(5, 0), DVec3::ZERO);
        assert_eq!(heat_color(2, 10), DVec3::new(0.0, 0.0, 1.0));
    }

    #[test]
    fn totals() {
        let probe = CostProbe::new(SceneBuilder::new().build().world);
        let t = CostTotals::of(&probe, [0, 3, 7, 2]);
        assert_eq!((t.total, t.max), (12, 7));
        assert_eq!(t.probe_build, probe.build_time());
    }
}
