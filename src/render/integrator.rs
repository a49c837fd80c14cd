//! Whitted-style shading: Lambert + Blinn-Phong from point and directional
//! lights with hard shadows (occlusion queries), optional mirror reflection
//! up to a depth limit, background color on a miss. Secondary rays leave the
//! world-space [`Interaction`] by its [`Interaction::spawn_ray`].

use crate::accel::Accel;
use crate::math::{DVec3, Ray};
use crate::scene::{Light, Scene};
use crate::world::Interaction;

pub struct Integrator<'a> {
    pub scene: &'a Scene,
    pub accel: &'a dyn Accel,
}

/// Rays traced by one call, for the closing statistics line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCount {
    pub primary: u64,
    pub shadow: u64,
    pub reflection: u64,
}

impl RayCount {
    pub fn total(&self) -> u64 {
        self.primary + self.shadow + self.reflection
    }

    pub fn add(&mut self, o: &RayCount) {
        self.primary += o.primary;
        self.shadow += o.shadow;
        self.reflection += o.reflection;
    }
}

impl Integrator<'_> {
    /// Radiance along a primary ray.
    pub fn li(&self, ray: &Ray, count: &mut RayCount) -> DVec3 {
        count.primary += 1;
        self.trace(ray, 0, count)
    }

    fn trace(&self, ray: &Ray, depth: u32, count: &mut RayCount) -> DVec3 {
        let Some(hit) = self.accel.intersect(ray, 0.0, f64::INFINITY) else {
            return self.scene.background;
        };
        let sp: Interaction = self.scene.world.interaction(ray, &hit);
        let mat = &self.scene.materials[self.scene.world.material_of(&hit) as usize];
        let view = -ray.dir.normalize();
        let mut color = mat.ambient * mat.color;
        for light in &self.scene.lights {
            let (to_light, dist, radiance) = match light {
                Light::Point {
                    position,
                    color,
                    falloff,
                } => {
                    let d = *position - sp.p;
                    let dist = d.length();
                    let k = if *falloff {
                        1.0 / (dist * dist).max(1e-300)
                    } else {
                        1.0
                    };
                    (d / dist, dist, *color * k)
                }
                Light::Directional { direction, color } => {
                    (-direction.normalize(), f64::INFINITY, *color)
                }
            };
            let cos = sp.ns.dot(to_light);
            if cos <= 0.0 || sp.n.dot(to_light) <= 0.0 {
                continue;
            }
            let shadow = sp.spawn_ray(to_light);
            count.shadow += 1;
            // The light itself is no geometry: everything short of it occludes.
            if self.accel.occluded(&shadow, 0.0, dist) {
                continue;
            }
            let diffuse = mat.diffuse * cos * mat.color;
            // A lobe of no weight is exactly 0 (its cosine power is finite).
            let spec = if mat.specular > 0.0 {
                let half = (to_light + view).normalize_or_zero();
                mat.specular * highlight(sp.ns.dot(half).max(0.0), mat.shininess)
            } else {
                0.0
            };
            color += radiance * (diffuse + DVec3::splat(spec));
        }
        if mat.reflect > 0.0 && depth < self.scene.options.max_depth {
            let d = ray.dir.normalize();
            let r = d - 2.0 * d.dot(sp.ns) * sp.ns;
            let r = if r.dot(sp.n) <= 0.0 {
                d - 2.0 * d.dot(sp.n) * sp.n
            } else {
                r
            };
            let refl = sp.spawn_ray(r);
            count.reflection += 1;
            color = (1.0 - mat.reflect) * color + mat.reflect * self.trace(&refl, depth + 1, count);
        }
        color
    }
}

/// The Blinn-Phong lobe `c^e` for `c` in `[0, 1]`. An integer exponent up to
/// 2^16 (nearly every scene's) is taken by binary powering: at most
/// `2 log2(e) <= 32` roundings, a relative error below `32 u ≈ 3.6e-15`,
/// where libm's `pow` is within an ulp but costs several times more; other
/// exponents go to `pow`.
#[inline]
fn highlight(c: f64, e: f64) -> f64 {
    if e.fract() == 0.0 && (0.0..=65536.0).contains(&e) {
        let mut n = e as u32;
        let (mut base, mut acc) = (c, 1.0);
        while n > 0 {
            if n & 1 == 1 {
                acc *= base;
            }
            base *= base;
            n >>= 1;
        }
        acc
    } else {
        c.powf(e)
    }
}
