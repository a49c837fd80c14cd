//! `rootray render SCENE -o OUT.png|OUT.exr|OUT.jpg|-`.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::usage::{peak_memory_bytes, process_cpu_seconds};
use super::{CliError, RenderArgs};
use rootray::render::aov::Aov;
use rootray::render::driver::render_window;
use rootray::render::film::FilmError;
use rootray::render::format::ImageFormat;
use rootray::render::layers::render_layers;
use rootray::render::metadata::{scene_hash, software, ImageInfo};
use rootray::render::tiles::{BoundsError, PixelBounds};
use rootray::render::RenderRequest;
use rootray::scene::format::{DecodeTimes, SceneFile, MAX_PIXELS, MAX_SIDE, MAX_SPP};

/// The time before tracing: reading the file, parsing it, decoding it into
/// a world (mesh files imported).
struct LoadTimes {
    read: Duration,
    decode: DecodeTimes,
}

pub fn run(args: &RenderArgs) -> Result<(), CliError> {
    let start = Instant::now();
    let target = Target::of(&args.output)?;
    let scene_hash = std::fs::read(&args.scene)
        .map(|b| scene_hash(&b))
        .unwrap_or_default();
    let mut file = SceneFile::read(&args.scene)?;
    if let Some(limit) = args.memory_limit {
        file = file.with_memory_limit(limit);
    }
    let read = start.elapsed();
    let clock = args.clock.unwrap_or(0.0);
    if !clock.is_finite() || clock.abs() > rootray::scene::format::MAX_COORD {
        return Err(CliError::BadInput(format!(
            "--clock {clock}: must be a finite time in seconds"
        )));
    }
    let first = file.at(clock)?;
    let Some(frames) = &args.frames else {
        let times = LoadTimes {
            read,
            decode: file.times(),
        };
        return render_scene(args, &first, &target, 0.0, &scene_hash, &times);
    };
    let (a, b, step) = parse_frames(frames)?;
    if target == Target::Stdout {
        return Err(CliError::BadInput(
            "--frames writes one file per frame: -o - (standard output) takes a single image"
                .into(),
        ));
    }
    let fps = first.options.fps;
    for n in (a..=b).step_by(step as usize) {
        // The per-frame hook: the scene re-evaluated at the frame's time.
        // Meshes were imported by the first decode; a scene without
        // keyframes is not decoded again.
        let time = n as f64 / fps;
        let scene = file.at(time)?;
        let times = LoadTimes {
            read: Duration::ZERO,
            decode: file.times(),
        };
        let out = Target::of(&frame_path(&args.output, n))?;
        render_scene(args, &scene, &out, time, &scene_hash, &times)?;
    }
    Ok(())
}

/// Where the image goes and in what format.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Target {
    /// `-o -`: a PNG on standard output.
    Stdout,
    File(PathBuf, ImageFormat),
}

impl Target {
    pub(super) fn of(path: &Path) -> Result<Self, CliError> {
        if path.as_os_str() == "-" {
            return Ok(Target::Stdout);
        }
        match ImageFormat::of_path(path) {
            Ok(format) => Ok(Target::File(path.to_path_buf(), format)),
            Err(e) => {
                // A directory or a FIFO is the better message.
                rootray::render::output::check(path).map_err(FilmError::from)?;
                Err(FilmError::from(e).into())
            }
        }
    }

    fn format(&self) -> ImageFormat {
        match self {
            Target::Stdout => ImageFormat::Png,
            Target::File(_, f) => *f,
        }
    }

    /// The name in messages.
    fn shown(&self) -> String {
        match self {
            Target::Stdout => "<standard output>".into(),
            Target::File(p, _) => p.display().to_string(),
        }
    }

    fn path(&self) -> &Path {
        match self {
            Target::Stdout => Path::new("-"),
            Target::File(p, _) => p,
        }
    }

    /// Refuses a file target [`write`](Self::write) could not replace.
    fn check(&self) -> Result<(), CliError> {
        if let Target::File(p, _) = self {
            rootray::render::output::check(p).map_err(FilmError::from)?;
        }
        Ok(())
    }

    /// Writes the file atomically, or the bytes to standard output.
    pub(super) fn write(&self, bytes: &[u8]) -> Result<(), CliError> {
        match self {
            Target::Stdout => {
                let mut out = std::io::stdout().lock();
                out.write_all(bytes)
                    .and_then(|()| out.flush())
                    .map_err(|e| CliError::Io(format!("cannot write to standard output: {e}")))
            }
            Target::File(p, _) => {
                rootray::render::output::write_atomic(p, bytes).map_err(FilmError::from)?;
                Ok(())
            }
        }
    }
}

