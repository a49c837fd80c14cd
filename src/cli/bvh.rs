//! `rootray bench bvh [SCENE...] [-o DIR]`: the acceleration structures
//! under every build setting (`rootray::bench::bvh`), written to DIR as
//! markdown, CSV and one plot (SVG) per scene.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::plot::{scatter, Axes, Point, Series};
use super::usage::process_cpu_seconds;
use super::{backend_parser, CliError};
use rootray::accel::Backend;
use rootray::bench::bvh::scenes::{default_specs, SceneSpec};
use rootray::bench::bvh::{run_scene, BvhBenchConfig, BvhReport, Candidate, Clocks, SceneResult};

#[derive(clap::Args, Debug, Clone)]
pub struct BenchBvhArgs {
    /// Scene files, bare .obj/.gltf/.glb files (framed by a default camera)
    /// or `builtin:terrain-1m`. Default: assets/bunny.obj,
    /// assets/assimp/glb/2CylinderEngine.glb (scripts/fetch-assets.sh),
    /// builtin:terrain-1m and scenes/quadrics.kdl; missing assets are skipped.
    pub scenes: Vec<String>,
    /// Directory for bvh.md, bvh.csv, bvh-raw.csv and bvh-SCENE.svg
    /// (created if missing; checked writable before anything runs).
    #[arg(short, long, default_value = "target/bench-bvh")]
    pub output: PathBuf,
    /// Primary rays: one per pixel of this image.
    #[arg(long, default_value_t = 320)]
    pub width: u32,
    /// Height of that image, in pixels.
    #[arg(long, default_value_t = 240)]
    pub height: u32,
    /// Timed passes over each ray set; the fastest is kept.
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
    /// Only this backend's settings.
    #[arg(long, value_parser = backend_parser())]
    pub backend: Option<Backend>,
    /// Skip the raw library traversals.
    #[arg(long)]
    pub no_raw: bool,
    /// No progress lines.
    #[arg(short, long)]
    pub quiet: bool,
    /// Print the results on stdout as JSON (the rows of bvh.csv and
    /// bvh-raw.csv) instead of markdown; the files are written as ever.
    #[arg(long)]
    pub json: bool,
}

/// Creates `dir` and writes and removes a probe file in it, so an
/// unwritable directory fails before minutes of measuring.
pub(super) fn check_writable(dir: &Path) -> Result<(), CliError> {
    let fail = |e: std::io::Error| {
        CliError::Io(format!(
            "{}: cannot write the results here: {e}",
            dir.display()
        ))
    };
    std::fs::create_dir_all(dir).map_err(fail)?;
    let probe = dir.join(".rootray-bench-bvh-probe");
    std::fs::write(&probe, b"").map_err(fail)?;
    std::fs::remove_file(&probe).map_err(fail)
}

/// The scenes to run: those named (each must exist), or the default set
/// without its missing assets.
fn specs(args: &BenchBvhArgs, quiet: bool) -> Result<Vec<SceneSpec>, CliError> {
    if args.scenes.is_empty() {
        let mut v = Vec::new();
        for s in default_specs() {
            match s.path() {
                Some(p) if !p.exists() => {
                    if !quiet {
                        eprintln!(
                            "skipping {}: {} not found (scripts/fetch-assets.sh fetches the assets; \
                             run from the repository)",
                            s.name(),
                            p.display()
                        );
                    }
                }
                _ => v.push(s),
            }
        }
        return Ok(v);
    }
    args.scenes
        .iter()
        .map(|s| {
            let spec = SceneSpec::parse(s).map_err(|e| CliError::BadInput(e.to_string()))?;
            match spec.path() {
                Some(p) if !p.exists() => Err(CliError::BadInput(format!(
                    "{}: no such scene or mesh file",
                    p.display()
                ))),
                _ => Ok(spec),
            }
        })
        .collect()
}

