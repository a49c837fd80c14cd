//! Lambert + Blinn-Phong material with optional mirror reflection, an
//! optional pigment (a colour that varies over the surface) and an optional
//! dielectric interior (glass, water).

use std::sync::Arc;

use crate::math::DVec3;
use crate::scene::pigment::Pigment;

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Linear RGB albedo (where no pigment is given).
    pub color: DVec3,
    pub ambient: f64,
    pub diffuse: f64,
    pub specular: f64,
    pub shininess: f64,
    /// Mirror reflectance in [0, 1].
    pub reflect: f64,
    /// The albedo as a function of the point, replacing `color`; `None`
    /// keeps shading free of any pigment work.
    pub pigment: Option<Arc<Pigment>>,
    /// Refracting interior: Fresnel-weighted reflection and refraction
    /// replace `reflect`.
    pub dielectric: Option<Dielectric>,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            color: DVec3::splat(0.8),
            ambient: 0.1,
            diffuse: 0.9,
            specular: 0.0,
            shininess: 32.0,
            reflect: 0.0,
            pigment: None,
            dielectric: None,
        }
    }
}

/// A homogeneous dielectric medium bounded by the surface of a solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dielectric {
    /// Index of refraction of the inside relative to the outside.
    pub ior: f64,
    /// Beer–Lambert absorption coefficient per unit length, per channel:
    /// light crossing a distance `d` inside keeps `exp(-sigma d)`.
    pub sigma: DVec3,
}

impl Dielectric {
    /// The transmittance after a distance `d` inside the medium.
    #[inline]
    pub fn transmittance(&self, d: f64) -> DVec3 {
        if self.sigma == DVec3::ZERO {
            DVec3::ONE
        } else {
            (-self.sigma * d).exp()
        }
    }
}

/// Exact unpolarised Fresnel reflectance of a smooth dielectric boundary
/// (pbrt-v4 `FrDielectric`): `cos_i` is the cosine between the incident
/// direction (pointing away from the surface) and the normal, `eta` the
/// relative index `n_t / n_i` of the side the normal points away from. A
/// negative `cos_i` means the ray arrives from the other side, so the
/// relative index is inverted. Returns 1 under total internal reflection.
pub fn fresnel_dielectric(cos_i: f64, eta: f64) -> f64 {
    let mut cos_i = cos_i.clamp(-1.0, 1.0);
    let mut eta = eta;
    if cos_i < 0.0 {
        eta = 1.0 / eta;
        cos_i = -cos_i;
    }
    let sin2_i = 1.0 - cos_i * cos_i;
    let sin2_t = sin2_i / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).max(0.0).sqrt();
    let r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    (r_parl * r_parl + r_perp * r_perp) / 2.0
}

/// The direction refracted from `wi` (unit, pointing away from the
/// surface, on the side of the unit normal `n`) into a medium of relative
/// index `eta` (pbrt-v4 `Refract`); `None` under total internal reflection.
pub fn refract(wi: DVec3, n: DVec3, eta: f64) -> Option<DVec3> {
    let cos_i = n.dot(wi);
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = sin2_i / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some(-wi / eta + (cos_i / eta - cos_t) * n)
}
