//! Pinhole camera, or a thin lens for depth of field (pbrt-v4's
//! `PerspectiveCamera` with a lens radius and a focal distance).

use crate::math::{DVec3, Ray};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FovAxis {
    Vertical,
    Horizontal,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    pub position: DVec3,
    pub look_at: DVec3,
    pub up: DVec3,
    /// Full field of view in degrees along `fov_axis`.
    pub fov: f64,
    pub fov_axis: FovAxis,
    /// Diameter of the lens; 0 is a pinhole (every point in focus).
    pub aperture: f64,
    /// Distance along the view direction of the plane in focus; `None`:
    /// the distance to `look_at`.
    pub focus_distance: Option<f64>,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            position: DVec3::new(0.0, 0.0, 5.0),
            look_at: DVec3::ZERO,
            up: DVec3::Y,
            fov: 40.0,
            fov_axis: FovAxis::Vertical,
            aperture: 0.0,
            focus_distance: None,
        }
    }
}

/// The camera's frame for an image size, computed once per render.
#[derive(Clone, Copy, Debug)]
pub struct CameraFrame {
    origin: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    width: f64,
    height: f64,
    lens: Option<Lens>,
}

/// A thin lens: unit axes of the lens plane, its radius, and the focal
/// distance along the view direction.
#[derive(Clone, Copy, Debug)]
struct Lens {
    right: DVec3,
    up: DVec3,
    radius: f64,
    focus: f64,
}

impl Camera {
    /// `None` if position == look_at or up is parallel to the view direction.
    pub fn frame(&self, width: u32, height: u32) -> Option<CameraFrame> {
        let forward = (self.look_at - self.position).try_normalize()?;
        let right = forward.cross(self.up).try_normalize()?;
        let up = right.cross(forward);
        let aspect = width as f64 / height as f64;
        let half = (self.fov.to_radians() * 0.5).tan();
        let (half_w, half_h) = match self.fov_axis {
            FovAxis::Vertical => (half * aspect, half),
            FovAxis::Horizontal => (half, half / aspect),
        };
        let lens = (self.aperture > 0.0).then(|| Lens {
            right,
            up,
            radius: 0.5 * self.aperture,
            focus: self
                .focus_distance
                .unwrap_or_else(|| (self.look_at - self.position).dot(forward)),
        });
        Some(CameraFrame {
            origin: self.position,
            forward,
            right: right * half_w,
            up: up * half_h,
            width: width as f64,
            height: height as f64,
            lens,
        })
    }
}

impl CameraFrame {
    /// Primary ray through image position (x, y) in pixels, y down.
    /// Rounded to f32, the form both backends receive.
    pub fn ray(&self, x: f64, y: f64) -> Ray {
        let sx = 2.0 * x / self.width - 1.0;
        let sy = 1.0 - 2.0 * y / self.height;
        let dir = (self.forward + sx * self.right + sy * self.up).normalize();
        Ray::new(self.origin, dir).rounded_to_f32()
    }

    /// Whether the camera has a lens (an aperture): then primary rays come
    /// from [`CameraFrame::lens_ray`].
    pub fn has_lens(&self) -> bool {
        self.lens.is_some()
    }

    /// The primary ray through image position (x, y) leaving the lens at
    /// the point for `(a, b)` in `[0, 1)²` (concentric disk mapping): it
    /// passes through the point the pinhole ray meets on the plane in
    /// focus, so that plane stays sharp. The pinhole ray without a lens.
    pub fn lens_ray(&self, x: f64, y: f64, a: f64, b: f64) -> Ray {
        let Some(lens) = self.lens else {
            return self.ray(x, y);
        };
        let sx = 2.0 * x / self.width - 1.0;
        let sy = 1.0 - 2.0 * y / self.height;
        // Its component along `forward` is 1: at `focus` it is on the plane.
        let d = self.forward + sx * self.right + sy * self.up;
        let focus = self.origin + lens.focus * d;
        let (lx, ly) = crate::scene::light::concentric_disk(a, b);
        let origin = self.origin + lens.radius * (lx * lens.right + ly * lens.up);
        let dir = (focus - origin).normalize();
        Ray::new(origin, dir).rounded_to_f32()
    }
}
