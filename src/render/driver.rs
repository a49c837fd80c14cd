//! The parallel driver: the image is cut into tiles that rayon renders in any
//! order; every pixel is a pure function of the scene and its coordinates, so
//! the image is identical for any thread count. Progress goes to a callback
//! the caller supplies (the command line draws a bar with it).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::accel::Accel;
use crate::csg::MAX_DEPTH;
use crate::math::DVec3;
use crate::render::aov::{aov_value, normalize_depth, Aov};
use crate::render::film::Film;
use crate::render::integrator::{Integrator, RayCount};
use crate::render::sampler::pixel_sample;
use crate::scene::Scene;

pub const TILE: u32 = 16;

#[derive(Clone, Debug)]
pub struct RenderRequest {
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    pub aov: Aov,
    /// 0 = rayon's default (all cores).
    pub threads: usize,
}

#[derive(Clone, Debug)]
pub struct RenderStats {
    pub elapsed: Duration,
    pub rays: RayCount,
    pub threads: usize,
}

impl RenderStats {
    pub fn rays_per_second(&self) -> f64 {
        self.rays.total() as f64 / self.elapsed.as_secs_f64().max(1e-9)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("camera: position and look-at coincide, or up is parallel to the view direction")]
    DegenerateCamera,
    #[error("cannot start {0} render threads: {1}")]
    Threads(usize, String),
}

/// Stack bytes a render thread may use per composite-shape level, five
/// times what a level takes in a release build (about 410 bytes), for
/// debug builds.
const STACK_PER_LEVEL: usize = 2 << 10;

/// Stack for everything but the composite-shape recursion: the
/// integrator, the backends' traversal and the leaf shapes.
const STACK_BASE: usize = 8 << 20;

/// The render threads' stack: enough for a CSG tree of the deepest depth
/// the loader accepts (24 MiB of address space, committed only as used).
pub const RENDER_STACK: usize = STACK_BASE + STACK_PER_LEVEL * MAX_DEPTH as usize;

/// A pool of `threads` render threads (0: one per core), each with
/// [`RENDER_STACK`].
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, RenderError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(RENDER_STACK)
        .build()
        .map_err(|e| RenderError::Threads(threads, e.to_string()))
}

/// Renders without progress reports.
///
/// ```
/// use rootray::accel::{build, Backend};
/// use rootray::math::DVec3;
/// use rootray::render::{render, RenderRequest};
/// use rootray::render::aov::Aov;
/// use rootray::scene::SceneBuilder;
/// use rootray::shapes::sphere::Sphere;
///
/// let mut b = SceneBuilder::new();
/// b.point_light(DVec3::new(2.0, 4.0, 6.0), DVec3::splat(40.0))
///     .shape(Sphere::new(DVec3::ZERO, 1.0), SceneBuilder::DEFAULT_MATERIAL);
/// let scene = b.build();
/// let accel = build(scene.world.clone(), Backend::Bvh).unwrap();
/// let req = RenderRequest { width: 32, height: 24, spp: 1, aov: Aov::Color, threads: 1 };
/// let (film, stats) = render(&scene, accel.as_ref(), &req).unwrap();
/// assert_eq!(stats.rays.primary, 32 * 24);
/// // The sphere fills the centre; the corner sees the black background.
/// assert!(film.get(16, 12).x > 0.0);
/// assert_eq!(film.get(0, 0), DVec3::ZERO);
/// ```
pub fn render(
    scene: &Scene,
    accel: &dyn Accel,
    req: &RenderRequest,
) -> Result<(Film, RenderStats), RenderError> {
    render_with_progress(scene, accel, req, &|_, _| {})
}

/// Renders, calling `progress(tiles done, tiles in all)` from the render
/// threads after every finished tile.
pub fn render_with_progress(
    scene: &Scene,
    accel: &dyn Accel,
    req: &RenderRequest,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Film, RenderStats), RenderError> {
    let frame = scene
        .camera
        .frame(req.width, req.height)
        .ok_or(RenderError::DegenerateCamera)?;
    let pool = thread_pool(req.threads)?;
    let tiles_x = req.width.div_ceil(TILE);
    let tiles_y = req.height.div_ceil(TILE);
    let tiles: Vec<(u32, u32)> = (0..tiles_y)
        .flat_map(|ty| (0..tiles_x).map(move |tx| (tx, ty)))
        .collect();
    let done = AtomicUsize::new(0);
    let integrator = Integrator { scene, accel };
    let start = Instant::now();
    let spp = req.spp.max(1);
    let results: Vec<(Vec<DVec3>, RayCount)> = pool.install(|| {
        tiles
            .par_iter()
            .map(|&(tx, ty)| {
                let mut count = RayCount::default();
                let (x0, y0) = (tx * TILE, ty * TILE);
                let (x1, y1) = ((x0 + TILE).min(req.width), (y0 + TILE).min(req.height));
                let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
                for y in y0..y1 {
                    for x in x0..x1 {
                        let value = if req.aov == Aov::Color {
                            let mut sum = DVec3::ZERO;
                            for i in 0..spp {
                                let (dx, dy) = pixel_sample(x, y, i, spp);
                                let ray = frame.ray(x as f64 + dx, y as f64 + dy);
                                sum += integrator.li(&ray, &mut count);
                            }
                            sum / spp as f64
                        } else {
                            count.primary += 1;
                            aov_value(req.aov, scene, accel, &frame, x, y)
                        };
                        out.push(value);
                    }
                }
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, tiles.len());
                (out, count)
            })
            .collect()
    });
    let elapsed = start.elapsed();
    let mut film = Film::new(req.width, req.height, req.aov == Aov::Color);
    let mut rays = RayCount::default();
    for (&(tx, ty), (pixels, count)) in tiles.iter().zip(&results) {
        rays.add(count);
        let (x0, y0) = (tx * TILE, ty * TILE);
        let w = (x0 + TILE).min(req.width) - x0;
        for (i, p) in pixels.iter().enumerate() {
            let (x, y) = (x0 + i as u32 % w, y0 + i as u32 / w);
            film.pixels[(y * req.width + x) as usize] = *p;
        }
    }
    if req.aov == Aov::Depth {
        normalize_depth(&mut film.pixels);
    }
    Ok((
        film,
        RenderStats {
            elapsed,
            rays,
            threads: pool.current_num_threads(),
        },
    ))
}
