//! The forest as KDL: lights, camera, materials, the terrain, one object
//! per plant (its wood and leaf meshes) and one `scatter` per plant placing
//! its instances on the terrain.
//!
//! A tiled forest puts a terrain tile and its scatters in an object `patch`
//! and places the patch on a grid by four `instance-array`s: as laid out,
//! mirrored in x, in z, and in both. Neighbouring tiles are mirror images
//! across their shared edge, so the heights meet without a seam however
//! rough the tile. The nested file forwards rays into one copy of the patch
//! (`nesting="forward"`); the flat file is the same text without it, which
//! the loader expands into one instance per plant placement.

use std::fmt::Write as _;

use super::species::{BARK_PALETTE, LEAF_PALETTE};
use super::{ForestParams, Plant, TerrainParams};

/// The file name of plant `i`'s object and meshes.
pub fn plant_name(i: usize) -> String {
    format!("plant-{i:02}")
}

/// Where a scene places its patches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Nesting {
    /// One terrain, plants scattered on it directly.
    Single,
    /// Tiles; the patch flattened into instances.
    Flat,
    /// Tiles; the patch one forwarded group.
    Nested,
}

/// The scene text. `counts[i]` instances of plant `i` per patch.
pub fn write(
    p: &ForestParams,
    plants: &[Plant],
    counts: &[u64],
    nesting: Nesting,
    summary: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "// {summary}");
    let _ = writeln!(
        s,
        "// Written by `rootray generate forest`; meshes in meshes/."
    );
    view(&mut s, p, nesting);
    materials(&mut s);
    let ground = if nesting == Nesting::Single {
        "land"
    } else {
        "tile"
    };
    terrain(&mut s, &p.terrain, ground);
    objects(&mut s, plants);
    let indent = match nesting {
        Nesting::Single => {
            let _ = writeln!(s, "instance \"land\"");
            ""
        }
        Nesting::Flat | Nesting::Nested => {
            let forward = if nesting == Nesting::Nested {
                " nesting=\"forward\""
            } else {
                ""
            };
            let _ = writeln!(s, "object \"patch\"{forward} {{");
            let _ = writeln!(s, "    instance \"tile\"");
            "    "
        }
    };
    for (i, (plant, &count)) in plants.iter().zip(counts).enumerate() {
        let spacing = spacing(plant, count, p.terrain.extent);
        let _ = writeln!(
            s,
            "{indent}scatter \"{}\" {{ on \"{ground}\"; count {count}; spacing {spacing:.3}; seed {}; max-slope 40; scale-range 0.85 1.15; random-rotate-y #true }}",
            plant_name(i),
            p.seed.wrapping_mul(1000).wrapping_add(i as u64) % (1 << 32)
        );
    }
    if nesting != Nesting::Single {
        let _ = writeln!(s, "}}");
        tiling(&mut s, p.terrain.extent, p.tiles);
    }
    s
}

/// Settings, camera and lights. The camera stands above the near edge
/// (one terrain) or a corner (tiles) looking down across the forest, high
/// enough to clear the tallest trees; a warm sun casts the shadows, a cool
/// fill from the other side lights what they hide.
fn view(s: &mut String, p: &ForestParams, nesting: Nesting) {
    let _ = writeln!(
        s,
        "settings width={} height={} spp=1 max-depth=1",
        p.width, p.height
    );
    let _ = writeln!(s, "background 0.62 0.74 0.9");
    let eye = p.terrain.height + 28.0;
    if nesting == Nesting::Single {
        let side = p.terrain.extent;
        let _ = writeln!(
            s,
            "camera {{ position 0 {eye} {:.3}; look-at 0 0 {:.3}; fov 40 }}",
            0.73 * side,
            -0.08 * side
        );
    } else {
        let corner = 0.45 * p.terrain.extent * p.tiles as f64;
        let _ = writeln!(
            s,
            "camera {{ position {:.3} {eye} {:.3}; look-at {:.3} 0 {:.3}; fov 40 }}",
            -corner,
            corner,
            -corner + 5.0 * eye,
            corner - 5.0 * eye
        );
    }
    let _ = writeln!(
        s,
        "directional-light {{ direction -0.5 -0.75 -0.4; color 1 0.95 0.85; intensity 1 }}"
    );
    let _ = writeln!(
        s,
        "directional-light {{ direction 0.4 -0.6 0.6; color 0.55 0.62 0.75; intensity 0.35 }}"
    );
    let _ = writeln!(s);
}

