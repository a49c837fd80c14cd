//! Terrain: generation is a pure function of its parameters (anchored to a
//! published SplitMix64 value and to a hand-derived 3x3 diamond-square
//! grid, and the same in a fresh process); the min/max mipmap bound every height below each block; the direct tracer gives the hits of the grid's
//! mesh, on its own against a brute-force loop over the triangles and on
//! both backends; scene keys are checked and DEMs are read from 16-bit PNGs
//! relative to the scene.

use std::path::Path;
use std::sync::Arc;

use rootray::accel::{self, Backend};
use rootray::bench::suites::Rng;
use rootray::math::{DVec3, Ray};
use rootray::scene::format::load_str;
use rootray::shapes::Shape;
use rootray::terrain::diamond_square::diamond_square;
use rootray::terrain::gain::octave_gain;
use rootray::terrain::hash::{lattice_unit, splitmix64};
use rootray::terrain::noise::Noise;
use rootray::terrain::{HeightGrid, HeightSource, MinMaxMipmap, Terrain};
use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};

#[test]
fn splitmix64_matches_its_reference_output() {
    // The first output of the reference SplitMix64 generator seeded with 0
    // (Vigna's splitmix64.c): state 0 + golden gamma, then the finaliser.
    assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
    assert_eq!(splitmix64(0x9E37_79B9_7F4A_7C15), 0x6E78_9E6A_A1B9_65F4);
}

#[test]
fn octave_gain_is_two_to_the_minus_h() {
    for h in [0.0, 0.25, 0.5, 0.8, 1.0, 1.5, 2.0] {
        let want = 2f64.powf(-h);
        assert!(
            (octave_gain(h) - want).abs() <= 2.0 * f64::EPSILON * want,
            "{h}"
        );
    }
    assert_eq!(octave_gain(0.0), 1.0);
}

/// A 3x3 grid (two cells per side) worked out by hand from the hash: the
/// corners are pass 0, the centre the mean of the corners plus `g u`, each
/// edge midpoint the mean of its two corners and the centre plus `g u`.
#[test]
fn diamond_square_on_three_by_three_is_the_hand_derived_grid() {
    let (seed, amp, rough) = (17u64, 2.0, 0.5);
    let h = diamond_square(2, seed, rough, amp).unwrap();
    let u = |x: i64, z: i64| lattice_unit(seed, x, z);
    let g = octave_gain(rough);
    let at = |x: usize, z: usize| h[z * 3 + x];
    for (x, z) in [(0, 0), (2, 0), (0, 2), (2, 2)] {
        assert_eq!(at(x, z), amp * u(x as i64, z as i64));
    }
    let c = 0.25 * (at(0, 0) + at(2, 0) + at(0, 2) + at(2, 2)) + amp * g * u(1, 1);
    assert_eq!(at(1, 1), c);
    let edge = |a: f64, b: f64, x: i64, z: i64| (a + b + c) / 3.0 + amp * g * u(x, z);
    assert_eq!(at(1, 0), edge(at(0, 0), at(2, 0), 1, 0));
    assert_eq!(at(0, 1), edge(at(0, 0), at(0, 2), 0, 1));
    assert_eq!(at(2, 1), edge(at(2, 0), at(2, 2), 2, 1));
    assert_eq!(at(1, 2), edge(at(0, 2), at(2, 2), 1, 2));
}

#[test]
fn generation_is_a_pure_function_of_its_parameters() {
    // No amplitude: flat at zero, whatever the seed and roughness.
    for rough in [0.0, 0.7, 2.0] {
        let flat = diamond_square(64, 99, rough, 0.0).unwrap();
        assert!(flat.iter().all(|&h| h == 0.0));
    }
    let sources = [
        HeightSource::DiamondSquare {
            resolution: 128,
            seed: 5,
            roughness: 0.8,
        },
        HeightSource::Fbm {
            noise: Noise::Value,
            resolution: 100,
            seed: 5,
            roughness: 0.6,
            octaves: 6,
            frequency: 3.0,
        },
        HeightSource::Fbm {
            noise: Noise::Gradient,
            resolution: 100,
            seed: 5,
            roughness: 0.6,
            octaves: 6,
            frequency: 3.0,
        },
    ];
    for s in &sources {
        let a = s.grid(10.0, 2.0).unwrap();
        assert_eq!(a, s.grid(10.0, 2.0).unwrap(), "{s:?}");
        let mut other = s.clone();
        match &mut other {
            HeightSource::DiamondSquare { seed, .. } | HeightSource::Fbm { seed, .. } => *seed = 6,
            HeightSource::Png(_) => unreachable!(),
        }
        let b = other.grid(10.0, 2.0).unwrap();
        let differ = a
            .heights
            .iter()
            .zip(&b.heights)
            .filter(|(x, y)| x != y)
            .count();
        assert!(differ > a.heights.len() * 9 / 10, "{s:?}: {differ}");
        let (lo, hi) = a.height_range();
        assert!(lo < 0.0 && hi > 0.0 && hi - lo > 0.5, "{s:?}: {lo}..{hi}");
    }
    assert!(matches!(
        diamond_square(100, 1, 0.5, 1.0),
        Err(rootray::terrain::TerrainError::NotPowerOfTwo(100))
    ));
}

