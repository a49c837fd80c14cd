//! The command line: a thin layer over the library. Every failure is a
//! [`CliError`]; bad input (scene, arguments, polynomial lines) exits with 2,
//! other failures (I/O, backend) with 1. Never a panic or a backtrace.

mod accuracy;
mod bvh;
mod check;
mod completions;
mod diff;
mod generate;
mod info;
mod json;
mod man;
mod merge;
mod plot;
mod render;
mod roots;
mod roots_input;
mod usage;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Parser, Subcommand};

use rootray::accel::{AccelError, Backend};
use rootray::bench::accuracy::AccuracyError;
use rootray::render::aov::Aov;
use rootray::render::driver::RenderError;
use rootray::render::film::FilmError;
use rootray::render::merge::MergeError;
use rootray::render::output::OutputError;
use rootray::scene::SceneError;

#[derive(Parser, Debug)]
#[command(
    name = "rootray",
    version,
    about = "A ray tracer for modelling beyond polygons"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene to a PNG, OpenEXR or JPEG file.
    Render(RenderArgs),
    /// Put tiles rendered apart (`render --tile I/N`, `--crop`) back into one
    /// image, checking that they fit together.
    Merge(merge::MergeArgs),
    /// Print primitive, mesh, triangle and instance counts, bounds, and the
    /// memory the scene takes, measured by building it.
    Info {
        /// The scene file (KDL, docs/scene-format.md).
        scene: PathBuf,
        /// The backend whose acceleration structure is built and measured.
        #[arg(long, default_value_t = Backend::default_available(), value_parser = backend_parser())]
        backend: Backend,
        /// Print the figures as one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Parse and validate a scene only.
    Check {
        /// The scene file (KDL, docs/scene-format.md).
        scene: PathBuf,
        /// Print the result as one JSON object on stdout (errors still go
        /// to stderr with exit code 2).
        #[arg(long)]
        json: bool,
    },
    /// Real roots of polynomials read one per line (coefficients, constant term first).
    Roots(roots::RootsArgs),
    /// Benchmarks with accuracy: run time against error.
    #[command(subcommand)]
    Bench(BenchCommand),
    /// Compare two images (PNG or EXR): RMSE, PSNR, largest error, pixels
    /// beyond a tolerance, a false-colour difference image. Exit 0 when
    /// within the tolerance, 1 beyond it, 2 when they cannot be compared.
    Diff(diff::DiffArgs),
    /// Print the completion script of a shell (bash, zsh, fish, elvish,
    /// powershell).
    Completions(completions::CompletionsArgs),
    /// Print the manual page (roff), or write one per subcommand.
    Man(man::ManArgs),
    /// Write a procedural scene and its meshes.
    #[command(subcommand)]
    Generate(GenerateCommand),
}

#[derive(Subcommand, Debug)]
pub enum GenerateCommand {
    /// Procedural plants (L-system trees, shrubs, ferns) instanced over a
    /// fractal terrain by `scatter`; tiled, also flat and nested.
    Forest(generate::ForestArgs),
}

#[derive(Subcommand, Debug)]
pub enum BenchCommand {
    /// Every root finder on every suite and degree: ns per solve, errors,
    /// missed and spurious roots, a Pareto table and plot.
    Roots(roots::BenchRootsArgs),
    /// Whole renders under a matrix of settings (solvers, normals, implicit
    /// method and budget, blob march, samples) against a robust reference:
    /// wrong pixels, depth, normal and image error against CPU time.
    Accuracy(accuracy::BenchAccuracyArgs),
    /// The acceleration structures under every build setting (Embree
    /// quality and robust flag, obvhs presets and layouts): build time,
    /// bytes, primary / shadow / incoherent rays per second on one and all
    /// threads, a hit cross-check, and the raw libraries beside the renderer.
    Bvh(bvh::BenchBvhArgs),
}

