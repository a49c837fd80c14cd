//! `rootray generate forest`: parameters from a preset and the flags, the
//! forest written by the library, a summary printed.

use std::path::PathBuf;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use rootray::generate::forest::{self, ForestParams, GenerateError, TerrainGenerator};

use super::CliError;

/// A named parameter set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Preset {
    /// 61 plants, about 1.1 M unique triangles, 4,000 instances, about
    /// 19.5 M instanced triangles (one terrain).
    SeedForest,
    /// The seed forest's plants on 64 x 64 tiles: 1.02e11 instanced
    /// triangles, written flat and nested.
    MoanaPlus,
}

#[derive(clap::Args, Debug, Clone)]
pub struct ForestArgs {
    /// Output directory (created): the scene(s) and meshes/.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Start from a preset; other flags override it.
    #[arg(long, value_enum)]
    pub preset: Option<Preset>,
    /// Unique plants.
    #[arg(long)]
    pub plants: Option<usize>,
    /// Plant instances (per tile when tiled).
    #[arg(long)]
    pub instances: Option<u64>,
    /// Seed of the plants and their placement.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Terrain generator.
    #[arg(long, value_parser = terrain_parser())]
    pub terrain: Option<TerrainGenerator>,
    /// Terrain (or tile) side in metres.
    #[arg(long)]
    pub extent: Option<f64>,
    /// Terrain height scale in metres.
    #[arg(long)]
    pub relief: Option<f64>,
    /// Terrain cells per side.
    #[arg(long)]
    pub resolution: Option<u32>,
    /// Tiles per side (even; 0 = one terrain): writes forest-flat.kdl and
    /// forest-nested.kdl.
    #[arg(long)]
    pub tiles: Option<u32>,
    /// Aim for this many unique triangles in all.
    #[arg(long)]
    pub unique_triangles: Option<u64>,
    /// Aim for this many instanced triangles per tile.
    #[arg(long)]
    pub instanced_triangles: Option<u64>,
}

fn terrain_parser() -> impl TypedValueParser<Value = TerrainGenerator> {
    PossibleValuesParser::new(
        TerrainGenerator::ALL
            .iter()
            .map(|g| PossibleValue::new(g.name())),
    )
    .try_map(|s| s.parse::<TerrainGenerator>())
}

pub fn forest(args: &ForestArgs) -> Result<(), CliError> {
    let mut p = match args.preset {
        None => ForestParams::default_forest(),
        Some(Preset::SeedForest) => ForestParams::seed_forest(),
        Some(Preset::MoanaPlus) => ForestParams::moana_plus(),
    };
    p.plants = args.plants.unwrap_or(p.plants);
    p.instances = args.instances.unwrap_or(p.instances);
    p.seed = args.seed.unwrap_or(p.seed);
    p.tiles = args.tiles.unwrap_or(p.tiles);
    p.terrain.generator = args.terrain.unwrap_or(p.terrain.generator);
    p.terrain.extent = args.extent.unwrap_or(p.terrain.extent);
    p.terrain.height = args.relief.unwrap_or(p.terrain.height);
    p.terrain.resolution = args.resolution.unwrap_or(p.terrain.resolution);
    if args.unique_triangles.is_some() {
        p.unique_triangles = args.unique_triangles;
    }
    if args.instanced_triangles.is_some() {
        p.instanced_triangles = args.instanced_triangles;
    }
    let f = forest::generate(&p, &args.output)?;
    for s in &f.scenes {
        println!("wrote {}", s.display());
    }
    println!(
        "{} plants, {} unique triangles; {} instances, {} instanced triangles",
        f.plants.len(),
        f.unique_triangles,
        f.instances,
        f.instanced_triangles
    );
    Ok(())
}

impl From<GenerateError> for CliError {
    fn from(e: GenerateError) -> Self {
        match e {
            GenerateError::BadParams(m) => CliError::BadInput(m),
            GenerateError::Io(..) => CliError::Io(e.to_string()),
        }
    }
}
