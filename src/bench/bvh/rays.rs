//! The three ray sets of the BVH benchmark, made the way the renderer makes
//! its rays: primary rays through pixel centres, shadow rays from each
//! primary hit toward a point light (any hit, `[0, distance]`), and
//! incoherent rays, one diffuse bounce per primary hit, in a
//! cosine-distributed direction about the geometric normal from a fixed
//! seed. Every ray is rounded to f32 ([`Ray::rounded_to_f32`]), the form
//! both backends take, and the raw library traversals get the same rays.

use crate::accel::Accel;
use crate::math::hash::splitmix64;
use crate::math::{DVec3, Ray};
use crate::scene::Scene;

/// One query: a ray and its `[t_min, t_max]`.
#[derive(Clone, Copy, Debug)]
pub struct Query {
    pub ray: Ray,
    pub t_min: f64,
    pub t_max: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    Primary,
    Shadow,
    Incoherent,
}

impl Kind {
    pub const ALL: [Kind; 3] = [Kind::Primary, Kind::Shadow, Kind::Incoherent];

    pub fn name(self) -> &'static str {
        match self {
            Kind::Primary => "primary",
            Kind::Shadow => "shadow",
            Kind::Incoherent => "incoherent",
        }
    }

    /// Shadow rays ask for any hit, the others for the closest.
    pub fn any_hit(self) -> bool {
        self == Kind::Shadow
    }
}

/// The three sets, indexed by [`Kind`] in [`Kind::ALL`] order.
pub struct RaySets {
    pub sets: [Vec<Query>; 3],
}

impl RaySets {
    pub fn get(&self, kind: Kind) -> &[Query] {
        &self.sets[kind as usize]
    }
}

/// The seed of the bounce directions.
const SEED: u64 = 0x6276_685f_6265_6e63;

/// Rays of `scene` at `width` x `height` pixels; the secondary rays start at
/// the primary hits `reference` finds.
pub fn make(scene: &Scene, reference: &dyn Accel, width: u32, height: u32) -> Option<RaySets> {
    let frame = scene.camera.frame(width, height)?;
    let primary: Vec<Query> = (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| Query {
            ray: frame.ray(x as f64 + 0.5, y as f64 + 0.5),
            t_min: 0.0,
            t_max: f64::INFINITY,
        })
        .collect();
    let light = light_position(scene);
    let world = &scene.world;
    let mut shadow = Vec::new();
    let mut incoherent = Vec::new();
    for (i, q) in primary.iter().enumerate() {
        let Some(hit) = reference.intersect(&q.ray, q.t_min, q.t_max) else {
            continue;
        };
        let it = world.interaction(&q.ray, &hit);
        let to_light = light - it.p;
        let dist = to_light.length();
        if dist > 0.0 && dist.is_finite() {
            shadow.push(Query {
                ray: it.spawn_ray(to_light / dist),
                t_min: 0.0,
                t_max: dist,
            });
        }
        if it.n != DVec3::ZERO {
            incoherent.push(Query {
                ray: it.spawn_ray(cosine_direction(it.n, i as u64)),
                t_min: 0.0,
                t_max: f64::INFINITY,
            });
        }
    }
    Some(RaySets {
        sets: [primary, shadow, incoherent],
    })
}

/// The scene's first point light, or a point above the scene's bounds
/// toward the camera's side.
fn light_position(scene: &Scene) -> DVec3 {
    for l in &scene.lights {
        if let crate::scene::Light::Point { position, .. } = l {
            return *position;
        }
    }
    let b = scene.world.bounds();
    let size = b.diagonal().length();
    let toward = (scene.camera.position - b.center()).normalize_or_zero();
    b.center() + size * (DVec3::Y + 0.5 * toward)
}

/// A direction about the unit normal `n` with density cos θ / π (Malley's
/// method: a uniform point on the disk lifted to the hemisphere), from two
/// uniform numbers hashed from the ray's index.
fn cosine_direction(n: DVec3, index: u64) -> DVec3 {
    let h1 = splitmix64(SEED ^ index.wrapping_mul(2));
    let h2 = splitmix64(SEED ^ index.wrapping_mul(2).wrapping_add(1));
    let unit = |h: u64| (h >> 11) as f64 / (1u64 << 53) as f64;
    let (u1, u2) = (unit(h1), unit(h2));
    let r = u1.sqrt();
    let phi = std::f64::consts::TAU * u2;
    let (t, b) = n.any_orthonormal_pair();
    (r * phi.cos() * t + r * phi.sin() * b + (1.0 - u1).max(0.0).sqrt() * n).normalize()
}
