//! `rootray roots`: solve user polynomials, one per line, and
//! `rootray bench roots`: the root finders' run time against error.

use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};

use super::plot::{scatter, Axes, Point, Series};
use super::roots_input::{run_roots_cli, RootsInputError};
use super::CliError;
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use rootray::bench::roots::{BenchReport, Method, ParetoPoint};
use rootray::poly::{SolveMode, Solver};

#[derive(clap::Args, Debug, Clone)]
#[command(
    after_help = "Input: one polynomial per line, its coefficients constant term first, \
separated by spaces; blank lines and `#` comments are skipped. Output: the real roots of each \
line in the interval, ascending, one line per polynomial (empty when none).\n\n\
Example: (t - 1)(t - 2)(t - 3) = -6 + 11 t - 6 t^2 + t^3:\n  \
echo '-6 11 -6 1' | rootray roots\n  \
echo '-6 11 -6 1' | rootray roots --solver sturm --interval 1.5 10 --mode first"
)]
pub struct RootsArgs {
    /// Polynomial file (one per line: coefficients, constant term first); stdin when absent.
    pub input: Option<PathBuf>,
    /// The root finder (auto picks one by degree and conditioning).
    #[arg(long, default_value = "auto", value_parser = solver_parser())]
    pub solver: Solver,
    /// The search interval [T0, T1] (default: the whole real line).
    #[arg(long, num_args = 2, value_names = ["T0", "T1"], allow_hyphen_values = true, default_values_t = [f64::NEG_INFINITY, f64::INFINITY])]
    pub interval: Vec<f64>,
    /// Every root in the interval, or only the smallest (what a ray needs).
    #[arg(long, default_value = "all", value_parser = mode_parser())]
    pub mode: SolveMode,
    /// One JSON object per polynomial on stdout (JSON Lines): line,
    /// coefficients, solver, roots.
    #[arg(long)]
    pub json: bool,
}

/// `--solver`: every root finder by name, listed in `--help`.
fn solver_parser() -> impl TypedValueParser<Value = Solver> {
    PossibleValuesParser::new(Solver::ALL.iter().map(|s| PossibleValue::new(s.name())))
        .try_map(|s| s.parse::<Solver>())
}

fn mode_parser() -> impl TypedValueParser<Value = SolveMode> {
    PossibleValuesParser::new([
        PossibleValue::new("all").help("every real root in the interval, ascending"),
        PossibleValue::new("first").help("the smallest root in the interval only"),
    ])
    .try_map(|s| s.parse::<SolveMode>())
}

pub fn run(args: &RootsArgs) -> Result<(), CliError> {
    let interval = (args.interval[0], args.interval[1]);
    let stdout = std::io::stdout();
    let result = match &args.input {
        Some(path) => {
            let file = std::fs::File::open(path)
                .map_err(|e| CliError::BadInput(format!("{}: {e}", path.display())))?;
            run_roots_cli(
                BufReader::new(file),
                stdout.lock(),
                args.solver,
                interval,
                args.mode,
                args.json,
            )
            .map_err(|e| located(path, e))
        }
        None => run_roots_cli(
            std::io::stdin().lock(),
            stdout.lock(),
            args.solver,
            interval,
            args.mode,
            args.json,
        )
        .map_err(|e| located(Path::new("<stdin>"), e)),
    };
    result
}

fn located(path: &Path, e: RootsInputError) -> CliError {
    match e {
        RootsInputError::Io(io) => CliError::Io(format!("{}: {io}", path.display())),
        other => CliError::BadInput(format!("{}: {other}", path.display())),
    }
}

#[derive(clap::Args, Debug, Clone)]
#[command(after_help = "Examples:\n  rootray bench roots --quick\n  \
    rootray bench roots -o target/roots   # writes target/roots/roots-pareto.svg")]
pub struct BenchRootsArgs {
    /// Fewer cases and shorter timings (seconds instead of minutes).
    #[arg(long)]
    pub quick: bool,
    /// Directory for the Pareto plot, DIR/roots-pareto.svg (created if
    /// missing; checked writable before the sweep). Without it (or --plot)
    /// only the tables are printed.
    #[arg(short, long, value_name = "DIR", conflicts_with = "plot")]
    pub output: Option<PathBuf>,
    /// The Pareto plot's file (SVG) instead of DIR/roots-pareto.svg.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Print the rows and the Pareto points as JSON on stdout instead of
    /// the markdown tables.
    #[arg(long)]
    pub json: bool,
}