#[derive(clap::Args, Debug, Clone)]
pub struct RenderArgs {
    /// The scene file (KDL, docs/scene-format.md).
    pub scene: PathBuf,
    /// Output image, its format by extension: .png, .exr (linear beauty and
    /// AOV layers) or .jpg; `-` writes a PNG to standard output. With
    /// --frames, a run of `#` in the name is replaced by the frame number.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Image width in pixels (default: the scene's `settings`, else 640).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (default: the scene's `settings`, else 480).
    #[arg(long)]
    pub height: Option<u32>,
    /// Samples per pixel (stratified, fixed seed).
    #[arg(long)]
    pub spp: Option<u32>,
    /// The acceleration backend (both give the same pixels).
    #[arg(long, default_value_t = Backend::default_available(), value_parser = backend_parser())]
    pub backend: Backend,
    /// Render threads (0 = all cores; at most 1024).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=rootray::render::driver::MAX_THREADS as i64).map(usize::from))]
    pub threads: usize,
    /// What the image shows: one AOV in a PNG or JPEG (default color), a
    /// comma-separated list of layers in an EXR (default all).
    #[arg(long, value_delimiter = ',', value_parser = aov_parser())]
    pub aov: Vec<Aov>,
    /// Bits per PNG sample.
    #[arg(long, default_value_t = 8, value_parser = clap::builder::PossibleValuesParser::new(["8", "16"]).map(|s| s.parse::<u8>().unwrap_or(8)))]
    pub bit_depth: u8,
    /// Render only pixels X0..X1 x Y0..Y1 (half-open, like pbrt's
    /// --pixelbounds); the file holds the window (an EXR data window).
    #[arg(long, num_args = 4, value_names = ["X0", "Y0", "X1", "Y1"])]
    pub crop: Option<Vec<u32>>,
    /// Render tile I of N (0 <= I < N; N bands of rows of the image or of the
    /// crop window), for `rootray merge`.
    #[arg(long, value_name = "I/N")]
    pub tile: Option<String>,
    /// No progress bar and no closing line.
    #[arg(short, long)]
    pub quiet: bool,
    /// Render frames A..B (inclusive) of an animation, every STEP-th: frame
    /// n is the scene at time n / fps (settings `fps`), written to OUT with
    /// its `####` replaced by n (else to OUT_nnnn.EXT).
    #[arg(long, value_name = "A..B[:STEP]")]
    pub frames: Option<String>,
    /// Render the scene at scene time T seconds: `clock` in its expressions
    /// and keyframed values take that time (default 0).
    #[arg(
        long,
        value_name = "T",
        conflicts_with = "frames",
        allow_hyphen_values = true
    )]
    pub clock: Option<f64>,
    /// Refuse a scene whose estimated memory passes this many bytes (a
    /// number with an optional K, M, G or T suffix, powers of 1024);
    /// default three quarters of the machine's memory.
    #[arg(long, value_name = "BYTES", value_parser = parse_bytes)]
    pub memory_limit: Option<u64>,
    /// Print a JSON summary of each image on stdout (one object per line):
    /// settings, times per stage, rays by kind, peak memory, warnings.
    #[arg(long)]
    pub json: bool,
}

/// `512M`, `8G`, `1000000`: bytes, with binary suffixes.
fn parse_bytes(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let (digits, shift) = match t.char_indices().last() {
        Some((k, c)) if c.is_ascii_alphabetic() => {
            let shift = match c.to_ascii_uppercase() {
                'K' => 10,
                'M' => 20,
                'G' => 30,
                'T' => 40,
                _ => return Err(format!("`{s}`: the suffix is K, M, G or T")),
            };
            (&t[..k], shift)
        }
        _ => (t, 0),
    };
    let n: f64 = digits
        .parse()
        .map_err(|_| format!("`{s}`: expected a number of bytes such as 512M or 8G"))?;
    let bytes = n * (1u64 << shift) as f64;
    if !(bytes >= 1.0 && bytes < u64::MAX as f64) {
        return Err(format!("`{s}`: must be at least one byte"));
    }
    Ok(bytes as u64)
}

/// `--backend`: every backend (one this build lacks is refused with the
/// reason when the render starts).
fn backend_parser() -> impl TypedValueParser<Value = Backend> {
    PossibleValuesParser::new(Backend::ALL.iter().map(|b| PossibleValue::new(b.name())))
        .try_map(|s| s.parse::<Backend>())
}

/// `--aov`: every output, each with its description in `--help`.
fn aov_parser() -> impl TypedValueParser<Value = Aov> {
    PossibleValuesParser::new(
        Aov::ALL
            .iter()
            .map(|a| PossibleValue::new(a.name()).help(a.description())),
    )
    .try_map(|s| s.parse::<Aov>())
}