/// The heights of a few grids, as text, for the fresh-process comparison.
fn fingerprint() -> String {
    let ds = diamond_square(32, 1980, 0.75, 3.0).unwrap();
    let fbm = HeightSource::Fbm {
        noise: Noise::Gradient,
        resolution: 20,
        seed: 3,
        roughness: 0.5,
        octaves: 5,
        frequency: 2.5,
    }
    .grid(4.0, 1.0)
    .unwrap();
    let mut out: Vec<String> = ds.iter().map(|h| format!("{:016x}", h.to_bits())).collect();
    out.extend(fbm.heights.iter().map(|h| format!("{:08x}", h.to_bits())));
    out.join(" ")
}

/// Run by [`a_fresh_process_generates_the_same_heights`] only.
#[test]
#[ignore]
fn print_fingerprint() {
    println!("FINGERPRINT {}", fingerprint());
}

#[test]
fn a_fresh_process_generates_the_same_heights() {
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "print_fingerprint", "--ignored", "--nocapture"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix("FINGERPRINT "))
        .unwrap_or_else(|| panic!("no fingerprint in:\n{text}"));
    assert_eq!(line, fingerprint());
}

fn fbm_grid(resolution: u32, seed: u64) -> HeightGrid {
    HeightSource::Fbm {
        noise: Noise::Gradient,
        resolution,
        seed,
        roughness: 0.7,
        octaves: 6,
        frequency: 3.0,
    }
    .grid(8.0, 1.5)
    .unwrap()
}

#[test]
fn mipmap_bounds_every_height_below_it() {
    // Non-power-of-two and rectangular grids cut the last blocks short.
    let square = fbm_grid(37, 2);
    let rect = HeightGrid::new(13, 6, square.heights[..78].to_vec(), 3.0).unwrap();
    for grid in [square, rect, fbm_grid(1, 4), fbm_grid(64, 9)] {
        let m = MinMaxMipmap::new(&grid);
        let (cw, ch) = grid.cells();
        let (w, h) = m.blocks(m.top());
        assert_eq!((w, h), (1, 1));
        for level in 1..=m.top() {
            let (w, h) = m.blocks(level);
            assert_eq!((w, h), (cw.div_ceil(1 << level), ch.div_ceil(1 << level)));
            for b in 0..h {
                for a in 0..w {
                    // Vertices of cells a 2^k .. (a + 1) 2^k.
                    let i1 = ((a + 1) << level).min(cw);
                    let j1 = ((b + 1) << level).min(ch);
                    let below: Vec<f32> = ((b << level)..=j1)
                        .flat_map(|j| ((a << level)..=i1).map(move |i| (i, j)))
                        .map(|(i, j)| grid.height(i, j))
                        .collect();
                    let lowest = below.iter().copied().fold(f32::INFINITY, f32::min);
                    let highest = below.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                    // Bounds, and the tightest ones.
                    assert_eq!(
                        m.range(level, a, b),
                        [lowest, highest],
                        "level {level} ({a}, {b})"
                    );
                }
            }
        }
        let (lo, hi) = grid.height_range();
        assert_eq!(m.range(m.top(), 0, 0), [lo, hi]);
        // About a third of the grid for each bound.
        assert!(m.memory_bytes() <= grid.memory_bytes() + 16);
    }
}

