//! `rootray render SCENE -o OUT.png`.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::usage::{peak_memory_bytes, process_cpu_seconds};
use super::{CliError, RenderArgs};
use rootray::render::{render_with_progress, RenderRequest};
use rootray::scene::format::{DecodeTimes, SceneFile, MAX_PIXELS, MAX_SPP};

/// The time before tracing: reading the file, parsing it, decoding it into
/// a world (mesh files imported).
struct LoadTimes {
    read: Duration,
    decode: DecodeTimes,
}

pub fn run(args: &RenderArgs) -> Result<(), CliError> {
    let start = Instant::now();
    let mut file = SceneFile::read(&args.scene)?;
    if let Some(limit) = args.memory_limit {
        file = file.with_memory_limit(limit);
    }
    let read = start.elapsed();
    let first = file.at(0.0)?;
    let Some(frames) = &args.frames else {
        let times = LoadTimes {
            read,
            decode: file.times(),
        };
        return render_scene(args, &first, &args.output, &times);
    };
    let (a, b) = parse_frames(frames)?;
    let fps = first.options.fps;
    for n in a..=b {
        // Meshes were imported by the first decode; a scene without
        // keyframes is not decoded again.
        let scene = file.at(n as f64 / fps)?;
        let times = LoadTimes {
            read: Duration::ZERO,
            decode: file.times(),
        };
        render_scene(args, &scene, &frame_path(&args.output, n), &times)?;
    }
    Ok(())
}

/// `A..B` (inclusive, A <= B, at most 100,000 frames).
pub fn parse_frames(s: &str) -> Result<(u32, u32), CliError> {
    let bad = || {
        CliError::BadInput(format!(
            "--frames {s}: expected A..B with integers 0 <= A <= B, at most 100000 frames"
        ))
    };
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let (a, b): (u32, u32) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a > b || b - a >= 100_000 {
        return Err(bad());
    }
    Ok((a, b))
}

/// `out.png` -> `out_0007.png`.
pub fn frame_path(out: &std::path::Path, n: u32) -> std::path::PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_else(|| "png".into());
    out.with_file_name(format!("{stem}_{n:04}.{ext}"))
}

fn render_scene(
    args: &RenderArgs,
    scene: &rootray::scene::Scene,
    output: &std::path::Path,
    load: &LoadTimes,
) -> Result<(), CliError> {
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
    rootray::render::output::check(output).map_err(rootray::render::film::FilmError::from)?;
    let build_start = Instant::now();
    let accel = rootray::accel::build(scene.world.clone(), args.backend)?;
    let build = build_start.elapsed();
    let req = RenderRequest {
        width,
        height,
        spp,
        aov: args.aov,
        threads: args.threads,
    };
    let bar = progress_bar(!args.quiet);
    let cpu_before = process_cpu_seconds();
    let gave_up_before = rootray::implicit::solve::budget_exhausted();
    let result = render_with_progress(scene, accel.as_ref(), &req, &|done, all| {
        bar.set_length(all as u64);
        bar.set_position(done as u64);
    });
    let render_cpu = cpu_before.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    let gave_up = rootray::implicit::solve::budget_exhausted() - gave_up_before;
    bar.finish_and_clear();
    let (film, stats) = result?;
    film.write_png(output)?;
    if !args.quiet {
        let cpu = render_cpu.map_or(String::new(), |c| format!(" ({c:.3} CPU-s)"));
        let peak = peak_memory_bytes().map_or(String::new(), |b| {
            format!(", peak memory {:.1} MiB", b as f64 / (1u64 << 20) as f64)
        });
        eprintln!(
            "{}: {width}x{height}, {spp} spp, {} backend, {} threads: parse {:.3} s, load {:.3} s, build {:.3} s, render {:.3} s{cpu}, {} rays ({} primary, {} shadow, {} reflection), {:.2} Mrays/s{peak}",
            output.display(),
            args.backend,
            stats.threads,
            (load.read + load.decode.parse).as_secs_f64(),
            load.decode.load.as_secs_f64(),
            build.as_secs_f64(),
            stats.elapsed.as_secs_f64(),
            stats.rays.total(),
            stats.rays.primary,
            stats.rays.shadow,
            stats.rays.reflection,
            stats.rays_per_second() / 1e6
        );
    }
    if args.json {
        super::json::print(&serde_json::json!({
            "scene": args.scene.display().to_string(),
            "output": output.display().to_string(),
            "width": width,
            "height": height,
            "spp": spp,
            "aov": args.aov.name(),
            "backend": args.backend.to_string(),
            "threads": stats.threads,
            "seconds": {
                "parse": (load.read + load.decode.parse).as_secs_f64(),
                "mesh_load": load.decode.load.as_secs_f64(),
                "bvh_build": build.as_secs_f64(),
                "render": stats.elapsed.as_secs_f64(),
                "render_cpu": render_cpu,
            },
            "rays": {
                "total": stats.rays.total(),
                "primary": stats.rays.primary,
                "shadow": stats.rays.shadow,
                "reflection": stats.rays.reflection,
                "per_second": stats.rays_per_second(),
            },
            "peak_memory_bytes": peak_memory_bytes(),
            "implicit_budget_exhausted": gave_up,
        }));
    }
    // A search that gave up is a possible hole nobody sees: always say so.
    if gave_up > 0 {
        eprintln!(
            "warning: {gave_up} implicit-surface or blob searches stopped at their evaluation budget (`budget`, default {} per ray; a blob span has its own); those rays may miss a surface",
            rootray::implicit::solve::MAX_EVALS
        );
    }
    Ok(())
}

/// A tile counter on stderr, hidden when stderr is not a terminal or when
/// quiet.
fn progress_bar(show: bool) -> ProgressBar {
    let bar = if show && std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} tiles, eta {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}
