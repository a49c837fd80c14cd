//! Pigments: a material's albedo as a function of the surface point, after
//! POV-Ray's pigment patterns. Every pattern is evaluated at the hit point
//! in the object space of the instance that was hit (so a pigment moves
//! with its object), after the pigment's own transform; image maps may
//! instead use the shape's surface coordinates, computed only when asked.

use std::fmt;
use std::path::Path;

use crate::implicit::tape::Tape;
use crate::math::{DVec3, Transform};

pub struct Pigment {
    pub pattern: Pattern,
    /// Object space to pattern space (the inverse of the pigment's
    /// transform lines); `None` for the identity.
    pub to_pattern: Option<Transform>,
}

pub enum Pattern {
    /// POV-Ray `checker`: unit cubes of alternating colour.
    Checker([DVec3; 2]),
    /// POV-Ray `gradient`: `fract(p · axis)` through the colour map.
    Gradient { axis: DVec3, map: ColorMap },
    /// POV-Ray `function { ... }`: a scalar expression of x, y, z, clamped
    /// to [0, 1], through the colour map.
    Expression { tape: Tape, map: ColorMap },
    /// POV-Ray `image_map`: an image repeated over [0, 1]².
    Image { image: Image, map: ImageMap },
}

/// How an image is laid onto a surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageMap {
    /// The shape's own surface coordinates (sphere, plane), falling back to
    /// `Planar` for shapes without them.
    Uv,
    /// POV-Ray `map_type 0`: the image on the unit square of the x–y plane,
    /// projected along z.
    Planar,
    /// POV-Ray `map_type 1`: longitude and latitude about the origin, y up.
    Spherical,
}

/// Piecewise-linear colours over [0, 1]: stops in increasing order, the
/// first and last colours held beyond them.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorMap {
    pub stops: Vec<(f64, DVec3)>,
}

impl Default for ColorMap {
    /// Black to white.
    fn default() -> Self {
        Self {
            stops: vec![(0.0, DVec3::ZERO), (1.0, DVec3::ONE)],
        }
    }
}

impl ColorMap {
    pub fn at(&self, v: f64) -> DVec3 {
        let s = &self.stops;
        let i = s.partition_point(|&(t, _)| t <= v);
        if i == 0 {
            return s[0].1;
        }
        if i == s.len() {
            return s[i - 1].1;
        }
        let ((t0, c0), (t1, c1)) = (s[i - 1], s[i]);
        // t1 > t0: the partition point lies past every stop <= v.
        let w = (v - t0) / (t1 - t0);
        c0 + (c1 - c0) * w
    }
}

/// A linear-RGB image, rows from the top.
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[f32; 3]>,
}

/// Most texels an image pigment may have (a 16k x 16k image): its f32
/// copy is then 3 GiB already.
pub const MAX_TEXELS: u64 = 1 << 28;

impl Image {
    /// Reads a PNG; 8- and 16-bit values are sRGB-encoded and are taken to
    /// linear, as every colour in a scene is linear.
    pub fn load(path: &Path) -> Result<Image, String> {
        let reader = image::ImageReader::open(path)
            .map_err(|e| format!("cannot open `{}`: {e}", path.display()))?
            .with_guessed_format()
            .map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
        let (w, h) = reader
            .into_dimensions()
            .map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
        if w as u64 * h as u64 > MAX_TEXELS {
            return Err(format!(
                "`{}` is {w}x{h}, more than {MAX_TEXELS} texels",
                path.display()
            ));
        }
        let img = image::ImageReader::open(path)
            .and_then(|r| r.with_guessed_format())
            .map_err(|e| format!("cannot read `{}`: {e}", path.display()))?
            .decode()
            .map_err(|e| format!("cannot decode `{}`: {e}", path.display()))?
            .to_rgb32f();
        let texels = img
            .pixels()
            .map(|p| p.0.map(srgb_to_linear))
            .collect::<Vec<_>>();
        Ok(Image {
            width: w,
            height: h,
            texels,
        })
    }

