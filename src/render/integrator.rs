//! Whitted-style shading: Lambert + Blinn-Phong from point and directional
//! lights with hard shadows (occlusion queries) and from area lights with
//! soft shadows (stratified samples, each a point light), optional mirror
//! reflection, dielectrics (Fresnel-weighted reflection and refraction,
//! Beer–Lambert absorption inside) up to a depth limit, background color on
//! a miss. Secondary rays leave the world-space [`Interaction`] by its
//! [`Interaction::spawn_ray`].
//!
//! Shadow rays treat every surface as opaque, glass included: a dielectric
//! casts a full shadow (the caustic it would focus is not traced).

use crate::accel::Accel;
use crate::math::{DVec3, Ray};
use crate::render::light_sample::{hash, stratified};
use crate::scene::light::AreaLight;
use crate::scene::material::{fresnel_dielectric, refract, Dielectric, Material};
use crate::scene::pigment::Pigment;
use crate::scene::{Light, Scene};
use crate::world::{Hit, Interaction};

/// The most primary rays [`Integrator::trace_primary`] hands the backend at
/// once (a tile row).
pub const PRIMARY_GROUP: usize = 16;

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
    pub refraction: u64,
}

impl RayCount {
    pub fn total(&self) -> u64 {
        self.primary + self.shadow + self.reflection + self.refraction
    }

    pub fn add(&mut self, o: &RayCount) {
        self.primary += o.primary;
        self.shadow += o.shadow;
        self.reflection += o.reflection;
        self.refraction += o.refraction;
    }
}

