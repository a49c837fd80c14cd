//! The parallel driver: the image is cut into tiles that rayon renders in any
//! order; every pixel is a pure function of the scene and its coordinates, so
//! the image is identical for any thread count. Progress goes to a callback
//! the caller supplies (the command line draws a bar with it).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::accel::Accel;
use crate::csg::MAX_DEPTH;
use crate::math::{DVec3, Ray};
use crate::render::aov::{aov_value, normalize_depth, Aov};
use crate::render::cost::{heat_color, CostProbe, CostTotals};
use crate::render::film::Film;
use crate::render::integrator::{Integrator, RayCount, PRIMARY_GROUP};
use crate::render::light_sample::{lens_sample, pixel_seed};
use crate::render::sampler::pixel_sample;
use crate::render::tiles::PixelBounds;
use crate::scene::camera::CameraFrame;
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
    /// The totals of the cost AOV, when it was rendered.
    pub cost: Option<CostTotals>,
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
    #[error("{0} render threads asked for; at most {MAX_THREADS}")]
    TooManyThreads(usize),
}

/// The most render threads a pool may have. Each reserves [`RENDER_STACK`]
/// of address space, so the cap keeps a mistyped count (a million) from
/// spawning threads without end, far above any machine's cores.
pub const MAX_THREADS: usize = 1024;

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
    if threads > MAX_THREADS {
        return Err(RenderError::TooManyThreads(threads));
    }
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

/// Renders the whole image, calling `progress(tiles done, tiles in all)`
/// from the render threads after every finished tile.
pub fn render_with_progress(
    scene: &Scene,
    accel: &dyn Accel,
    req: &RenderRequest,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Film, RenderStats), RenderError> {
    render_window(
        scene,
        accel,
        req,
        PixelBounds::full(req.width, req.height),
        progress,
    )
}

/// Renders the pixels of `window` (inside the `req.width` x `req.height`
/// image) to a film of the window's size: each pixel bit for bit that of
/// the whole image, except depth and cost, which are normalised over the
/// window.
pub fn render_window(
    scene: &Scene,
    accel: &dyn Accel,
    req: &RenderRequest,
    window: PixelBounds,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Film, RenderStats), RenderError> {
    let shader = PixelShader::new(scene, accel, req)?;
    if req.aov == Aov::Cost {
        return render_cost_heat(scene, req, &shader.frame, window, progress);
    }
    let (pixels, stats) = if req.aov == Aov::Color {
        trace_window_rows(req.threads, window, progress, &|x0, y, out, count| {
            shader.color_row(x0, y, out, count)
        })?
    } else {
        trace_window(req.threads, window, progress, &|x, y, count| {
            count.primary += 1;
            aov_value(req.aov, scene, accel, &shader.frame, x, y)
        })?
    };
    let mut film = Film::from_pixels(
        window.width(),
        window.height(),
        req.aov == Aov::Color,
        pixels,
    );
    if req.aov == Aov::Depth {
        normalize_depth(&mut film.pixels);
    }
    Ok((film, stats))
}

/// The cost AOV as a heat map over `window`, normalised to its maximum
/// (in the stats).
fn render_cost_heat(
    scene: &Scene,
    req: &RenderRequest,
    frame: &CameraFrame,
    window: PixelBounds,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Film, RenderStats), RenderError> {
    let probe = CostProbe::new(scene.world.clone());
    let (costs, mut stats) = trace_window(req.threads, window, progress, &|x, y, count| {
        count.primary += 1;
        pixel_cost(&probe, frame, x, y)
    })?;
    let totals = CostTotals::of(&probe, costs.iter().copied());
    stats.cost = Some(totals);
    let heat = costs.iter().map(|&c| heat_color(c, totals.max)).collect();
    let film = Film::from_pixels(window.width(), window.height(), false, heat);
    Ok((film, stats))
}

/// The cost of the ray through the center of pixel (x, y).
pub(crate) fn pixel_cost(probe: &CostProbe, frame: &CameraFrame, x: u32, y: u32) -> u64 {
    probe.ray_cost(&frame.ray(x as f64 + 0.5, y as f64 + 0.5))
}

/// What every pixel of one render shares: the integrator, the camera's
/// frame for the image size, the sample count, and whether the samples
/// need seeds (decided once per render, not per pixel: it scans the
/// lights).
pub(crate) struct PixelShader<'a> {
    integrator: Integrator<'a>,
    pub(crate) frame: CameraFrame,
    spp: u32,
    /// Only area lights and a lens sample anything beyond the pixel.
    seeded: bool,
    /// Whether a row of pixels traces its primary rays together
    /// ([`Integrator::trace_primary`]): one unseeded sample per pixel, on a
    /// backend that traces packets.
    packets: bool,
}

impl<'a> PixelShader<'a> {
    pub(crate) fn new(
        scene: &'a Scene,
        accel: &'a dyn Accel,
        req: &RenderRequest,
    ) -> Result<Self, RenderError> {
        let frame = scene
            .camera
            .frame(req.width, req.height)
            .ok_or(RenderError::DegenerateCamera)?;
        let integrator = Integrator { scene, accel };
        let seeded = integrator.uses_seed() || frame.has_lens();
        let spp = req.spp.max(1);
        Ok(Self {
            integrator,
            frame,
            spp,
            seeded,
            packets: spp == 1 && !seeded && accel.traces_packets(),
        })
    }

