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
            let half = (to_light + view).normalize_or_zero();
            let spec = mat.specular * sp.ns.dot(half).max(0.0).powf(mat.shininess);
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