impl Integrator<'_> {
    /// Whether [`Integrator::li_seeded`] uses its seed (the scene has area
    /// lights); otherwise any seed gives the same radiance.
    pub fn uses_seed(&self) -> bool {
        self.scene
            .lights
            .iter()
            .any(|l| matches!(l, Light::Area(_)))
    }

    /// Radiance along a primary ray, sampling area lights with seed 0.
    pub fn li(&self, ray: &Ray, count: &mut RayCount) -> DVec3 {
        self.li_seeded(ray, 0, count)
    }

    /// Radiance along a primary ray; `seed` (of the pixel sample, see
    /// [`crate::render::light_sample::pixel_seed`]) places the area lights'
    /// samples.
    pub fn li_seeded(&self, ray: &Ray, seed: u64, count: &mut RayCount) -> DVec3 {
        count.primary += 1;
        self.trace(ray, 0, seed, count)
    }

    /// Radiance along up to [`PRIMARY_GROUP`] primary rays traced together
    /// ([`Accel::intersect_packet`]): `out[i]` is exactly [`Integrator::li`]
    /// of `rays[i]`; each hit is then shaded alone.
    pub fn trace_primary(&self, rays: &[Ray], out: &mut [DVec3], count: &mut RayCount) {
        assert!(rays.len() <= PRIMARY_GROUP, "one group of primary rays");
        let mut hits = [None; PRIMARY_GROUP];
        let hits = &mut hits[..rays.len()];
        self.accel.intersect_packet(rays, 0.0, f64::INFINITY, hits);
        if self.accel.traces_shadow_packets() && !self.uses_seed() {
            return self.shade_group(rays, hits, out, count);
        }
        for ((ray, hit), color) in rays.iter().zip(hits.iter()).zip(out) {
            count.primary += 1;
            *color = match hit {
                Some(hit) => self.shade(ray, hit, 0, 0, count),
                None => self.scene.background,
            };
        }
    }

    /// [`Integrator::shade`] of a group's primary hits with each light's
    /// shadow rays traced together ([`Accel::occluded_packet`]): `out[i]` is
    /// exactly what `shade` gives (the same terms added in the same order:
    /// the ambient term, then the lights in turn). Hits whose material
    /// spawns further rays are shaded alone; area lights are not handled
    /// here (the caller checks).
    // Kept out of `trace_primary`, whose small frame the other scenes run.
    #[inline(never)]
    fn shade_group(
        &self,
        rays: &[Ray],
        hits: &[Option<Hit>],
        out: &mut [DVec3],
        count: &mut RayCount,
    ) {
        struct Lit<'m> {
            sp: Interaction,
            mat: &'m Material,
            albedo: DVec3,
            view: DVec3,
        }
        let mut lit: [Option<Lit>; PRIMARY_GROUP] = [const { None }; PRIMARY_GROUP];
        for (((ray, hit), color), slot) in rays.iter().zip(hits).zip(out.iter_mut()).zip(&mut lit) {
            count.primary += 1;
            let Some(hit) = hit else {
                *color = self.scene.background;
                continue;
            };
            let (sp, mat, albedo, view) = self.surface(ray, hit);
            if mat.dielectric.is_some() || (mat.reflect > 0.0 && self.scene.options.max_depth > 0) {
                *color = self.shade(ray, hit, 0, 0, count);
                continue;
            }
            *color = mat.ambient * albedo;
            *slot = Some(Lit {
                sp,
                mat,
                albedo,
                view,
            });
        }
        let (mut shadows, mut ends) = (
            [Ray::new(DVec3::ZERO, DVec3::ZERO); PRIMARY_GROUP],
            [0.0; PRIMARY_GROUP],
        );
        let mut waiting = [(0usize, DVec3::ZERO, DVec3::ZERO, 0.0); PRIMARY_GROUP];
        let mut blocked = [false; PRIMARY_GROUP];
        for light in &self.scene.lights {
            let mut m = 0;
            for (i, l) in lit.iter().enumerate() {
                let Some(l) = l else { continue };
                let Some((to_light, dist, radiance)) = light_toward(light, l.sp.p) else {
                    unreachable!("no area lights in a shaded group");
                };
                if let Some((shadow, cos)) = shadow_ray(&l.sp, to_light) {
                    count.shadow += 1;
                    (shadows[m], ends[m], waiting[m]) =
                        (shadow, dist, (i, to_light, radiance, cos));
                    m += 1;
                }
            }
            self.accel
                .occluded_packet(&shadows[..m], 0.0, &ends[..m], &mut blocked[..m]);
            for (&(i, to_light, radiance, cos), _) in
                waiting.iter().zip(&blocked).take(m).filter(|(_, &b)| !b)
            {
                let l = lit[i].as_ref().expect("a lit hit");
                out[i] += radiance * lambert_phong(l.mat, l.albedo, l.view, &l.sp, to_light, cos);
            }
        }
    }

    fn trace(&self, ray: &Ray, depth: u32, seed: u64, count: &mut RayCount) -> DVec3 {
        let Some(hit) = self.accel.intersect(ray, 0.0, f64::INFINITY) else {
            return self.scene.background;
        };
        self.shade(ray, &hit, depth, seed, count)
    }

    /// The radiance leaving `hit` back along `ray`.
    #[inline(always)]
    fn shade(&self, ray: &Ray, hit: &Hit, depth: u32, seed: u64, count: &mut RayCount) -> DVec3 {
        let hit = *hit;
        let (sp, mat, albedo, view) = self.surface(ray, &hit);
        let mut color = mat.ambient * albedo;
        for (index, light) in self.scene.lights.iter().enumerate() {
            let Some((to_light, dist, radiance)) = light_toward(light, sp.p) else {
                if let Light::Area(area) = light {
                    let stream = hash(((depth as u64) << 32) | index as u64);
                    color += self.area(area, &sp, mat, albedo, view, seed ^ stream, count);
                }
                continue;
            };
            if let Some(c) = self.direct(&sp, mat, albedo, view, to_light, dist, radiance, count) {
                color += c;
            }
        }
        if let Some(d) = &mat.dielectric {
            return self.dielectric(d, ray, &hit, &sp, view, color, depth, seed, count);
        }
        if mat.reflect > 0.0 && depth < self.scene.options.max_depth {
            let refl = sp.spawn_ray(reflect(ray.dir.normalize(), &sp));
            count.reflection += 1;
            color = (1.0 - mat.reflect) * color
                + mat.reflect * self.trace(&refl, depth + 1, seed, count);
        }
        color
    }

    /// Lambert + Blinn-Phong from one point light seen along the unit
    /// `to_light` at distance `dist`; `None` where it is shadowed or behind
    /// the surface.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn direct(
        &self,
        sp: &Interaction,
        mat: &Material,
        albedo: DVec3,
        view: DVec3,
        to_light: DVec3,
        dist: f64,
        radiance: DVec3,
        count: &mut RayCount,
    ) -> Option<DVec3> {
        let (shadow, cos) = shadow_ray(sp, to_light)?;
        count.shadow += 1;
        // The light itself is no geometry: everything short of it occludes.
        if self.accel.occluded(&shadow, 0.0, dist) {
            return None;
        }
        Some(radiance * lambert_phong(mat, albedo, view, sp, to_light, cos))
    }

    /// The hit's world-space interaction, its material, the material's
    /// colour there and the unit direction back along the ray.
    #[inline(always)]
    fn surface(&self, ray: &Ray, hit: &Hit) -> (Interaction, &Material, DVec3, DVec3) {
        let sp: Interaction = self.scene.world.interaction(ray, hit);
        let mat = &self.scene.materials[self.scene.world.material_of(hit) as usize];
        let albedo = match &mat.pigment {
            None => mat.color,
            Some(p) => self.pigment_at(p, ray, hit),
        };
        (sp, mat, albedo, -ray.dir.normalize())
    }

    /// An area light as `samples` point lights of `1 / samples` of its
    /// intensity each, one per stratum of its surface.
    // Kept out of `trace` (as are the pigment and dielectric paths), so
    // that scenes without them run the same small `trace` frame.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn area(
        &self,
        light: &AreaLight,
        sp: &Interaction,
        mat: &Material,
        albedo: DVec3,
        view: DVec3,
        seed: u64,
        count: &mut RayCount,
    ) -> DVec3 {
        let k = light.grid();
        let n = k * k;
        let share = light.color / n as f64;
        let mut sum = DVec3::ZERO;
        for j in 0..n {
            let (a, b) = stratified(seed, 0, j, k);
            let q = light.point(sp.p, a, b);
            if q == sp.p {
                continue;
            }
            let (to_light, dist, radiance) = point_toward(sp.p, q, share, light.falloff);
            if let Some(c) = self.direct(sp, mat, albedo, view, to_light, dist, radiance, count) {
                sum += c;
            }
        }
        sum
    }

    /// The pigment's colour at the hit: at the hit point in the instance's
    /// object space, with the shape's surface coordinates on demand.
    #[inline(never)]
    fn pigment_at(&self, pigment: &Pigment, ray: &Ray, hit: &Hit) -> DVec3 {
        let world = &self.scene.world;
        let p = world.object_ray(hit.prim.instance, ray).at(hit.t());
        pigment.at(p, || match &world.geometry(hit.prim).kind {
            crate::world::GeometryKind::Shape(s) => s.uv(p),
            crate::world::GeometryKind::Mesh(m) => m.uv(hit.prim.prim as usize, p),
        })
    }

    /// The surface of a dielectric: its local shading `local`, plus the
    /// reflected and refracted rays weighted by the exact Fresnel
    /// reflectance; a ray that arrived from inside has crossed the medium
    /// and is attenuated by Beer–Lambert over its length. Which side is
    /// inside comes from the shape's outward normal ([`Interaction::front`]).
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn dielectric(
        &self,
        d: &Dielectric,
        ray: &Ray,
        hit: &Hit,
        sp: &Interaction,
        wi: DVec3,
        local: DVec3,
        depth: u32,
        seed: u64,
        count: &mut RayCount,
    ) -> DVec3 {
        let mut color = local;
        if depth < self.scene.options.max_depth {
            // Relative index of the far side over the near one.
            let eta = if sp.front { d.ior } else { 1.0 / d.ior };
            // The shading normal, unless it faces away from the viewer.
            let n = if sp.ns.dot(wi) > 0.0 { sp.ns } else { sp.n };
            let f = fresnel_dielectric(n.dot(wi), eta);
            if f > 0.0 {
                let refl = sp.spawn_ray(reflect(-wi, sp));
                count.reflection += 1;
                color += f * self.trace(&refl, depth + 1, seed, count);
            }
            if let Some(t) = refract(wi, n, eta).filter(|t| t.dot(sp.n) < 0.0) {
                let refr = sp.spawn_ray(t);
                count.refraction += 1;
                color += (1.0 - f) * self.trace(&refr, depth + 1, seed, count);
            }
        }
        if sp.front {
            color
        } else {
            color * d.transmittance(hit.t() * ray.dir.length())
        }
    }
}