    /// The pixels `x0..` of row `y`, `out.len()` of them, each exactly what
    /// [`PixelShader::color`] gives.
    pub(crate) fn color_row(&self, x0: u32, y: u32, out: &mut [DVec3], count: &mut RayCount) {
        if !self.packets {
            for (x, color) in (x0..).zip(out.iter_mut()) {
                *color = self.color((x, y), count);
            }
            return;
        }
        let mut rays = [Ray::new(DVec3::ZERO, DVec3::ZERO); PRIMARY_GROUP];
        for (group, out) in out.chunks_mut(PRIMARY_GROUP).enumerate() {
            let x0 = x0 + (group * PRIMARY_GROUP) as u32;
            let rays = &mut rays[..out.len()];
            for (x, ray) in (x0..).zip(rays.iter_mut()) {
                let (dx, dy) = pixel_sample(x, y, 0, 1);
                *ray = self.frame.ray(x as f64 + dx, y as f64 + dy);
            }
            self.integrator.trace_primary(rays, out, count);
        }
        // The mean of one sample, as `color` forms it (the sum starts at
        // +0, which turns a -0 component into +0).
        for color in out.iter_mut() {
            *color = (DVec3::ZERO + *color) / 1.0;
        }
    }

    /// The mean radiance of the `spp` samples of pixel (x, y).
    pub(crate) fn color(&self, (x, y): (u32, u32), count: &mut RayCount) -> DVec3 {
        let (frame, spp) = (&self.frame, self.spp);
        let mut sum = DVec3::ZERO;
        // Without area lights or a lens no sample needs a seed: the loop of
        // a pinhole camera and point lights.
        if !self.seeded {
            for i in 0..spp {
                let (dx, dy) = pixel_sample(x, y, i, spp);
                let ray = frame.ray(x as f64 + dx, y as f64 + dy);
                sum += self.integrator.li(&ray, count);
            }
        } else {
            for i in 0..spp {
                let (dx, dy) = pixel_sample(x, y, i, spp);
                let (px, py) = (x as f64 + dx, y as f64 + dy);
                let seed = pixel_seed(x, y, i);
                let ray = if frame.has_lens() {
                    let (a, b) = lens_sample(seed, i, spp);
                    frame.lens_ray(px, py, a, b)
                } else {
                    frame.ray(px, py)
                };
                sum += self.integrator.li_seeded(&ray, seed, count);
            }
        }
        sum / spp as f64
    }
}

/// `pixel(x, y, rays)` for every pixel of `window`, row-major, on a pool of
/// `threads` (0: all cores) that takes [`TILE`]-sized squares in any order.
///
/// Each square writes its pixels straight into the image: the image is cut
/// into bands of [`TILE`] rows and each band's rows into the squares'
/// column segments, so no square's result is gathered and moved afterwards
/// by one thread.
pub(crate) fn trace_window<T: Send + Default>(
    threads: usize,
    window: PixelBounds,
    progress: &(dyn Fn(usize, usize) + Sync),
    pixel: &(dyn Fn(u32, u32, &mut RayCount) -> T + Sync),
) -> Result<(Vec<T>, RenderStats), RenderError> {
    trace_window_rows(threads, window, progress, &|x0, y, out, count| {
        for (x, value) in (x0..).zip(out.iter_mut()) {
            *value = pixel(x, y, count);
        }
    })
}

/// `row(x0, y, out, rays)` of [`trace_window_rows`].
pub(crate) type RowShader<'a, T> = dyn Fn(u32, u32, &mut [T], &mut RayCount) + Sync + 'a;

/// [`trace_window`] a row segment of a square at a time: `row(x0, y, out,
/// rays)` fills `out` with the pixels `x0..` of row `y` (at most [`TILE`]).
pub(crate) fn trace_window_rows<T: Send + Default>(
    threads: usize,
    window: PixelBounds,
    progress: &(dyn Fn(usize, usize) + Sync),
    row: &RowShader<'_, T>,
) -> Result<(Vec<T>, RenderStats), RenderError> {
    let pool = thread_pool(threads)?;
    let width = (window.width() as usize).max(1);
    let tiles_x = window.width().div_ceil(TILE) as usize;
    let tiles = tiles_x * window.height().div_ceil(TILE) as usize;
    let done = AtomicUsize::new(0);
    let sum = |mut a: RayCount, b: RayCount| {
        a.add(&b);
        a
    };
    let start = Instant::now();
    let (pixels, rays) = pool.install(|| {
        let mut pixels: Vec<T> = (0..window.area() as usize)
            .into_par_iter()
            .map(|_| T::default())
            .collect();
        let rays = pixels
            .par_chunks_mut(TILE as usize * width)
            .enumerate()
            .map(|(ty, band)| {
                let y0 = window.y0 + ty as u32 * TILE;
                let mut squares: Vec<Vec<&mut [T]>> = (0..tiles_x)
                    .map(|_| Vec::with_capacity(TILE as usize))
                    .collect();
                for row in band.chunks_mut(width) {
                    for (square, segment) in squares.iter_mut().zip(row.chunks_mut(TILE as usize)) {
                        square.push(segment);
                    }
                }
                squares
                    .into_par_iter()
                    .enumerate()
                    .map(|(tx, rows)| {
                        let mut count = RayCount::default();
                        let x0 = window.x0 + tx as u32 * TILE;
                        for (dy, segment) in rows.into_iter().enumerate() {
                            row(x0, y0 + dy as u32, segment, &mut count);
                        }
                        progress(done.fetch_add(1, Ordering::Relaxed) + 1, tiles);
                        count
                    })
                    .reduce(RayCount::default, sum)
            })
            .reduce(RayCount::default, sum);
        (pixels, rays)
    });
    let elapsed = start.elapsed();
    Ok((
        pixels,
        RenderStats {
            elapsed,
            rays,
            threads: pool.current_num_threads(),
            cost: None,
        },
    ))
}