/// Rays from above and around the terrain toward points on or near it:
/// steep, shallow and grazing ones, some starting inside its box.
fn rays(g: &mut Rng, n: usize, grid: &HeightGrid) -> Vec<Ray> {
    let b = grid.bounds();
    let size = b.diagonal();
    (0..n)
        .map(|_| {
            let target = DVec3::new(
                g.range(b.min.x, b.max.x),
                g.range(b.min.y, b.max.y),
                g.range(b.min.z, b.max.z),
            );
            let eye = match g.below(3) {
                0 => target + g.unit_vector() * size.length(),
                1 => DVec3::new(
                    g.range(b.min.x, b.max.x),
                    b.max.y + g.range(0.0, 0.3) * size.y,
                    g.range(b.min.z, b.max.z),
                ),
                _ => DVec3::new(
                    g.range(b.min.x, b.max.x) * 1.5,
                    g.range(b.min.y, b.max.y),
                    b.max.z * 1.5,
                ),
            };
            Ray::new(eye, target - eye)
        })
        .collect()
}

#[test]
fn dda_equals_brute_force_over_the_mesh_triangles() {
    let mut g = Rng::new(21);
    for (res, seed) in [(1, 3), (7, 4), (32, 5)] {
        let grid = fbm_grid(res, seed);
        let mesh = grid.to_mesh("t");
        let terrain = Terrain::new(grid.clone());
        let mut hits = 0;
        for ray in rays(&mut g, 3000, &grid) {
            let want = (0..mesh.triangle_count())
                .filter_map(|tri| mesh.intersect_triangle(tri, &ray, 0.0, f64::INFINITY))
                .min_by(|a, b| a.t.total_cmp(&b.t));
            let got = terrain.intersect(&ray, 0.0, f64::INFINITY);
            assert_eq!(got.map(|h| h.t), want.map(|h| h.t), "{res}: {ray:?}");
            if let (Some(h), Some(w)) = (got, want) {
                hits += 1;
                assert_eq!(h.shading_normal, w.shading_normal, "{res}: {ray:?}");
                assert!(h.normal.y > 0.0);
                assert!(!terrain.occluded(&ray, 0.0, h.t * (1.0 - 1e-9)));
                assert!(terrain.occluded(&ray, 0.0, h.t * (1.0 + 1e-9)));
            } else {
                assert!(!terrain.occluded(&ray, 0.0, f64::INFINITY));
            }
        }
        assert!(hits > 500, "{res}: {hits}");
    }
}

fn world_of(kind: GeometryKind) -> Arc<World> {
    Arc::new(World {
        prototypes: vec![Prototype {
            name: "terrain".into(),
            geometries: vec![Geometry { kind, material: 0 }],
        }],
        instances: vec![Instance {
            prototype: 0,
            transform: rootray::math::Transform::IDENTITY,
            material: None,
        }]
        .into(),
    })
}

/// The direct tracer as a user geometry and the grid's mesh traced
/// natively, on each backend: the same hits (t within 1e-9 relative; hit
/// or miss differ only for rays grazing the surface).
#[test]
fn dda_equals_the_mesh_on_both_backends() {
    let mut g = Rng::new(8);
    let grid = fbm_grid(200, 12);
    let dda = world_of(GeometryKind::Shape(Arc::new(Terrain::new(grid.clone()))));
    let mesh = world_of(GeometryKind::Mesh(Arc::new(grid.to_mesh("t"))));
    let all = rays(&mut g, 20000, &grid);
    for &backend in Backend::available() {
        let a = accel::build(dda.clone(), backend).unwrap();
        let b = accel::build(mesh.clone(), backend).unwrap();
        let (mut hits, mut worst, mut grazing_misses) = (0, 0.0f64, 0);
        for ray in &all {
            let agree = match (
                a.intersect(ray, 0.0, f64::INFINITY),
                b.intersect(ray, 0.0, f64::INFINITY),
            ) {
                (Some(x), Some(y)) => {
                    hits += 1;
                    worst = worst.max((x.t() - y.t()).abs() / y.t());
                    true
                }
                (None, None) => true,
                (x, y) => {
                    let n = x.or(y).unwrap().surface.normal.normalize();
                    let cos = n.dot(ray.dir.normalize()).abs();
                    assert!(cos < 1e-6, "{backend}: {ray:?}: {x:?} vs {y:?}");
                    grazing_misses += 1;
                    false
                }
            };
            let (x, y) = (
                a.occluded(ray, 0.0, f64::INFINITY),
                b.occluded(ray, 0.0, f64::INFINITY),
            );
            assert!(x == y || !agree, "{backend}: occluded {x} vs {y}: {ray:?}");
        }
        eprintln!("{backend}: {hits} hits, max relative t difference {worst:e}, {grazing_misses} grazing disagreements");
        assert!(hits > 5000);
        assert!(worst <= 1e-9, "{backend}: {worst:e}");
    }
}

