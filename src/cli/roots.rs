//! `rootray roots`: solve user polynomials, one per line, and
//! `rootray bench roots`: the root finders' run time against error.

use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};

use super::plot::{scatter, Axes, Point, Series};
use super::roots_input::{run_roots_cli, RootsInputError};
use super::CliError;
use rootray::bench::roots::{BenchReport, Method, ParetoPoint};
use rootray::poly::{SolveMode, Solver};

#[derive(clap::Args, Debug, Clone)]
pub struct RootsArgs {
    /// Polynomial file (one per line: coefficients, constant term first); stdin when absent.
    pub input: Option<PathBuf>,
    #[arg(long, default_value = "auto", value_parser = parse_solver)]
    pub solver: Solver,
    /// The search interval [T0, T1].
    #[arg(long, num_args = 2, value_names = ["T0", "T1"], allow_hyphen_values = true, default_values_t = [f64::NEG_INFINITY, f64::INFINITY])]
    pub interval: Vec<f64>,
    #[arg(long, default_value = "all", value_parser = parse_mode)]
    pub mode: SolveMode,
}

fn parse_solver(s: &str) -> Result<Solver, String> {
    s.parse()
}

fn parse_mode(s: &str) -> Result<SolveMode, String> {
    s.parse()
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
            )
            .map_err(|e| located(path, e))
        }
        None => run_roots_cli(
            std::io::stdin().lock(),
            stdout.lock(),
            args.solver,
            interval,
            args.mode,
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
pub struct BenchRootsArgs {
    /// Fewer cases and shorter timings (seconds instead of minutes).
    #[arg(long)]
    pub quick: bool,
    /// Where to write the Pareto plot (SVG).
    #[arg(long, default_value = "docs/roots-pareto.svg")]
    pub plot: PathBuf,
}

pub fn bench(args: &BenchRootsArgs) -> Result<(), CliError> {
    let report = rootray::bench::roots::run_roots_bench(args.quick);
    let mut out = std::io::stdout().lock();
    let io = |e: std::io::Error| CliError::Io(e.to_string());
    writeln!(out, "{}", report.table_markdown()).map_err(io)?;
    writeln!(out, "{}", report.comparison_markdown()).map_err(io)?;
    writeln!(out, "{}", report.pareto_markdown()).map_err(io)?;
    write_svg(&report, &args.plot)
        .map_err(|e| CliError::Io(format!("{}: {e}", args.plot.display())))?;
    writeln!(out, "plot: {}", args.plot.display()).map_err(io)?;
    Ok(())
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
