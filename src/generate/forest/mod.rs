//! `rootray generate forest`: a scene of procedural plants instanced over a
//! fractal terrain, from a seed.
//!
//! - [`species`]: a plant's parameters drawn from the seed (habit,
//!   branching angle and depth, leaf size and density, triangle budget);
//! - [`grow`]: the plant grammar, a parametric L-system, giving a skeleton;
//! - [`mesh`]: tubes and leaf rhombi from the skeleton, written as OBJ;
//! - [`mix`]: instances per plant, small plants more often than big ones;
//! - [`scene`]: the KDL text (`terrain`, `scatter`, and for a tiled forest
//!   a patch placed by `instance-array`s, flat or nested).
//!
//! The output is a function of the parameters: same seed, same bytes.

pub mod grow;
pub mod mesh;
pub mod mix;
pub mod plant;
pub mod scene;
pub mod species;
mod stream;

use std::path::{Path, PathBuf};

pub use plant::Plant;
pub use scene::Nesting;

/// Most unique triangles a forest may aim for: the meshes are built in
/// memory before they are written (about 100 bytes a triangle).
pub const MAX_UNIQUE: u64 = 200_000_000;

/// Why a forest was not written.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    #[error("{0}")]
    BadParams(String),
    #[error("cannot write `{path}`: {reason}", path = .0.display(), reason = .1)]
    Io(PathBuf, String),
}

/// The terrain generators of the `terrain` primitive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TerrainGenerator {
    DiamondSquare,
    ValueFbm,
    GradientFbm,
}

impl TerrainGenerator {
    pub const ALL: [TerrainGenerator; 3] = [
        TerrainGenerator::DiamondSquare,
        TerrainGenerator::ValueFbm,
        TerrainGenerator::GradientFbm,
    ];

    pub fn name(self) -> &'static str {
        match self {
            TerrainGenerator::DiamondSquare => "diamond-square",
            TerrainGenerator::ValueFbm => "value-fbm",
            TerrainGenerator::GradientFbm => "gradient-fbm",
        }
    }
}

impl std::str::FromStr for TerrainGenerator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|g| g.name() == s)
            .ok_or_else(|| format!("unknown terrain generator `{s}`"))
    }
}

/// The ground (or, tiled, one tile of it).
#[derive(Clone, Debug)]
pub struct TerrainParams {
    pub generator: TerrainGenerator,
    /// Cells per side (a power of two for diamond-square).
    pub resolution: u32,
    /// Side in metres.
    pub extent: f64,
    /// Height scale in metres.
    pub height: f64,
    pub roughness: f64,
    pub seed: u64,
}

#[derive(Clone, Debug)]
pub struct ForestParams {
    /// Unique plants.
    pub plants: usize,
    /// Plant instances (per patch when tiled).
    pub instances: u64,
    pub seed: u64,
    pub terrain: TerrainParams,
    /// Aim for this many unique triangles in all (scales every budget).
    pub unique_triangles: Option<u64>,
    /// Aim for this many instanced triangles per patch (fixes the mix);
    /// else every plant gets the same instanced triangles.
    pub instanced_triangles: Option<u64>,
    /// Tiles per side: 0 for a single terrain, else an even number, the
    /// patch placed `tiles²` times (flat and nested scenes).
    pub tiles: u32,
    /// Image size written to `settings`.
    pub width: u32,
    pub height: u32,
}

impl ForestParams {
    /// A small forest: the defaults of `generate forest`.
    pub fn default_forest() -> Self {
        Self {
            plants: 12,
            instances: 600,
            seed: 1,
            terrain: TerrainParams {
                generator: TerrainGenerator::DiamondSquare,
                resolution: 256,
                extent: 60.0,
                height: 4.0,
                roughness: 0.9,
                seed: 7,
            },
            unique_triangles: None,
            instanced_triangles: None,
            tiles: 0,
            width: 960,
            height: 540,
        }
    }

    /// The lecture's forest: 61 unique plants, about 1.1 M unique
    /// triangles, 4,000 instances, about 19.5 M instanced triangles.
    pub fn seed_forest() -> Self {
        Self {
            plants: 61,
            instances: 4000,
            unique_triangles: Some(1_100_000),
            instanced_triangles: Some(19_500_000),
            terrain: TerrainParams {
                resolution: 512,
                extent: 130.0,
                height: 6.0,
                ..Self::default_forest().terrain
            },
            ..Self::default_forest()
        }
    }

    /// More instanced triangles than Disney's Moana Island (8.2e10
    /// instanced quads): the seed forest's plants on 64 x 64 tiles of
    /// 200 m, each with 1,000 instances weighted toward the big trees
    /// (25 M instanced triangles a tile), 1.02e11 in all; 4.1 M plant
    /// instances when flat. A tile of the seed forest's own mix (4,000
    /// instances, 19.5 M triangles) would need 20.7 M flat instances for
    /// the same total.
    pub fn moana_plus() -> Self {
        Self {
            instances: 1000,
            instanced_triangles: Some(25_000_000),
            tiles: 64,
            terrain: TerrainParams {
                resolution: 256,
                extent: 200.0,
                height: 16.0,
                ..Self::default_forest().terrain
            },
            width: 960,
            height: 400,
            ..Self::seed_forest()
        }
    }

