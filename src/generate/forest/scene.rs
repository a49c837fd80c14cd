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
use super::{ForestParams, Plant};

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
    let t = &p.terrain;
    let e = t.extent;
    let tiles = if nesting == Nesting::Single {
        1
    } else {
        p.tiles
    };
    let world = e * tiles as f64;
    let _ = writeln!(s, "// {summary}");
    let _ = writeln!(
        s,
        "// Written by `rootray generate forest`; meshes in meshes/."
    );
    let _ = writeln!(
        s,
        "settings width={} height={} spp=1 max-depth=1",
        p.width, p.height
    );
    let _ = writeln!(s, "background 0.62 0.74 0.9");
    let eye = t.height + 28.0;
    if nesting == Nesting::Single {
        let _ = writeln!(
            s,
            "camera {{ position 0 {eye} {:.3}; look-at 0 0 {:.3}; fov 40 }}",
            0.73 * world,
            -0.08 * world
        );
    } else {
        let _ = writeln!(
            s,
            "camera {{ position {:.3} {eye} {:.3}; look-at {:.3} 0 {:.3}; fov 40 }}",
            -0.45 * world,
            0.45 * world,
            -0.45 * world + 5.0 * eye,
            0.45 * world - 5.0 * eye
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
    let ground = if nesting == Nesting::Single {
        "land"
    } else {
        "tile"
    };
    let _ = writeln!(s, "object \"{ground}\" {{");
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
    let indent = if nesting == Nesting::Single {
        let _ = writeln!(s, "instance \"land\"");
        ""
    } else {
        let forward = if nesting == Nesting::Nested {
            " nesting=\"forward\""
        } else {
            ""
        };
        let _ = writeln!(s, "object \"patch\"{forward} {{");
        let _ = writeln!(s, "    instance \"tile\"");
        "    "
    };
    for (i, (plant, &count)) in plants.iter().zip(counts).enumerate() {
        let spacing = spacing(plant, count, e);
        let _ = writeln!(
            s,
            "{indent}scatter \"{}\" {{ on \"{ground}\"; count {count}; spacing {spacing:.3}; seed {}; max-slope 40; scale-range 0.85 1.15; random-rotate-y #true }}",
            plant_name(i),
            p.seed.wrapping_mul(1000).wrapping_add(i as u64) % (1 << 32)
        );
    }
    if nesting != Nesting::Single {
        let _ = writeln!(s, "}}");
        let half = tiles / 2;
        let start = -0.5 * world + 0.5 * e;
        for (dx, dz) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let mirror = match (dx, dz) {
                (0, 0) => String::new(),
                (1, 0) => "; scale -1 1 1".into(),
                (0, 1) => "; scale 1 1 -1".into(),
                _ => "; scale -1 1 -1".into(),
            };
            let _ = writeln!(
                s,
                "instance-array \"patch\" {{ count {half} 1 {half}; spacing {} 1 {}; origin {} 0 {}{mirror} }}",
                2.0 * e,
                2.0 * e,
                start + dx as f64 * e,
                start + dz as f64 * e
            );
        }
    }
    s
}

/// Poisson-disk spacing for `count` instances of a plant on a square of
/// side `extent`: the crown's diameter, but at most 0.6 of the mean
/// distance `extent / sqrt(count)` so that dart throwing (which jams near
/// `0.7 A / spacing²` points) always reaches the count.
fn spacing(plant: &Plant, count: u64, extent: f64) -> f64 {
    let mean = extent / (count as f64).sqrt();
    (1.6 * plant.crown_radius).min(0.6 * mean).max(1e-3)
}