pub fn run(args: &BenchBvhArgs) -> Result<(), CliError> {
    let dir = &args.output;
    check_writable(dir)?;
    let quiet = args.quiet;
    let specs = specs(args, quiet)?;
    if specs.is_empty() {
        return Err(CliError::BadInput("no scenes to measure".into()));
    }
    let cfg = BvhBenchConfig {
        width: args.width,
        height: args.height,
        repeats: args.repeats,
        candidates: Candidate::all()
            .into_iter()
            .filter(|c| args.backend.is_none_or(|b| c.backend == b))
            .collect(),
        raw: !args.no_raw,
    };
    // Without a CPU clock the wall clock is the best there is.
    let start = std::time::Instant::now();
    let cpu = || process_cpu_seconds().unwrap_or_else(|| start.elapsed().as_secs_f64());
    let clocks = Clocks { one: &cpu };
    let mut scenes = Vec::new();
    for spec in &specs {
        let scene = spec.load().map_err(|e| CliError::BadInput(e.to_string()))?;
        let result = run_scene(&spec.name(), &scene, &cfg, &clocks, &|step| {
            if !quiet {
                eprintln!("{step}");
            }
        })
        .map_err(|e| CliError::Io(e.to_string()))?;
        scenes.push(result);
    }
    let report = BvhReport {
        scenes,
        threads: rayon::current_num_threads(),
        reference: Candidate::reference(),
    };
    let io = |p: &Path, e: &dyn std::fmt::Display| CliError::Io(format!("{}: {e}", p.display()));
    let write = |name: &str, text: String| {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| io(&p, &e))
    };
    let markdown = format!("{}\n{}", machine_line(), report.markdown());
    write("bvh.md", markdown.clone())?;
    write("bvh.csv", report.table().csv())?;
    write("bvh-raw.csv", report.raw_table().csv())?;
    for s in &report.scenes {
        let svg = dir.join(format!("bvh-{}.svg", file_safe(&s.name)));
        write_svg(s, &svg).map_err(|e| io(&svg, &e))?;
    }
    let mut out = std::io::stdout().lock();
    let text = if args.json {
        serde_json::json!({
            "threads": report.threads,
            "width": args.width,
            "height": args.height,
            "repeats": args.repeats,
            "cross_check_passed": report.cross_check_passed(),
            "settings": super::json::table(&report.table()),
            "raw": super::json::table(&report.raw_table()),
            "written": dir.display().to_string(),
        })
        .to_string()
    } else {
        markdown
    };
    writeln!(out, "{text}")
        .and_then(|_| {
            if args.json {
                return Ok(());
            }
            writeln!(
                out,
                "written: {}/bvh.{{md,csv}}, bvh-raw.csv, bvh-*.svg",
                dir.display()
            )
        })
        .map_err(|e| CliError::Io(e.to_string()))?;
    if report.cross_check_passed() {
        Ok(())
    } else {
        Err(CliError::Io(
            "hit cross-check failed: a setting that promises the reference's hits differs (see bvh.md)"
                .into(),
        ))
    }
}

fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// CPU model, cores and the UTC date, for the results' header.
fn machine_line() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!(
        "Machine: {model}, {cores} hardware threads; date {} (UTC).\n",
        utc_date()
    )
}

/// Today's date from the system clock (days since 1970 to the civil
/// calendar: Howard Hinnant's `civil_from_days`).
fn utc_date() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let z = secs.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

/// Build time against primary rays per second on one thread, one colour
/// per family (the renderer's and the raw library's), the quality or
/// preset by each point.
fn write_svg(scene: &SceneResult, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let mut names: Vec<String> = Vec::new();
    let mut series: Vec<Series> = Vec::new();
    let mut add = |name: String, x: f64, y: f64, label: &str| {
        let k = match names.iter().position(|n| *n == name) {
            Some(k) => k,
            None => {
                names.push(name.clone());
                series.push(Series {
                    name,
                    points: Vec::new(),
                    ring: false,
                });
                series.len() - 1
            }
        };
        series[k].points.push(Point {
            x,
            y,
            label: label.to_string(),
        });
    };
    for m in &scene.measurements {
        let c = &m.candidate;
        add(
            c.family().to_string(),
            m.build_seconds * 1e3,
            m.rates[0].one * 1e-6,
            c.setting(),
        );
        if let Some(raw) = &m.raw {
            add(
                format!("raw {}", c.family()),
                raw.build_seconds * 1e3,
                raw.rates[0].one * 1e-6,
                c.setting(),
            );
        }
    }
    let title = format!(
        "{}: build time against primary rays per second, one thread",
        scene.name
    );
    let axes = Axes {
        title: &title,
        x: "build ms",
        y: "primary Mrays/s, one thread",
    };
    scatter(path, &axes, &series)
}
