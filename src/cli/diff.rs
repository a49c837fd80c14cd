//! `rootray diff A B [-o heat.png] [--json] [--tolerance T]`: how two
//! images differ (`rootray::render::compare`). Exit 0 within the tolerance,
//! 1 beyond it, 2 when they cannot be compared.

use std::path::{Path, PathBuf};

use super::json::number;
use super::CliError;
use rootray::render::compare::{difference, heat_png, load, CompareError, Difference};

#[derive(clap::Args, Debug, Clone)]
#[command(after_help = "Examples:\n  rootray diff a.png b.png\n  \
    rootray diff reference.exr test.exr --tolerance 0.002 -o heat.png --json")]
pub struct DiffArgs {
    /// The first image (PNG, 8 or 16 bit, or OpenEXR); the heat image shows
    /// its brightness where the two agree.
    pub a: PathBuf,
    /// The second image, of the same size, channels and (EXR) layers.
    pub b: PathBuf,
    /// Write a false-colour difference image (PNG): dimmed where within the
    /// tolerance, blue to red by error beyond it. Further EXR layers go to
    /// OUT-LAYER.png.
    #[arg(short, long, value_name = "OUT.png")]
    pub output: Option<PathBuf>,
    /// Largest sample difference still counted as equal, as a fraction of
    /// full scale (1/255 = 0.0039 is one 8-bit level).
    #[arg(short, long, default_value_t = 0.0, value_name = "T")]
    pub tolerance: f64,
    /// Print the figures as JSON on stdout instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Whether the images were within the tolerance.
pub fn run(args: &DiffArgs) -> Result<bool, CliError> {
    let a = load(&args.a)?;
    let b = load(&args.b)?;
    let diffs = difference(&a, &b, args.tolerance)?;
    if let Some(out) = &args.output {
        for (k, (d, layer)) in diffs.iter().zip(&a.layers).enumerate() {
            let path = if k == 0 {
                out.clone()
            } else {
                layer_path(out, &d.layer)
            };
            heat_png(d, layer, &path)?;
        }
    }
    let within = diffs.iter().all(Difference::within_tolerance);
    if args.json {
        let v = serde_json::json!({
            "a": args.a.display().to_string(),
            "b": args.b.display().to_string(),
            "tolerance": args.tolerance,
            "within_tolerance": within,
            "heat_image": args.output.as_ref().map(|p| p.display().to_string()),
            "layers": diffs.iter().map(layer_json).collect::<Vec<_>>(),
        });
        println!("{v:#}");
    } else {
        for d in &diffs {
            let name = if d.layer.is_empty() {
                String::new()
            } else {
                format!("{}: ", d.layer)
            };
            println!(
                "{name}{}x{}: RMSE {:.6e}, PSNR {}, max error {:.6e}, {} of {} pixels differ beyond {}",
                d.width,
                d.height,
                d.rmse,
                psnr_text(d.psnr_db),
                d.max_error,
                d.differing_pixels,
                d.pixels(),
                d.tolerance
            );
        }
    }
    Ok(within)
}

/// JSON has no infinity: an exact match's PSNR is `null`, an infinite
/// error the string "inf".
fn layer_json(d: &Difference) -> serde_json::Value {
    serde_json::json!({
        "layer": d.layer,
        "width": d.width,
        "height": d.height,
        "rmse": number(d.rmse),
        "psnr_db": if d.psnr_db.is_infinite() { serde_json::Value::Null } else { number(d.psnr_db) },
        "max_error": number(d.max_error),
        "differing_pixels": d.differing_pixels,
        "pixels": d.pixels(),
    })
}

fn psnr_text(p: f64) -> String {
    if p.is_infinite() {
        "inf dB (identical)".into()
    } else {
        format!("{p:.2} dB")
    }
}

/// `heat.png` and layer `depth` -> `heat-depth.png` (characters a file
/// name should not hold replaced by `_`).
fn layer_path(out: &Path, layer: &str) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let safe: String = layer
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    out.with_file_name(format!("{stem}-{safe}.png"))
}

impl From<CompareError> for CliError {
    fn from(e: CompareError) -> Self {
        CliError::Compare(e)
    }
}