/// Where the plot goes, checked before minutes of measuring: the directory
/// writable, the file absent or a regular file.
fn plot_path(args: &BenchRootsArgs) -> Result<Option<PathBuf>, CliError> {
    let path = match (&args.output, &args.plot) {
        (Some(dir), _) => {
            super::bvh::check_writable(dir)?;
            dir.join("roots-pareto.svg")
        }
        (None, Some(file)) => file.clone(),
        (None, None) => return Ok(None),
    };
    rootray::render::output::check(&path)
        .map_err(|e| CliError::Io(format!("cannot write the plot: {e}")))?;
    Ok(Some(path))
}

pub fn bench(args: &BenchRootsArgs) -> Result<(), CliError> {
    let plot = plot_path(args)?;
    let report = rootray::bench::roots::run_roots_bench(args.quick);
    let mut out = std::io::stdout().lock();
    let io = |e: std::io::Error| CliError::Io(e.to_string());
    if let Some(plot) = &plot {
        write_svg(&report, plot).map_err(|e| CliError::Io(format!("{}: {e}", plot.display())))?;
    }
    if args.json {
        return writeln!(out, "{}", bench_json(&report, plot.as_deref())).map_err(io);
    }
    writeln!(out, "{}", report.table_markdown()).map_err(io)?;
    writeln!(out, "{}", report.comparison_markdown()).map_err(io)?;
    writeln!(out, "{}", report.pareto_markdown()).map_err(io)?;
    if let Some(plot) = plot {
        writeln!(out, "plot: {}", plot.display()).map_err(io)?;
    }
    Ok(())
}

fn bench_json(report: &BenchReport, plot: Option<&Path>) -> serde_json::Value {
    use super::json::number;
    let rows: Vec<serde_json::Value> = report
        .rows
        .iter()
        .map(|r| {
            serde_json::json!({
                "method": r.method,
                "degree": r.degree,
                "suite": r.suite,
                "mode": format!("{:?}", r.mode).to_lowercase(),
                "ns_per_solve": number(r.ns_per_solve),
                "median_err": number(r.median_err),
                "max_err": number(r.max_err),
                "missed_per_million": number(r.missed_per_million),
                "spurious_per_million": number(r.spurious_per_million),
                "cases": r.cases,
                "well_conditioned": r.well_conditioned,
            })
        })
        .collect();
    let pareto: Vec<serde_json::Value> = report
        .pareto()
        .iter()
        .map(|p| {
            serde_json::json!({
                "method": p.method,
                "degree": p.degree,
                "mean_ns": number(p.mean_ns),
                "p99_err": number(p.p99_err),
                "median_err": number(p.median_err),
                "pareto": p.pareto,
            })
        })
        .collect();
    serde_json::json!({
        "quick": report.quick,
        "rows": rows,
        "pareto": pareto,
        "plot": plot.map(|p| p.display().to_string()),
    })
}

/// Scatter plot (SVG) of mean time against p99 error, one colour per
/// method, each point labelled with its degree.
fn write_svg(report: &BenchReport, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let pts = report.pareto();
    // Auto last and as a ring, so it stays visible on top of the solver
    // it delegates to.
    let mut methods: Vec<String> = Method::all().iter().map(Method::name).collect();
    methods.rotate_left(1);
    let series: Vec<Series> = methods
        .iter()
        .map(|m| Series {
            name: m.clone(),
            ring: m == "auto",
            points: pts
                .iter()
                .filter(|p: &&ParetoPoint| &p.method == m)
                .map(|p| Point {
                    x: p.mean_ns,
                    y: p.p99_err,
                    label: p.degree.to_string(),
                })
                .collect(),
        })
        .collect();
    let axes = Axes {
        title: "Root finders: time vs. p99 relative error (label = degree)",
        x: "mean ns per solve",
        y: "p99 relative error, well-conditioned suites",
    };
    scatter(path, &axes, &series)
}