    fn texel(&self, x: i64, y: i64) -> DVec3 {
        let x = x.rem_euclid(self.width as i64) as usize;
        let y = y.rem_euclid(self.height as i64) as usize;
        let t = self.texels[y * self.width as usize + x];
        DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64)
    }

    /// Bilinear lookup, repeating: `v = 0` is the bottom row.
    pub fn lookup(&self, u: f64, v: f64) -> DVec3 {
        let x = u * self.width as f64 - 0.5;
        let y = (1.0 - v) * self.height as f64 - 0.5;
        if !(x.is_finite() && y.is_finite()) {
            return self.texel(0, 0);
        }
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = self.texel(x0, y0) * (1.0 - fx) + self.texel(x0 + 1, y0) * fx;
        let bottom = self.texel(x0, y0 + 1) * (1.0 - fx) + self.texel(x0 + 1, y0 + 1) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl Pigment {
    /// The colour at the object-space point `p`; `uv` gives the shape's
    /// surface coordinates there, and is called only by image maps that
    /// use them.
    pub fn at(&self, p: DVec3, uv: impl FnOnce() -> Option<[f64; 2]>) -> DVec3 {
        let q = match &self.to_pattern {
            Some(xf) => xf.point(p),
            None => p,
        };
        match &self.pattern {
            Pattern::Checker(colors) => {
                // A surface lying exactly on a cell face rounds to either
                // side point by point: shift such a pigment by half a cell.
                let s = q.x.floor() + q.y.floor() + q.z.floor();
                colors[(s.rem_euclid(2.0) != 0.0) as usize]
            }
            Pattern::Gradient { axis, map } => {
                let v = q.dot(*axis);
                map.at(v - v.floor())
            }
            Pattern::Expression { tape, map } => {
                let v = tape.eval_point(q.x, q.y, q.z);
                map.at(if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) })
            }
            Pattern::Image { image, map } => {
                let [u, v] = match map {
                    ImageMap::Uv => match uv() {
                        Some(uv) if self.to_pattern.is_none() => uv,
                        _ => [q.x, q.y],
                    },
                    ImageMap::Planar => [q.x, q.y],
                    ImageMap::Spherical => spherical(q),
                };
                image.lookup(u, v)
            }
        }
    }
}

/// Longitude and latitude of `p` about the origin, y up, in [0, 1]².
fn spherical(p: DVec3) -> [f64; 2] {
    let d = p.normalize_or_zero();
    [
        0.5 + d.x.atan2(-d.z) / std::f64::consts::TAU,
        0.5 + d.y.clamp(-1.0, 1.0).asin() / std::f64::consts::PI,
    ]
}

impl fmt::Debug for Pigment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match &self.pattern {
            Pattern::Checker(_) => "checker",
            Pattern::Gradient { .. } => "gradient",
            Pattern::Expression { .. } => "expression",
            Pattern::Image { .. } => "image",
        };
        write!(f, "Pigment({kind})")
    }
}

/// Pigments are compared by identity: two materials are equal only if they
/// share the one pigment.
impl PartialEq for Pigment {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self, other)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checker_alternates_across_cell_faces() {
        let p = Pigment {
            pattern: Pattern::Checker([DVec3::ZERO, DVec3::ONE]),
            to_pattern: None,
        };
        let none = || None;
        assert_eq!(p.at(DVec3::new(0.5, 0.5, 0.5), none), DVec3::ZERO);
        assert_eq!(p.at(DVec3::new(1.5, 0.5, 0.5), none), DVec3::ONE);
        assert_eq!(p.at(DVec3::new(1.5, -0.5, 0.5), none), DVec3::ZERO);
        assert_eq!(p.at(DVec3::new(-0.5, 0.5, 0.5), none), DVec3::ONE);
    }

    #[test]
    fn color_map_interpolates_and_holds_its_ends() {
        let m = ColorMap {
            stops: vec![(0.25, DVec3::ZERO), (0.75, DVec3::new(1.0, 2.0, 4.0))],
        };
        assert_eq!(m.at(0.0), DVec3::ZERO);
        assert_eq!(m.at(0.5), DVec3::new(0.5, 1.0, 2.0));
        assert_eq!(m.at(1.0), DVec3::new(1.0, 2.0, 4.0));
    }

    #[test]
    fn image_lookup_is_bilinear_and_repeats() {
        let img = Image {
            width: 2,
            height: 1,
            texels: vec![[0.0; 3], [1.0; 3]],
        };
        assert_eq!(img.lookup(0.25, 0.5), DVec3::ZERO);
        assert_eq!(img.lookup(0.75, 0.5), DVec3::ONE);
        assert_eq!(img.lookup(0.5, 0.5), DVec3::splat(0.5));
        assert_eq!(img.lookup(1.25, 0.5), DVec3::ZERO);
    }
}
