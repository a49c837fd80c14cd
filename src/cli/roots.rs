//! `rootray roots`: solve user polynomials, one per line, and
//! `rootray bench roots`: the root finders' run time against error.

use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};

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
    use plotters::prelude::*;
    let pts = report.pareto();
    let finite = |v: f64| v.is_finite() && v > 0.0;
    let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in pts.iter().filter(|p| finite(p.p99_err)) {
        xmin = xmin.min(p.mean_ns);
        xmax = xmax.max(p.mean_ns);
        ymin = ymin.min(p.p99_err);
        ymax = ymax.max(p.p99_err);
    }
    if xmin > xmax {
        (xmin, xmax, ymin, ymax) = (1.0, 10.0, 1e-16, 1.0);
    }
    let root = SVGBackend::new(path, (960, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Root finders: time vs. p99 relative error (label = degree)",
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(
            ((xmin * 0.7)..(xmax * 1.4)).log_scale(),
            ((ymin * 0.3).max(1e-18)..(ymax * 3.0)).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("mean ns per solve")
        .y_desc("p99 relative error, well-conditioned suites")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    // Auto last and as a ring, so it stays visible on top of the solver
    // it delegates to.
    let mut methods: Vec<String> = Method::all().iter().map(Method::name).collect();
    methods.rotate_left(1);
    for (i, m) in methods.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let ring = m == "auto";
        let mine: Vec<&ParetoPoint> = pts
            .iter()
            .filter(|p| &p.method == m && finite(p.p99_err))
            .collect();
        let style = if ring {
            BLACK.stroke_width(2)
        } else {
            color.filled()
        };
        chart
            .draw_series(mine.iter().map(|p| {
                EmptyElement::at((p.mean_ns, p.p99_err))
                    + Circle::new((0, 0), if ring { 7 } else { 4 }, style)
                    + Text::new(
                        format!("{}", p.degree),
                        (6, -6),
                        ("sans-serif", 11).into_font(),
                    )
            }))?
            .label(m.as_str())
            .legend(move |(x, y)| Circle::new((x, y), 4, style));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