    fn check(&self) -> Result<(), GenerateError> {
        let bad = |m: String| Err(GenerateError::BadParams(m));
        if !(1..=1000).contains(&self.plants) {
            return bad(format!("--plants {}: 1 to 1000", self.plants));
        }
        if self.instances < self.plants as u64 || self.instances > 1 << 27 {
            return bad(format!(
                "--instances {}: at least one per plant ({}) and at most 2^27",
                self.instances, self.plants
            ));
        }
        if self.unique_triangles.is_some_and(|u| u > MAX_UNIQUE) {
            return bad(format!("--unique-triangles: at most {MAX_UNIQUE:e}"));
        }
        if self.tiles % 2 == 1 || self.tiles > 4096 {
            return bad(format!(
                "--tiles {}: 0 or an even number up to 4096",
                self.tiles
            ));
        }
        let t = &self.terrain;
        if !(t.extent > 0.0 && t.extent <= 1e6 && t.height >= 0.0 && t.height <= 1e4) {
            return bad("terrain extent in (0, 1e6] and height in [0, 1e4] metres".into());
        }
        if !(2..=8192).contains(&t.resolution)
            || (t.generator == TerrainGenerator::DiamondSquare && !t.resolution.is_power_of_two())
        {
            return bad(format!(
                "terrain resolution {}: 2 to 8192 (a power of two for diamond-square)",
                t.resolution
            ));
        }
        if t.seed > u32::MAX as u64 || self.seed > u32::MAX as u64 {
            return bad("seeds are at most 2^32-1".into());
        }
        Ok(())
    }
}

/// What was written.
#[derive(Clone, Debug)]
pub struct Forest {
    pub plants: Vec<Plant>,
    /// Instances of each plant per patch.
    pub counts: Vec<u64>,
    pub unique_triangles: u64,
    /// In the whole scene (all patches).
    pub instanced_triangles: u64,
    /// Plant instances in the whole scene.
    pub instances: u64,
    /// Scene files written.
    pub scenes: Vec<PathBuf>,
}

/// Builds the plants and writes the scene(s) and meshes into `dir`:
/// `forest.kdl`, or `forest-flat.kdl` and `forest-nested.kdl` when tiled,
/// and `meshes/plant-NN-{wood,leaves}.obj`.
pub fn generate(p: &ForestParams, dir: &Path) -> Result<Forest, GenerateError> {
    p.check()?;
    let scale = match p.unique_triangles {
        Some(target) => {
            let base: u64 = (0..p.plants).map(|i| plant::base_budget(p.seed, i)).sum();
            target as f64 / base.max(1) as f64
        }
        None => 1.0,
    };
    let plants: Vec<Plant> = (0..p.plants)
        .map(|i| plant::build(p.seed, i, scale))
        .collect();
    let tris: Vec<u64> = plants.iter().map(Plant::triangles).collect();
    let alpha = match p.instanced_triangles {
        Some(target) => mix::alpha_for(&tris, p.instances, target),
        None => 1.0,
    };
    let counts = mix::counts(&tris, p.instances, alpha);
    let patches = (p.tiles as u64).pow(2).max(1);
    let unique: u64 = tris.iter().sum();
    let instanced = mix::instanced(&tris, &counts) * patches;
    let instances = p.instances * patches;

    let meshes = dir.join("meshes");
    std::fs::create_dir_all(&meshes)
        .map_err(|e| GenerateError::Io(meshes.clone(), e.to_string()))?;
    let write = |path: PathBuf, text: &str| {
        std::fs::write(&path, text).map_err(|e| GenerateError::Io(path, e.to_string()))
    };
    for (i, plant) in plants.iter().enumerate() {
        let name = scene::plant_name(i);
        let wood = format!("{name}-wood");
        write(
            meshes.join(format!("{wood}.obj")),
            &plant.wood.to_obj(&wood),
        )?;
        if !plant.leaves.triangles.is_empty() {
            let leaves = format!("{name}-leaves");
            write(
                meshes.join(format!("{leaves}.obj")),
                &plant.leaves.to_obj(&leaves),
            )?;
        }
    }
    let summary = format!(
        "A procedural forest: {} plants ({unique} unique triangles) instanced {instances} times ({instanced} instanced triangles) over a {} terrain, seed {}.",
        p.plants,
        p.terrain.generator.name(),
        p.seed
    );
    let layouts: &[(Nesting, &str)] = if p.tiles == 0 {
        &[(Nesting::Single, "forest.kdl")]
    } else {
        &[
            (Nesting::Flat, "forest-flat.kdl"),
            (Nesting::Nested, "forest-nested.kdl"),
        ]
    };
    let mut scenes = Vec::new();
    for &(nesting, file) in layouts {
        let path = dir.join(file);
        write(
            path.clone(),
            &scene::write(p, &plants, &counts, nesting, &summary),
        )?;
        scenes.push(path);
    }
    Ok(Forest {
        plants,
        counts,
        unique_triangles: unique,
        instanced_triangles: instanced,
        instances,
        scenes,
    })
}
