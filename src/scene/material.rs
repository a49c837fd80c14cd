//! Lambert + Blinn-Phong material with optional mirror reflection.

use crate::math::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Linear RGB albedo.
    pub color: DVec3,
    pub ambient: f64,
    pub diffuse: f64,
    pub specular: f64,
    pub shininess: f64,
    /// Mirror reflectance in [0, 1].
    pub reflect: f64,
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
        }
    }
}