fn dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn load(text: &str, at: &Path) -> Result<rootray::scene::Scene, rootray::scene::SceneError> {
    load_str(text, &at.join("test.kdl"))
}

#[test]
fn scene_keys_are_checked_and_name_the_key() {
    let bad = [
        ("terrain { resolution 100 }", "resolution", "power-of-two"),
        ("terrain { resolution 9000 }", "resolution", "1..=8192"),
        (
            "terrain { trace \"voxels\" }",
            "trace",
            "\"dda\" or \"mesh\"",
        ),
        ("terrain { generator \"perlin\" }", "generator", "one of"),
        ("terrain { roughness 3 }", "roughness", "0..=2"),
        ("terrain { octaves 4 }", "octaves", "unknown key"),
        ("terrain { extent 0 }", "extent", "positive"),
        ("terrain { image \"no/such.png\" }", "image", "cannot read"),
    ];
    for (text, key, says) in bad {
        let e = load(text, dir()).err().unwrap_or_else(|| panic!("{text}"));
        assert_eq!(e.key.as_deref(), Some(key), "{text}: {e}");
        assert!(e.message.contains(says), "{text}: {e}");
    }
    let ok = load(
        "terrain { generator \"value-fbm\"; resolution 30; octaves 3; frequency 2; trace \"mesh\" }",
        dir(),
    )
    .unwrap();
    let GeometryKind::Mesh(m) = &ok.world.prototypes[0].geometries[0].kind else {
        panic!("trace \"mesh\" gives a mesh");
    };
    assert_eq!(m.triangle_count(), 2 * 30 * 30);
}

#[test]
fn dem_png_relative_to_the_scene() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir(tmp.path().join("dem")).unwrap();
    let (w, h) = (5u32, 3u32);
    let img = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(w, h, |x, y| {
        image::Luma([(x * 1000 + y * 20000) as u16])
    });
    img.save(tmp.path().join("dem/hills.png")).unwrap();
    let scene = load(
        "terrain { image \"dem/hills.png\"; extent 4; height 6.5535 }",
        tmp.path(),
    )
    .unwrap();
    let GeometryKind::Shape(s) = &scene.world.prototypes[0].geometries[0].kind else {
        panic!("dda is a shape");
    };
    assert_eq!(s.kind(), "terrain");
    let b = s.bounds();
    assert_eq!((b.min.x, b.max.x, b.min.z, b.max.z), (-2.0, 2.0, -1.0, 1.0));
    assert_eq!(b.min.y, 0.0);
    assert_eq!(b.max.y, (44000.0f64 / 65535.0 * 6.5535) as f32 as f64);
    // A ray straight down onto vertex (1, 2) (x = -1, z = 1): height
    // (1000 + 40000) / 65535 * 6.5535 = 4.1.
    let t = s
        .intersect(
            &Ray::new(DVec3::new(-1.0, 10.0, 1.0), DVec3::NEG_Y),
            0.0,
            100.0,
        )
        .unwrap()
        .t;
    assert!((10.0 - t - 4.1).abs() < 1e-6, "{t}");

    let e = load("terrain { image \"dem/hills.png\"; seed 3 }", tmp.path())
        .err()
        .unwrap();
    assert_eq!(e.key.as_deref(), Some("seed"), "{e}");
    assert!(e.message.contains("unknown key"), "{e}");

    let rgb = image::RgbImage::new(4, 4);
    rgb.save(tmp.path().join("rgb.png")).unwrap();
    let e = load("terrain { image \"rgb.png\" }", tmp.path())
        .err()
        .unwrap();
    assert!(e.message.contains("not grayscale"), "{e}");
    let tiny = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::new(1, 4);
    tiny.save(tmp.path().join("tiny.png")).unwrap();
    let e = load("terrain { image \"tiny.png\" }", tmp.path())
        .err()
        .unwrap();
    assert!(e.message.contains("1x4"), "{e}");
}

