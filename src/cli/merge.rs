//! `rootray merge TILE... -o OUT`: tiles of `render --tile` / `--crop` back
//! into one image (see `rootray::render::merge` for the checks).

use std::path::PathBuf;

use super::render::Target;
use super::CliError;
use rootray::render::format::ImageFormat;
use rootray::render::merge::{merge, TileFile};

#[derive(clap::Args, Debug, Clone)]
pub struct MergeArgs {
    /// The tiles (PNG or OpenEXR files written by `rootray render`).
    #[arg(required = true)]
    pub tiles: Vec<PathBuf>,
    /// The merged image; its extension must name the tiles' format. `-`
    /// writes a PNG to standard output.
    #[arg(short, long)]
    pub output: PathBuf,
}

pub fn run(args: &MergeArgs) -> Result<(), CliError> {
    let target = Target::of(&args.output)?;
    let names: Vec<String> = args.tiles.iter().map(|p| p.display().to_string()).collect();
    let bytes = args
        .tiles
        .iter()
        .zip(&names)
        .map(|(p, name)| {
            std::fs::read(p).map_err(|e| CliError::Io(format!("cannot read {name}: {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let tiles: Vec<TileFile> = names
        .iter()
        .zip(&bytes)
        .map(|(name, bytes)| TileFile { name, bytes })
        .collect();
    let merged = merge(&tiles)?;
    let wanted = match &target {
        Target::Stdout => ImageFormat::Png,
        Target::File(_, f) => *f,
    };
    if wanted.name() != merged.format {
        return Err(CliError::BadInput(format!(
            "-o {}: the tiles are {} files; the merged image is written in their format",
            args.output.display(),
            merged.format
        )));
    }
    target.write(&merged.bytes)
}