#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{0}")]
    Scene(#[from] SceneError),
    #[error("{0}")]
    Accel(#[from] AccelError),
    #[error("{0}")]
    Render(#[from] RenderError),
    #[error("{0}")]
    Film(#[from] FilmError),
    #[error("{0}")]
    Accuracy(#[from] AccuracyError),
    #[error("{0}")]
    Merge(#[from] MergeError),
    #[error("{0}")]
    Compare(rootray::render::compare::CompareError),
    #[error("{0}")]
    BadInput(String),
    /// `diff`: the images differ beyond the tolerance (reported already).
    #[error("the images differ beyond the tolerance")]
    Differ,
    #[error("{0}")]
    Io(String),
}

impl CliError {
    /// 2 for bad input (an output path naming something that is not a
    /// file among it), 1 for everything else (a missing output directory
    /// is an I/O failure).
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Scene(_)
            | CliError::Accuracy(
                AccuracyError::Scene(_) | AccuracyError::NoScenes | AccuracyError::Size(..),
            )
            | CliError::BadInput(_)
            | CliError::Compare(_)
            | CliError::Film(
                FilmError::Output(OutputError::NotAFile { .. } | OutputError::DanglingLink { .. })
                | FilmError::Format(_),
            )
            | CliError::Render(RenderError::DegenerateCamera | RenderError::TooManyThreads(_)) => 2,
            CliError::Merge(e) if e.is_bad_input() => 2,
            _ => 1,
        }
    }
}

pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Merge(args) => merge::run(&args),
        Command::Info {
            scene,
            backend,
            json,
        } => info::run(&scene, backend, json),
        Command::Check { scene, json } => check::run(&scene, json),
        Command::Roots(args) => roots::run(&args),
        Command::Bench(BenchCommand::Roots(args)) => roots::bench(&args),
        Command::Bench(BenchCommand::Accuracy(args)) => accuracy::run_bench(&args),
        Command::Diff(args) => match diff::run(&args)? {
            true => Ok(()),
            false => Err(CliError::Differ),
        },
        Command::Completions(args) => completions::run(&args),
        Command::Man(args) => man::run(&args),
        Command::Generate(GenerateCommand::Forest(args)) => generate::forest(&args),
        Command::Bench(BenchCommand::Bvh(args)) => bvh::run(&args),
    }
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help/version to stdout (exit 0) and usage errors to
            // stderr (exit 2).
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Differ) => ExitCode::from(1),
        Err(CliError::Scene(e)) => {
            // The file is read again for the snippet: the error carries its
            // position, not the text.
            let report = match std::fs::read_to_string(&e.file) {
                Ok(text) => e.with_snippet(&text),
                Err(_) => e.to_string(),
            };
            eprintln!("error: {report}");
            ExitCode::from(CliError::Scene(e).exit_code())
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// Every argument of every subcommand says what it is in `--help`.
    #[test]
    fn every_argument_is_described() {
        fn walk(cmd: &clap::Command, path: &str, missing: &mut Vec<String>) {
            for a in cmd.get_arguments() {
                let id = a.get_id().as_str();
                if id == "help" || id == "version" {
                    continue;
                }
                if a.get_help().is_none() && a.get_long_help().is_none() {
                    missing.push(format!("{path} {id}"));
                }
            }
            for sub in cmd.get_subcommands() {
                if sub.get_about().is_none() {
                    missing.push(format!("{path} {} (no about)", sub.get_name()));
                }
                walk(sub, &format!("{path} {}", sub.get_name()), missing);
            }
        }
        let mut missing = Vec::new();
        walk(&Cli::command(), "rootray", &mut missing);
        assert!(missing.is_empty(), "undescribed: {missing:?}");
    }

    /// The root finders and modes are listed in `roots --help`.
    #[test]
    fn roots_help_lists_solvers_modes_and_an_example() {
        let mut cmd = Cli::command();
        let help = cmd
            .find_subcommand_mut("roots")
            .unwrap()
            .render_long_help()
            .to_string();
        for v in [
            "auto",
            "analytic",
            "laguerre",
            "sturm",
            "yuksel",
            "first",
            "-6 11 -6 1",
        ] {
            assert!(help.contains(v), "`{v}` missing from:\n{help}");
        }
    }
}
