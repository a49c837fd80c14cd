//! Rays traced through either acceleration backend, without rendering:
//!
//! ```text
//! cargo run --release --example trace_rays                        # every backend built in
//! cargo run --release --example trace_rays -- scenes/quadrics.kdl bvh
//! ```
//!
//! Loads a scene file (or builds a row of spheres in code), builds each
//! backend named (default: all this build has), shoots a fan of rays from
//! the camera and prints the closest hits and shadow-ray answers; with two
//! backends it checks that they agree hit for hit, as the test suite does.

use std::path::Path;

use rootray::accel::{build, Accel, Backend};
use rootray::math::{DVec3, Ray};
use rootray::scene::{Scene, SceneBuilder};
use rootray::shapes::sphere::Sphere;
use rootray::world::Interaction;

fn scene(arg: Option<&str>) -> Result<Scene, Box<dyn std::error::Error>> {
    if let Some(path) = arg {
        return Ok(rootray::scene::load(Path::new(path))?);
    }
    let mut b = SceneBuilder::new();
    for k in 0..5 {
        let x = -2.0 + k as f64;
        b.shape(
            Sphere::new(DVec3::new(x, 0.0, -(k as f64)), 0.4),
            SceneBuilder::DEFAULT_MATERIAL,
        );
    }
    Ok(b.build())
}

/// A horizontal fan of rays from the camera through its look-at height.
fn fan(scene: &Scene, n: usize) -> Vec<Ray> {
    let c = &scene.camera;
    let forward = (c.look_at - c.position).normalize();
    let right = forward.cross(c.up).normalize();
    (0..n)
        .map(|i| {
            let s = (i as f64 + 0.5) / n as f64 * 2.0 - 1.0;
            Ray::new(c.position, (forward + 0.6 * s * right).normalize())
        })
        .collect()
}

type Answer = Option<(u32, u32, u64)>;

fn trace(accel: &dyn Accel, scene: &Scene, rays: &[Ray]) -> Vec<Answer> {
    rays.iter()
        .map(|ray| {
            let hit = accel.intersect(ray, 1e-9, f64::INFINITY)?;
            let xf = scene
                .world
                .instances
                .get(hit.prim.instance as usize)
                .transform;
            let it = Interaction::new(&xf, ray, &hit);
            // A shadow ray back towards the camera, from the hit pushed off
            // the surface by its error bound.
            let back = Ray::new(it.spawn_origin(-ray.dir), -ray.dir);
            let shadowed = accel.occluded(&back, 0.0, hit.t());
            println!(
                "  t = {:<10.6} instance {} geometry {} at ({:+.3}, {:+.3}, {:+.3}){}",
                hit.t(),
                hit.prim.instance,
                hit.prim.geometry,
                it.p.x,
                it.p.y,
                it.p.z,
                if shadowed {
                    ", seen through something"
                } else {
                    ""
                }
            );
            Some((hit.prim.instance, hit.prim.geometry, hit.t().to_bits()))
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    run(&args)
}

/// `[SCENE [BACKEND]]`.
fn run(args: &[String]) -> Result<(), Box<dyn std::error::Error>> {
    let scene = scene(args.first().map(String::as_str))?;
    let backends: Vec<Backend> = match args.get(1) {
        Some(name) => vec![name.parse()?],
        None => Backend::available().to_vec(),
    };
    let rays = fan(&scene, 9);
    let mut answers = Vec::new();
    for &backend in &backends {
        println!("{backend}:");
        let accel = build(scene.world.clone(), backend)?;
        answers.push(trace(accel.as_ref(), &scene, &rays));
    }
    if answers.len() > 1 {
        let same = answers.windows(2).all(|w| w[0] == w[1]);
        println!("backends agree hit for hit: {same}");
        if !same {
            return Err("the backends disagree".into());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_built_row_and_a_shipped_scene_agree_on_every_backend() {
        super::run(&[]).unwrap();
        let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/quadrics.kdl").to_string();
        super::run(std::slice::from_ref(&scene)).unwrap();
        super::run(&[scene, "bvh".into()]).unwrap();
        assert!(super::run(&["no-such.kdl".into()]).is_err());
    }
}
