//! A scene built in code (no scene file) and rendered to a buffer:
//!
//! ```text
//! cargo run --release --example render_in_code            # prints the figures
//! cargo run --release --example render_in_code -- out.png # and writes the image
//! ```
//!
//! A torus, a sphere and a mirror floor, a row of small spheres placed as
//! instances of one object, two lights; rendered on the default backend into
//! a `Film` (linear RGB, f64 per channel) whose 8-bit sRGB bytes are ready
//! for any image library.

use rootray::accel::{build, Backend};
use rootray::math::{DVec3, Transform};
use rootray::poly::Solver;
use rootray::render::aov::Aov;
use rootray::render::{render, RenderRequest};
use rootray::scene::{Material, SceneBuilder};
use rootray::shapes::plane::Plane;
use rootray::shapes::sphere::Sphere;
use rootray::shapes::torus::Torus;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args_os().nth(1).map(std::path::PathBuf::from);
    run(out.as_deref())
}

/// Renders the scene; writes it to `out` if given.
fn run(out: Option<&std::path::Path>) -> Result<(), Box<dyn std::error::Error>> {
    let mut b = SceneBuilder::new();
    let gold = b.material(
        "gold",
        Material {
            color: DVec3::new(0.9, 0.6, 0.2),
            specular: 0.5,
            shininess: 64.0,
            ..Material::default()
        },
    );
    let blue = b.material(
        "blue",
        Material {
            color: DVec3::new(0.2, 0.3, 0.9),
            ..Material::default()
        },
    );
    let mirror = b.material(
        "mirror",
        Material {
            color: DVec3::splat(0.5),
            reflect: 0.4,
            ..Material::default()
        },
    );
    b.camera(DVec3::new(0.0, 2.5, 7.0), DVec3::new(0.0, 0.3, 0.0))
        .fov(40.0)
        .size(320, 240)
        .spp(4)
        .background(DVec3::new(0.05, 0.07, 0.1))
        .point_light(DVec3::new(4.0, 6.0, 5.0), DVec3::splat(60.0))
        .directional_light(DVec3::new(-0.3, -1.0, -0.2), DVec3::splat(0.3))
        .shape(Torus::new(1.2, 0.35, Solver::Auto), gold)
        .shape(Sphere::new(DVec3::new(0.0, 0.6, 0.0), 0.6), blue)
        .shape(
            Plane::new(DVec3::new(0.0, -0.4, 0.0), DVec3::Y, 20.0),
            mirror,
        );
    let pebble = b.object("pebble", [(Sphere::new(DVec3::ZERO, 0.2), blue)]);
    for k in 0..7 {
        let x = -2.4 + 0.8 * k as f64;
        b.instance(pebble, Transform::translate(DVec3::new(x, -0.2, 2.0)));
    }
    let scene = b.build();

    let backend = Backend::default_available();
    let accel = build(scene.world.clone(), backend)?;
    let req = RenderRequest {
        width: scene.options.width,
        height: scene.options.height,
        spp: scene.options.spp,
        aov: Aov::Color,
        threads: 0,
    };
    let (film, stats) = render(&scene, accel.as_ref(), &req)?;
    let rgb8 = film.to_rgb8();
    let mean = rgb8.iter().map(|&v| v as f64).sum::<f64>() / rgb8.len() as f64;
    println!(
        "{}x{} on {backend}: {} rays ({} primary, {} shadow, {} reflection) in {:.3} s, mean 8-bit level {mean:.1}",
        film.width,
        film.height,
        stats.rays.total(),
        stats.rays.primary,
        stats.rays.shadow,
        stats.rays.reflection,
        stats.elapsed.as_secs_f64()
    );
    if let Some(path) = out {
        film.write_png(path)?;
        println!("written: {}", path.display());
    }
    // The torus and spheres are lit: the picture is not the background.
    if mean < 20.0 {
        return Err(format!("mean level {mean:.1}: nothing lit?").into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn renders_and_writes_a_png() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("in-code.png");
        super::run(Some(&out)).unwrap();
        assert!(image::open(&out).unwrap().width() == 320);
    }
}
