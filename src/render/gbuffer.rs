//! The primary hit of every pixel as raw numbers: distance, position,
//! world-space normal and object id from one ray through each pixel center,
//! the values the depth, normal, id and hit AOVs display, unmapped, for
//! comparing two renders of a scene (`bench::accuracy`) and for the layers of
//! an EXR file (`render::layers`).

use rayon::prelude::*;

use crate::accel::Accel;
use crate::math::DVec3;
use crate::render::aov::primary_hit;
use crate::render::driver::{thread_pool, RenderError};
use crate::scene::camera::CameraFrame;
use crate::scene::Scene;

/// What a pixel's primary ray hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surfel {
    /// Distance from the camera to the hit (the ray parameter times the
    /// length of the camera ray's direction).
    pub t: f64,
    /// World-space hit point.
    pub position: DVec3,
    /// Bound on the absolute error of `position`, per component.
    pub error: f64,
    /// Unit geometric normal facing the camera.
    pub normal: DVec3,
    /// The object: `(instance, geometry)`, as the id AOV colours it.
    pub id: (u32, u32),
}

/// Row-major, top row first; `None` where the ray misses.
#[derive(Clone, Debug, PartialEq)]
pub struct GBuffer {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<Option<Surfel>>,
}

/// The primary hits of a `width` x `height` image on `threads` threads (0:
/// all cores).
pub fn gbuffer(
    scene: &Scene,
    accel: &dyn Accel,
    width: u32,
    height: u32,
    threads: usize,
) -> Result<GBuffer, RenderError> {
    let frame = scene
        .camera
        .frame(width, height)
        .ok_or(RenderError::DegenerateCamera)?;
    let pool = thread_pool(threads)?;
    let pixels = pool.install(|| {
        (0..width * height)
            .into_par_iter()
            .map(|i| {
                let (x, y) = (i % width, i / width);
                surfel(scene, accel, &frame, x, y)
            })
            .collect()
    });
    Ok(GBuffer {
        width,
        height,
        pixels,
    })
}

/// What the ray through the center of pixel (x, y) hits.
pub fn surfel(
    scene: &Scene,
    accel: &dyn Accel,
    frame: &CameraFrame,
    x: u32,
    y: u32,
) -> Option<Surfel> {
    primary_hit(accel, frame, x, y).map(|h| {
        let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
        let si = scene.world.interaction(&ray, &h);
        Surfel {
            t: h.t() * ray.dir.length(),
            position: si.p,
            error: si.error,
            normal: si.n,
            id: (h.prim.instance, h.prim.geometry),
        }
    })
}