/// The unit direction from `p` toward a point or directional light, its
/// distance and the radiance arriving; `None` for an area light (sampled
/// as points instead).
#[inline(always)]
fn light_toward(light: &Light, p: DVec3) -> Option<(DVec3, f64, DVec3)> {
    match light {
        Light::Point {
            position,
            color,
            falloff,
        } => Some(point_toward(p, *position, *color, *falloff)),
        Light::Directional { direction, color } => {
            Some((-direction.normalize(), f64::INFINITY, *color))
        }
        Light::Area(_) => None,
    }
}

/// The shadow ray from `sp` along the unit `to_light` and the cosine at
/// the shading normal, or `None` where the light is behind the surface.
#[inline(always)]
fn shadow_ray(sp: &Interaction, to_light: DVec3) -> Option<(Ray, f64)> {
    let cos = sp.ns.dot(to_light);
    if cos <= 0.0 || sp.n.dot(to_light) <= 0.0 {
        return None;
    }
    Some((sp.spawn_ray(to_light), cos))
}

/// Lambert + Blinn-Phong weight of an unshadowed light along `to_light`
/// (`cos` at the shading normal).
#[inline(always)]
fn lambert_phong(
    mat: &Material,
    albedo: DVec3,
    view: DVec3,
    sp: &Interaction,
    to_light: DVec3,
    cos: f64,
) -> DVec3 {
    let diffuse = mat.diffuse * cos * albedo;
    // A lobe of no weight is exactly 0 (its cosine power is finite).
    let spec = if mat.specular > 0.0 {
        let half = (to_light + view).normalize_or_zero();
        mat.specular * highlight(sp.ns.dot(half).max(0.0), mat.shininess)
    } else {
        0.0
    };
    diffuse + DVec3::splat(spec)
}

/// Unit direction, distance and radiance of a point light at `q` seen
/// from `p`.
#[inline(always)]
fn point_toward(p: DVec3, q: DVec3, color: DVec3, falloff: bool) -> (DVec3, f64, DVec3) {
    let d = q - p;
    let dist = d.length();
    let k = if falloff {
        1.0 / (dist * dist).max(1e-300)
    } else {
        1.0
    };
    (d / dist, dist, color * k)
}

/// The mirror direction of the unit `d` about the shading normal, or about
/// the geometric normal where the shading normal would send it under the
/// surface.
#[inline]
fn reflect(d: DVec3, sp: &Interaction) -> DVec3 {
    let r = d - 2.0 * d.dot(sp.ns) * sp.ns;
    if r.dot(sp.n) <= 0.0 {
        d - 2.0 * d.dot(sp.n) * sp.n
    } else {
        r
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
