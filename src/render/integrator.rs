//! Whitted-style shading: Lambert + Blinn-Phong from point and directional
//! lights with hard shadows (occlusion queries), optional mirror reflection
//! up to a depth limit, background color on a miss.
//!
//! Secondary rays leave from the hit point pushed off the surface by the hit's
//! own error bound (plus the f32 rounding every ray origin undergoes), then
//! rounded away from the surface (pbrt-v4 `OffsetRayOrigin`), so they neither
//! re-hit their own surface nor start behind it.

use crate::accel::Accel;
use crate::math::float::{next_down_f32, next_up_f32};
use crate::math::{DVec3, Ray};
use crate::render::light::Light;
use crate::scene::world::Hit;
use crate::scene::Scene;

/// A primary or secondary hit prepared for shading, in world space.
#[derive(Clone, Copy, Debug)]
pub struct ShadingPoint {
    pub p: DVec3,
    /// Unit geometric normal facing the incoming ray.
    pub n: DVec3,
    /// Unit shading normal on the same side.
    pub ns: DVec3,
    /// Bound on the absolute error of `p`.
    pub error: f64,
}

impl ShadingPoint {
    pub fn new(scene: &Scene, ray: &Ray, hit: &Hit) -> Self {
        let xf = &scene.world.instances[hit.prim.instance as usize].transform;
        let s = &hit.surface;
        let mut n = xf.normal(s.normal).normalize_or_zero();
        let mut ns = xf.normal(s.shading_normal).normalize_or_zero();
        if n.dot(ray.dir) > 0.0 {
            n = -n;
        }
        if ns.dot(n) < 0.0 {
            ns = -ns;
        }
        let p = ray.at(s.t);
        // Object-space error grows by at most the matrix's max row sum.
        let m = xf.m.matrix3;
        let norm = (m.row(0).abs().element_sum())
            .max(m.row(1).abs().element_sum())
            .max(m.row(2).abs().element_sum());
        let error = s.error * norm + crate::math::float::gamma(3) * p.abs().max_element();
        Self { p, n, ns, error }
    }

    /// Origin for a ray leaving toward the side of `dir`.
    pub fn spawn_origin(&self, dir: DVec3) -> DVec3 {
        let n = if self.n.dot(dir) < 0.0 {
            -self.n
        } else {
            self.n
        };
        // Error of p, plus half an f32 ulp of each coordinate (the rounding
        // the origin is about to undergo), along the normal.
        let ulp = self.p.abs().max_element() * f32::EPSILON as f64;
        let d = (self.error + ulp) * 3f64.sqrt();
        let o = self.p + d * n;
        let away = |v: f64, ni: f64| -> f64 {
            if ni > 0.0 {
                next_up_f32(v) as f64
            } else if ni < 0.0 {
                next_down_f32(v) as f64
            } else {
                v as f32 as f64
            }
        };
        DVec3::new(away(o.x, n.x), away(o.y, n.y), away(o.z, n.z))
    }
}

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
        let sp = ShadingPoint::new(self.scene, ray, &hit);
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
            let origin = sp.spawn_origin(to_light);
            let shadow = Ray::new(origin, to_light).rounded_to_f32();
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
            let refl = Ray::new(sp.spawn_origin(r), r).rounded_to_f32();
            count.reflection += 1;
            color = (1.0 - mat.reflect) * color + mat.reflect * self.trace(&refl, depth + 1, count);
        }
        color
    }
}
