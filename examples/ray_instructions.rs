//! A fixed workload of rays through one shape, to be counted by cachegrind:
//! the instructions per ray of `Shape::intersect` or `Shape::occluded`.
//!
//! ```text
//! cargo build --release --example ray_instructions
//! valgrind --tool=cachegrind --cache-sim=no target/release/examples/ray_instructions torus intersect 1
//! valgrind --tool=cachegrind --cache-sim=no target/release/examples/ray_instructions torus intersect 11
//! ```
//!
//! The difference of the two totals divided by 10 * 1024 is the cost per ray
//! with the set-up (shape and ray generation) subtracted. The rays are those
//! of `benches/primitives.rs`: 1024 rays from 6 units away aimed into the
//! object's box, a mix of hits and misses.
//!
//! `superellipsoid-E-N` is Barr's `shape E N` through the dedicated
//! intersector, `tape-superellipsoid-E-N` the same surface through the
//! generic interval solver over its tape (the reference it replaced).

use std::hint::black_box;

use rootray::bench::suites::Rng;
use rootray::implicit::superellipsoid::Superellipsoid;
use rootray::implicit::superquadric;
use rootray::math::{DVec3, Ray};
use rootray::poly::Solver;
use rootray::shapes::quadric::{Quadric, QuadricForm};
use rootray::shapes::sphere::Sphere;
use rootray::shapes::torus::Torus;
use rootray::shapes::Shape;

const N: usize = 1024;

fn rays(seed: u64, spread: f64) -> Vec<Ray> {
    let mut rng = Rng::new(seed);
    (0..N).map(|_| rng.ray_at(6.0, spread)).collect()
}

fn shape(name: &str) -> Option<(Box<dyn Shape>, f64)> {
    let z = Some((-1.0, 1.0));
    let quadric = |form, clip| -> Box<dyn Shape> {
        Box::new(Quadric::named(form, DVec3::ZERO, DVec3::ONE, None, clip).unwrap())
    };
    Some(match name {
        "sphere" => (Box::new(Sphere::new(DVec3::ZERO, 1.0)), 1.2),
        "quadric-sphere" => (quadric(QuadricForm::Ellipsoid, None), 1.2),
        "cylinder" => (quadric(QuadricForm::Cylinder, z), 1.2),
        "hyperboloid" => (quadric(QuadricForm::Hyperboloid, z), 1.2),
        "torus" => (Box::new(Torus::new(1.0, 0.3, Solver::Auto)), 1.3),
        _ => {
            let (tape, en) = match name.strip_prefix("tape-") {
                Some(rest) => (true, rest.strip_prefix("superellipsoid-")?),
                None => (false, name.strip_prefix("superellipsoid-")?),
            };
            let (e, n) = en.split_once('-')?;
            let (e, n) = (e.parse().ok()?, n.parse().ok()?);
            let s: Box<dyn Shape> = if tape {
                Box::new(superquadric::superellipsoid_en(DVec3::ONE, e, n))
            } else {
                Box::new(Superellipsoid::barr(DVec3::ONE, e, n))
            };
            (s, 1.2)
        }
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: ray_instructions sphere|quadric-sphere|cylinder|hyperboloid|torus|[tape-]superellipsoid-E-N intersect|occluded REPS";
    let (Some(name), Some(mode), Some(reps)) = (args.get(1), args.get(2), args.get(3)) else {
        eprintln!("{usage}");
        std::process::exit(2);
    };
    let (Some((shape, spread)), Ok(reps)) = (shape(name), reps.parse::<usize>()) else {
        eprintln!("{usage}");
        std::process::exit(2);
    };
    let rs = rays(42, spread);
    let mut hits = 0usize;
    for _ in 0..reps {
        for r in &rs {
            let hit = match mode.as_str() {
                "intersect" => shape.intersect(black_box(r), 0.0, f64::INFINITY).is_some(),
                "occluded" => shape.occluded(black_box(r), 0.0, f64::INFINITY),
                _ => {
                    eprintln!("{usage}");
                    std::process::exit(2);
                }
            };
            hits += hit as usize;
        }
    }
    println!("{name} {mode}: {hits} hits over {reps} x {N} rays");
}
