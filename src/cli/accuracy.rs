//! `rootray bench accuracy [SCENE...] [-o DIR]`: every scene under the
//! matrix of settings of `rootray::bench::accuracy`, written to DIR as
//! markdown, CSV and a Pareto plot (SVG).

use std::io::Write;
use std::path::{Path, PathBuf};

use super::plot::{scatter, Axes, Point, Series};
use super::usage::process_cpu_seconds;
use super::{backend_parser, CliError};
use rootray::accel::Backend;
use rootray::bench::accuracy::{
    run, AccuracyConfig, AccuracyReport, Against, AS_WRITTEN, REFERENCE,
};

#[derive(clap::Args, Debug, Clone)]
pub struct BenchAccuracyArgs {
    /// Scenes to measure (default: every scenes/*.kdl).
    pub scenes: Vec<PathBuf>,
    /// Directory for accuracy.md, accuracy.csv, accuracy-summary.csv and
    /// accuracy.svg (created if missing).
    #[arg(short, long, default_value = "target/accuracy")]
    pub output: PathBuf,
    /// Image width of every render, in pixels.
    #[arg(long, default_value_t = 160)]
    pub width: u32,
    /// Image height of every render, in pixels.
    #[arg(long, default_value_t = 120)]
    pub height: u32,
    /// Timed renders per setting; the least CPU time is kept.
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
    /// The acceleration backend the renders run on.
    #[arg(long, default_value_t = Backend::default_available(), value_parser = backend_parser())]
    pub backend: Backend,
    /// No progress lines.
    #[arg(short, long)]
    pub quiet: bool,
    /// Print the results on stdout as JSON (the rows of accuracy-summary.csv
    /// and accuracy.csv) instead of the markdown summary.
    #[arg(long)]
    pub json: bool,
}

/// `scenes/*.kdl` in the working directory, sorted.
fn shipped_scenes() -> Result<Vec<PathBuf>, CliError> {
    let dir = Path::new("scenes");
    let read = std::fs::read_dir(dir).map_err(|e| {
        CliError::BadInput(format!(
            "no scenes given and {}: {e} (name the scenes, or run from the repository)",
            dir.display()
        ))
    })?;
    let mut v: Vec<PathBuf> = read
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "kdl"))
        .collect();
    v.sort();
    Ok(v)
}

pub fn run_bench(args: &BenchAccuracyArgs) -> Result<(), CliError> {
    let scenes = if args.scenes.is_empty() {
        shipped_scenes()?
    } else {
        args.scenes.clone()
    };
    let cfg = AccuracyConfig {
        width: args.width,
        height: args.height,
        repeats: args.repeats,
        backend: args.backend,
    };
    // Without a CPU clock the wall clock is the best there is (one thread:
    // it over-counts by what other processes take of the core).
    let start = std::time::Instant::now();
    let clock = || process_cpu_seconds().unwrap_or_else(|| start.elapsed().as_secs_f64());
    let quiet = args.quiet;
    let report = run(&scenes, &cfg, &clock, &|scene, setting| {
        if !quiet {
            eprintln!("{scene}: {setting}");
        }
    })?;
    let dir = &args.output;
    let io = |p: &Path, e: &dyn std::fmt::Display| CliError::Io(format!("{}: {e}", p.display()));
    std::fs::create_dir_all(dir).map_err(|e| io(dir, &e))?;
    let write = |name: &str, text: String| {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| io(&p, &e))
    };
    write("accuracy.md", report.markdown())?;
    write("accuracy.csv", report.rows_table().csv())?;
    write("accuracy-summary.csv", report.summary_table().csv())?;
    let svg = dir.join("accuracy.svg");
    write_svg(&report, &svg).map_err(|e| io(&svg, &e))?;
    let mut out = std::io::stdout().lock();
    if args.json {
        let v = serde_json::json!({
            "width": args.width,
            "height": args.height,
            "repeats": args.repeats,
            "backend": args.backend.to_string(),
            "summary": super::json::table(&report.summary_table()),
            "rows": super::json::table(&report.rows_table()),
            "written": dir.display().to_string(),
        });
        return writeln!(out, "{v}").map_err(|e| CliError::Io(e.to_string()));
    }
    writeln!(out, "{}", report.summary_table().markdown())
        .and_then(|_| {
            writeln!(
                out,
                "written: {}/accuracy.{{md,csv,svg}}, accuracy-summary.csv",
                dir.display()
            )
        })
        .map_err(|e| CliError::Io(e.to_string()))
}

/// Each setting over its scenes: time over the reference's against
/// the mean RMS error of the shaded image (in 8-bit levels), one colour
/// per key, the value by the point. An exact image sits on the floor line
/// (a tenth of the least error shown), which a log axis needs.
fn write_svg(report: &AccuracyReport, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let summary = report.summary();
    let least = summary
        .iter()
        .map(|s| s.rms_levels)
        .filter(|&e| e > 0.0)
        .fold(f64::INFINITY, f64::min);
    let floor = if least.is_finite() {
        least / 10.0
    } else {
        1e-3
    };
    let mut keys: Vec<(&str, Against)> = Vec::new();
    for s in &summary {
        if !keys.contains(&(s.key, s.against)) {
            keys.push((s.key, s.against));
        }
    }
    let series: Vec<Series> = keys
        .iter()
        .map(|&(key, against)| Series {
            name: match against {
                Against::Reference => key.to_string(),
                Against::Converged => format!("{key} (against 16 spp)"),
            },
            ring: key == AS_WRITTEN || key == REFERENCE,
            points: summary
                .iter()
                .filter(|s| s.key == key && s.against == against)
                .map(|s| Point {
                    x: s.time_ratio,
                    y: s.rms_levels.max(floor),
                    label: format!("{}{}", s.value, if s.pareto { " ★" } else { "" }),
                })
                .collect(),
        })
        .collect();
    let title = format!(
        "Renders {}x{}: time against error, per setting (★ Pareto within its key)",
        report.config_width, report.config_height
    );
    let axes = Axes {
        title: &title,
        x: "CPU time / reference (1 spp) or / as written at 1 spp (sample counts); geometric mean",
        y: "beauty RMS error, 8-bit levels (mean over scenes)",
    };
    scatter(path, &axes, &series)
}