/// The shipped scene with `trace "dda"` and with `trace "mesh"`: camera-like
/// rays from above the water see the same terrain and water on both
/// backends.
#[test]
fn shipped_scene_traces_the_same_as_dda_and_as_mesh() {
    let path = dir().join("scenes/terrain.kdl");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("trace \"dda\""));
    // Without the trees: `scatter` stands on traced terrains only.
    let start = text.find("scatter \"tree\" {").unwrap();
    let end = start + text[start..].find("\n}").unwrap() + 2;
    let text = format!("{}{}", &text[..start], &text[end..]);
    let dda = load_str(&text, &path).unwrap();
    let mesh = load_str(&text.replace("trace \"dda\"", "trace \"mesh\""), &path).unwrap();
    let eye = DVec3::new(0.0, 1.8, 17.0);
    for &backend in Backend::available() {
        let a = accel::build(dda.world.clone(), backend).unwrap();
        let b = accel::build(mesh.world.clone(), backend).unwrap();
        let mut terrain = 0;
        for k in 0..4000 {
            let (u, v) = ((k % 80) as f64 / 80.0 - 0.5, (k / 80) as f64 / 50.0 - 0.5);
            let ray = Ray::new(eye, DVec3::new(u, 0.4 * v, -1.0));
            let (x, y) = (
                a.intersect(&ray, 0.0, f64::INFINITY),
                b.intersect(&ray, 0.0, f64::INFINITY),
            );
            assert_eq!(x.map(|h| h.t()), y.map(|h| h.t()), "{backend}: {ray:?}");
            terrain += x.is_some_and(|h| h.surface.normal.normalize().y < 0.999) as usize;
        }
        assert!(terrain > 500, "{backend}: {terrain}");
    }
}

/// `scatter` in the shipped terrain scene: every tree stands on the ground
/// (a vertical ray meets the terrain at its origin), within the altitude
/// and slope limits, no two closer than the spacing; the same seed gives
/// the same trees; a scatter on a mesh is refused with its key.
#[test]
fn scatter_places_trees_on_the_ground_within_their_limits() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/terrain.kdl");
    let text = std::fs::read_to_string(&path).unwrap();
    let scene = load_str(&text, &path).unwrap();
    let w = &scene.world;
    let proto = |name: &str| w.prototypes.iter().position(|p| p.name == name).unwrap() as u32;
    let (land, tree) = (proto("land"), proto("tree"));
    let GeometryKind::Shape(ground) = &w.prototypes[land as usize].geometries[0].kind else {
        panic!("the land is a traced terrain");
    };
    let trees: Vec<DVec3> = w
        .instances
        .iter()
        .filter(|i| i.prototype == tree)
        .map(|i| i.transform.point(DVec3::ZERO))
        .collect();
    assert!(trees.len() > 100, "{} trees", trees.len());
    for (k, p) in trees.iter().enumerate() {
        assert!((1.35..=3.2).contains(&p.y), "tree {k} at {p}");
        let ray = Ray::new(DVec3::new(p.x, 100.0, p.z), DVec3::NEG_Y);
        let h = ground
            .intersect(&ray, 0.0, f64::INFINITY)
            .expect("ground below");
        let at = ray.at(h.t);
        // A scattered tree is an f32 record: it stands on the ground to
        // f32 precision of its coordinates.
        assert!(
            (at.y - p.y).abs() <= 2.0 * f32::EPSILON as f64 * p.abs().max_element().max(1.0),
            "tree {k} floats: {p} vs ground {at}"
        );
        let n = h.normal.normalize();
        assert!(
            n.y.abs() >= 35f64.to_radians().cos() - 1e-9,
            "tree {k} on a slope: {n}"
        );
        for q in &trees[k + 1..] {
            assert!(
                (p.x - q.x).hypot(p.z - q.z) >= 0.7,
                "trees {p} and {q} too close"
            );
        }
    }
    let again = load_str(&text, &path).unwrap();
    let same: Vec<_> = again
        .world
        .instances
        .iter()
        .filter(|i| i.prototype == tree)
        .map(|i| i.transform.point(DVec3::ZERO))
        .collect();
    assert_eq!(same, trees);
    let meshed = text.replace("trace \"dda\"", "trace \"mesh\"");
    let e = load_str(&meshed, &path).unwrap_err();
    assert!(
        e.to_string().contains("`on`") || e.to_string().contains("mesh"),
        "{e}"
    );
}
