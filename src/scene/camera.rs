//! Pinhole camera.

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
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            position: DVec3::new(0.0, 0.0, 5.0),
            look_at: DVec3::ZERO,
            up: DVec3::Y,
            fov: 40.0,
            fov_axis: FovAxis::Vertical,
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
        Some(CameraFrame {
            origin: self.position,
            forward,
            right: right * half_w,
            up: up * half_h,
            width: width as f64,
            height: height as f64,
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
}