/// The ground's, and every bark and leaf colour of the palettes.
fn materials(s: &mut String) {
    let _ = writeln!(s, "material \"ground\" {{ color 0.34 0.3 0.2 }}");
    for (i, c) in BARK_PALETTE.iter().enumerate() {
        let _ = writeln!(
            s,
            "material \"bark-{i}\" {{ color {} {} {} }}",
            c[0], c[1], c[2]
        );
    }
    for (i, c) in LEAF_PALETTE.iter().enumerate() {
        let _ = writeln!(
            s,
            "material \"leaf-{i}\" {{ color {} {} {}; specular 0.05; shininess 12 }}",
            c[0], c[1], c[2]
        );
    }
    let _ = writeln!(s);
}

/// The terrain as the object `name`, traced directly (`scatter` stands only
/// on shapes, not on a mesh terrain).
fn terrain(s: &mut String, t: &TerrainParams, name: &str) {
    let _ = writeln!(s, "object \"{name}\" {{");
    let _ = writeln!(
        s,
        "    terrain material=\"ground\" {{ generator \"{}\"; resolution {}; seed {}; roughness {}; extent {}; height {}; trace \"dda\" }}",
        t.generator.name(),
        t.resolution,
        t.seed,
        t.roughness,
        t.extent,
        t.height
    );
    let _ = writeln!(s, "}}");
}

/// One object per plant: its wood and (if any) its leaves.
fn objects(s: &mut String, plants: &[Plant]) {
    for (i, plant) in plants.iter().enumerate() {
        let name = plant_name(i);
        let sp = &plant.species;
        let _ = write!(
            s,
            "object \"{name}\" {{ mesh \"meshes/{name}-wood.obj\" material=\"bark-{}\"",
            sp.bark
        );
        if !plant.leaves.triangles.is_empty() {
            let _ = write!(
                s,
                "; mesh \"meshes/{name}-leaves.obj\" material=\"leaf-{}\"",
                sp.leaf
            );
        }
        let _ = writeln!(s, " }}");
    }
    let _ = writeln!(s);
}

/// `tiles²` patches centred on the origin: four interleaved grids with
/// twice the tile's spacing, the patch as laid out, mirrored in x, in z and
/// in both, so that each tile is its neighbours' mirror image.
fn tiling(s: &mut String, extent: f64, tiles: u32) {
    let half = tiles / 2;
    let start = -0.5 * extent * tiles as f64 + 0.5 * extent;
    for (dx, dz) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
        let mirror = match (dx, dz) {
            (0, 0) => "",
            (1, 0) => "; scale -1 1 1",
            (0, 1) => "; scale 1 1 -1",
            _ => "; scale -1 1 -1",
        };
        let _ = writeln!(
            s,
            "instance-array \"patch\" {{ count {half} 1 {half}; spacing {} 1 {}; origin {} 0 {}{mirror} }}",
            2.0 * extent,
            2.0 * extent,
            start + dx as f64 * extent,
            start + dz as f64 * extent
        );
    }
}

/// Poisson-disk spacing for `count` instances of a plant on a square of
/// side `extent`: 0.8 of the crown's diameter, but at most 0.6 of the mean
/// distance `extent / sqrt(count)`: dart throwing jams near
/// `0.7 A / spacing²` points, about twice the count, so the darts fill it
/// unless most of the ground is steeper than `max-slope`.
fn spacing(plant: &Plant, count: u64, extent: f64) -> f64 {
    let mean = extent / (count as f64).sqrt();
    (1.6 * plant.crown_radius).min(0.6 * mean).max(1e-3)
}