/// `A..B` or `A..B:STEP` (inclusive, A <= B, STEP >= 1, at most 100,000
/// frames).
pub fn parse_frames(s: &str) -> Result<(u32, u32, u32), CliError> {
    let bad = || {
        CliError::BadInput(format!(
            "--frames {s}: expected A..B or A..B:STEP with integers 0 <= A <= B and STEP >= 1, at most 100000 frames"
        ))
    };
    let (range, step) = match s.split_once(':') {
        Some((r, st)) => (r, st.trim().parse::<u32>().map_err(|_| bad())?),
        None => (s, 1),
    };
    let (a, b) = range.split_once("..").ok_or_else(bad)?;
    let (a, b): (u32, u32) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a > b || b - a >= 100_000 || step == 0 {
        return Err(bad());
    }
    Ok((a, b, step))
}

/// `out-####.png` -> `out-0007.png` (the last run of `#` in the file name,
/// zero-padded to its length); without `#`, `out.png` -> `out_0007.png`.
pub fn frame_path(out: &Path, n: u32) -> PathBuf {
    let name = out
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if let Some(end) = name.rfind('#') {
        let start = name[..end].rfind(|c| c != '#').map_or(0, |k| k + 1);
        let width = end + 1 - start;
        return out.with_file_name(format!("{}{n:0width$}{}", &name[..start], &name[end + 1..]));
    }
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

/// The window `--crop` and `--tile` select in a `width` x `height` image.
fn window(
    args: &RenderArgs,
    width: u32,
    height: u32,
) -> Result<(PixelBounds, PixelBounds), CliError> {
    let bad = |e: BoundsError| CliError::BadInput(e.to_string());
    let region = match args.crop.as_deref() {
        None => PixelBounds::full(width, height),
        Some(&[x0, y0, x1, y1]) => PixelBounds { x0, y0, x1, y1 }
            .crop(width, height)
            .map_err(bad)?,
        Some(_) => return Err(CliError::BadInput("--crop takes X0 Y0 X1 Y1".into())),
    };
    let Some(tile) = &args.tile else {
        return Ok((region, region));
    };
    let (i, n) = tile
        .split_once('/')
        .and_then(|(i, n)| Some((i.trim().parse::<u32>().ok()?, n.trim().parse::<u32>().ok()?)))
        .ok_or_else(|| {
            CliError::BadInput(format!("--tile {tile}: expected I/N with 0 <= I < N"))
        })?;
    Ok((region, region.tile(i, n).map_err(bad)?))
}

/// The AOVs the image holds, checked against its format.
/// What a render made, before it is encoded.
enum Picture {
    Layers(rootray::render::layers::Layers),
    Film(rootray::render::film::Film),
}

fn outputs(args: &RenderArgs, format: ImageFormat, partial: bool) -> Result<Vec<Aov>, CliError> {
    let mut aovs: Vec<Aov> = Aov::ALL
        .into_iter()
        .filter(|a| args.aov.contains(a))
        .collect();
    if format == ImageFormat::Exr {
        if aovs.is_empty() {
            aovs = Aov::ALL
                .into_iter()
                .filter(|a| a.in_default_exr())
                .collect();
        }
        return Ok(aovs);
    }
    let aov = match aovs[..] {
        [] => Aov::Color,
        [a] => a,
        _ => {
            return Err(CliError::BadInput(format!(
                "--aov {}: a {} holds one AOV; write an .exr for several layers in one file",
                args.aov
                    .iter()
                    .map(|a| a.name())
                    .collect::<Vec<_>>()
                    .join(","),
                format.name()
            )))
        }
    };
    if matches!(aov, Aov::Position | Aov::Error) {
        return Err(CliError::BadInput(format!(
            "--aov {aov} has no display mapping for a {}: write an .exr",
            format.name()
        )));
    }
    if matches!(aov, Aov::Depth | Aov::Cost) && partial {
        return Err(CliError::BadInput(format!(
            "--aov {aov} in a {} is normalised over the image, so a tile or crop would not match the whole render: write an .exr ({})",
            format.name(),
            if aov == Aov::Depth { "depth in scene units" } else { "cost in work units" }
        )));
    }
    if format == ImageFormat::Jpeg && args.tile.is_some() {
        return Err(CliError::BadInput(
            "--tile: a JPEG carries no metadata to merge and is lossy: write .png or .exr tiles"
                .into(),
        ));
    }
    if format == ImageFormat::Jpeg && args.bit_depth != 8 {
        return Err(CliError::BadInput(
            "--bit-depth 16: a JPEG has 8 bits".into(),
        ));
    }
    Ok(vec![aov])
}

fn render_scene(
    args: &RenderArgs,
    scene: &rootray::scene::Scene,
    target: &Target,
    time: f64,
    scene_hash: &str,
    load: &LoadTimes,
) -> Result<(), CliError> {
    let width = args.width.unwrap_or(scene.options.width);
    let height = args.height.unwrap_or(scene.options.height);
    let spp = args.spp.unwrap_or(scene.options.spp);
    if width == 0
        || height == 0
        || width > MAX_SIDE
        || height > MAX_SIDE
        || width as u64 * height as u64 > MAX_PIXELS
    {
        return Err(CliError::BadInput(format!(
            "image size {width}x{height}: width and height must be 1..={MAX_SIDE} and at most {MAX_PIXELS} pixels in all (the limits of the scene format's `settings`)"
        )));
    }
    if spp == 0 || spp > MAX_SPP {
        return Err(CliError::BadInput(format!(
            "--spp {spp}: must be 1..={MAX_SPP}"
        )));
    }
    let (region, window) = window(args, width, height)?;
    let format = target.format();
    let aovs = outputs(args, format, window != PixelBounds::full(width, height))?;
    target.check()?;
    let names: Vec<&str> = aovs.iter().map(|a| a.name()).collect();
    let mut settings = format!(
        "width={width} height={height} spp={spp} aov={} time={time}",
        names.join(",")
    );
    if format == ImageFormat::Png {
        settings += &format!(" bit-depth={}", args.bit_depth);
    }
    let info = ImageInfo {
        software: software(),
        scene_hash: scene_hash.to_string(),
        settings,
        size: (width, height),
        region,
        window,
    };
    let build_start = Instant::now();
    let accel = rootray::accel::build(scene.world.clone(), args.backend)?;
    let build = build_start.elapsed();
    let req = RenderRequest {
        width,
        height,
        spp,
        aov: aovs[0],
        threads: args.threads,
    };
    let bar = progress_bar(!args.quiet);
    let cpu_before = process_cpu_seconds();
    let gave_up_before = rootray::implicit::solve::budget_exhausted();
    let progress = |done: usize, all: usize| {
        bar.set_length(all as u64);
        bar.set_position(done as u64);
    };
    let rendered = if format == ImageFormat::Exr {
        render_layers(scene, accel.as_ref(), &req, window, &aovs, &progress)
            .map(|(layers, stats)| (Picture::Layers(layers), stats))
    } else {
        render_window(scene, accel.as_ref(), &req, window, &progress)
            .map(|(film, stats)| (Picture::Film(film), stats))
    };
    // The render's CPU time ends here: encoding the file is not rendering.
    let render_cpu = cpu_before.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    let gave_up = rootray::implicit::solve::budget_exhausted() - gave_up_before;
    bar.finish_and_clear();
    let (picture, stats) = rendered?;
    let bytes = match picture {
        Picture::Layers(layers) => {
            rootray::render::exr::encode(&layers, &info).map_err(|source| FilmError::Exr {
                path: target.shown(),
                source,
            })?
        }
        Picture::Film(film) => match format {
            ImageFormat::Jpeg => film.encode_jpeg(target.path())?,
            _ => film.encode_png(args.bit_depth, Some(&info), target.path())?,
        },
    };
    target.write(&bytes)?;
    if !args.quiet {
        let cpu = render_cpu.map_or(String::new(), |c| format!(" ({c:.3} CPU-s)"));
        let peak = peak_memory_bytes().map_or(String::new(), |b| {
            format!(", peak memory {:.1} MiB", b as f64 / (1u64 << 20) as f64)
        });
        let part = if window == PixelBounds::full(width, height) {
            String::new()
        } else {
            format!(" (pixels {window})")
        };
        eprintln!(
            "{}: {width}x{height}{part}, {spp} spp, {} backend, {} threads: parse {:.3} s, load {:.3} s, build {:.3} s, render {:.3} s{cpu}, {} rays ({} primary, {} shadow, {} reflection, {} refraction), {:.2} Mrays/s{peak}",
            target.shown(),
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
            stats.rays.refraction,
            stats.rays_per_second() / 1e6
        );
    }
    if let (Some(cost), false) = (stats.cost, args.quiet) {
        let scale = if format == ImageFormat::Exr {
            String::new()
        } else {
            format!("; heat scale: black = 0, white = {} units", cost.max)
        };
        eprintln!(
            "cost: {} work units in all, {} at most per pixel, {:.1} per pixel on average (probe BVH built in {:.3} s){scale}",
            cost.total,
            cost.max,
            cost.total as f64 / window.area().max(1) as f64,
            cost.probe_build.as_secs_f64()
        );
    }
    if args.json {
        let mut summary = serde_json::json!({
            "scene": args.scene.display().to_string(),
            "output": target.shown(),
            "width": width,
            "height": height,
            "spp": spp,
            "aov": aovs.iter().map(|a| a.name()).collect::<Vec<_>>(),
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
                "refraction": stats.rays.refraction,
                "per_second": stats.rays_per_second(),
            },
            "peak_memory_bytes": peak_memory_bytes(),
            "implicit_budget_exhausted": gave_up,
        });
        if let Some(c) = stats.cost {
            summary["cost"] = serde_json::json!({
                "unit": "primitive tests plus search steps along the pixel's centre ray",
                "total": c.total,
                "max_per_pixel": c.max,
                "probe_build_seconds": c.probe_build.as_secs_f64(),
            });
        }
        super::json::print(&summary);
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
