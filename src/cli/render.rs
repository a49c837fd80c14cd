//! `rootray render SCENE -o OUT.png`.

use super::{CliError, RenderArgs};
use crate::render::{render, RenderRequest};

/// Upper bound on pixels per image: refuses absurd sizes before allocating.
pub const MAX_PIXELS: u64 = 1 << 28;
pub const MAX_SPP: u32 = 1 << 16;

pub fn run(args: &RenderArgs) -> Result<(), CliError> {
    let scene = crate::scene::load(&args.scene)?;
    let width = args.width.unwrap_or(scene.options.width);
    let height = args.height.unwrap_or(scene.options.height);
    let spp = args.spp.unwrap_or(scene.options.spp);
    if width == 0 || height == 0 || width as u64 * height as u64 > MAX_PIXELS {
        return Err(CliError::BadInput(format!(
            "image size {width}x{height}: width and height must be positive and at most {MAX_PIXELS} pixels in all"
        )));
    }
    if spp == 0 || spp > MAX_SPP {
        return Err(CliError::BadInput(format!(
            "--spp {spp}: must be 1..={MAX_SPP}"
        )));
    }
    let accel = crate::accel::build(scene.world.clone(), args.backend)?;
    let req = RenderRequest {
        width,
        height,
        spp,
        aov: args.aov,
        threads: args.threads,
        progress: !args.quiet,
    };
    let (film, stats) = render(&scene, accel.as_ref(), &req)?;
    film.write_png(&args.output)?;
    if !args.quiet {
        eprintln!(
            "{}: {width}x{height}, {spp} spp, {} backend, {} threads: {:.3} s, {} rays ({} primary, {} shadow, {} reflection), {:.2} Mrays/s",
            args.output.display(),
            args.backend,
            stats.threads,
            stats.elapsed.as_secs_f64(),
            stats.rays.total(),
            stats.rays.primary,
            stats.rays.shadow,
            stats.rays.reflection,
            stats.rays_per_second() / 1e6
        );
    }
    Ok(())
}
