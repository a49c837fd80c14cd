//! Materials and lights: dielectrics (refraction against the analytic
//! slab offset, total internal reflection in a CSG prism, Beer–Lambert),
//! pigments, area lights and the thin-lens camera, each through the real
//! scene loader, accelerator and integrator.

use std::path::Path;

use rootray::accel::{self, Accel, Backend};
use rootray::math::{DVec3, Ray};
use rootray::render::aov::Aov;
use rootray::render::integrator::{Integrator, RayCount};
use rootray::render::{render, RenderRequest};
use rootray::scene::material::fresnel_dielectric;
use rootray::scene::Scene;

fn load(text: &str) -> Scene {
    rootray::scene::format::load_str(text, Path::new("test.kdl")).unwrap_or_else(|e| panic!("{e}"))
}

fn accels(scene: &Scene) -> Vec<Box<dyn Accel>> {
    Backend::available()
        .iter()
        .map(|&b| accel::build(scene.world.clone(), b).unwrap())
        .collect()
}

/// Radiance along `ray` on every backend (they must agree exactly).
fn li(scene: &Scene, ray: &Ray, seed: u64) -> DVec3 {
    // Rays reach the backends in f32, as the camera's do.
    let ray = &Ray::new(ray.origin, ray.dir.normalize()).rounded_to_f32();
    let values: Vec<DVec3> = accels(scene)
        .iter()
        .map(|a| {
            let integrator = Integrator {
                scene,
                accel: a.as_ref(),
            };
            integrator.li_seeded(ray, seed, &mut RayCount::default())
        })
        .collect();
    for v in &values {
        assert_eq!(v, &values[0], "backends disagree");
    }
    values[0]
}

const GLOW: &str = r#"
    material "glow" { color 1 0 0; ambient 1; diffuse 0 }
"#;

/// A glass slab `y in [-d, 0]`, a ray meeting its top at the origin at
/// `theta` from the normal, and a small glowing target where the analytic
/// offset `d sin(theta - theta') / cos(theta')` puts the ray after the
/// slab, shifted sideways by `miss`.
fn slab_scene(n: f64, d: f64, theta: f64, miss: f64) -> (Scene, Ray) {
    let dir = DVec3::new(theta.sin(), -theta.cos(), 0.0);
    let theta_t = (theta.sin() / n).asin();
    let offset = d * (theta - theta_t).sin() / theta_t.cos();
    // Perpendicular to the ray in its plane, toward +x and up: refraction
    // bends the ray toward the normal, so it runs on the -x side.
    let perp = DVec3::new(theta.cos(), theta.sin(), 0.0);
    let s = d / theta.cos() + 1.0;
    let target = s * dir - offset * perp + miss * perp;
    let text = format!(
        r#"{GLOW}
        settings max-depth=8
        material "glass" {{ color 1 1 1; ambient 0; diffuse 0; ior {n} }}
        box material="glass" {{ min -10 -{d} -10; max 10 0 10 }}
        sphere material="glow" {{ center {} {} {}; radius 0.01 }}
        "#,
        target.x, target.y, target.z
    );
    let ray = Ray::new(-3.0 * dir, dir);
    (load(&text), ray)
}

#[test]
fn a_slab_shifts_the_ray_by_the_analytic_lateral_offset() {
    for &(n, d, theta_deg) in &[(1.5, 1.0, 40.0), (1.33, 0.7, 60.0), (2.4, 1.3, 25.0)] {
        let theta = f64::to_radians(theta_deg);
        let (scene, ray) = slab_scene(n, d, theta, 0.0);
        let hit = li(&scene, &ray, 0);
        // Two Fresnel transmissions: at least (1 - F(theta))^2 of the red.
        let f = fresnel_dielectric(theta.cos(), n);
        assert!(
            hit.x > (1.0 - f).powi(2) * 0.99 && hit.x <= 1.0,
            "n={n} theta={theta_deg}: target not seen through the slab: {hit:?}"
        );
        // 0.03 to the side (three target radii) it is missed.
        let (scene, ray) = slab_scene(n, d, theta, 0.03);
        let miss = li(&scene, &ray, 0);
        assert!(
            miss.x < 1e-3,
            "n={n}: target seen off the offset line: {miss:?}"
        );
        // Without refraction the straight line (offset 0) misses it too.
        let theta_t = (theta.sin() / n).asin();
        let offset = d * (theta - theta_t).sin() / theta_t.cos();
        let (scene, ray) = slab_scene(n, d, theta, offset);
        assert!(li(&scene, &ray, 0).x < 1e-3);
    }
}

#[test]
fn fresnel_is_exact_at_normal_incidence_and_total_beyond_the_critical_angle() {
    for n in [1.33f64, 1.5, 2.42] {
        let r0 = ((n - 1.0) / (n + 1.0)).powi(2);
        assert!((fresnel_dielectric(1.0, n) - r0).abs() < 1e-15);
        // The same from inside (cos < 0: the ray arrives from the far side).
        assert!((fresnel_dielectric(-1.0, n) - r0).abs() < 1e-15);
        let critical = (1.0 / n).asin();
        let below = (critical - 1e-6).cos();
        let beyond = (critical + 1e-6).cos();
        assert!(fresnel_dielectric(-below, n) < 1.0);
        assert_eq!(fresnel_dielectric(-beyond, n), 1.0);
        assert_eq!(fresnel_dielectric(-0.1, n), 1.0);
    }
    // Grazing incidence from outside reflects everything.
    assert!((fresnel_dielectric(1e-9, 1.5) - 1.0).abs() < 1e-6);
}

/// A CSG prism: the cube [-1, 1]³ with the corner x + y > 0.5 cut away. A
/// ray along +x at y = 0 enters the left face head-on and meets the cut at
/// 45°: beyond the critical angle of n = 1.5 (41.8°) it is totally
/// reflected down, leaves through the bottom face head-on and sees the
/// target below; at n = 1.2 (critical 56.4°) most of it refracts out.
fn prism(n: f64) -> DVec3 {
    let c = (5.0 + 0.5 / 2f64.sqrt()) / 2f64.sqrt();
    let text = format!(
        r#"{GLOW}
        settings max-depth=8
        material "glass" {{ color 1 1 1; ambient 0; diffuse 0; ior {n} }}
        difference material="glass" {{
            box {{ min -1 -1 -1; max 1 1 1 }}
            transform {{ rotate-z 45; translate {c} {c} 0; box {{ min -5 -5 -5; max 5 5 5 }} }}
        }}
        sphere material="glow" {{ center 0.5 -3 0; radius 0.1 }}
        "#
    );
    let scene = load(&text);
    li(&scene, &Ray::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X), 0)
}

#[test]
fn a_csg_prism_reflects_totally_beyond_the_critical_angle() {
    let tir = prism(1.5);
    let f0 = ((1.5f64 - 1.0) / 2.5).powi(2);
    // Entry and exit faces lose f0 each; the 45° face loses nothing.
    assert!(
        (tir.x - (1.0 - f0).powi(2)).abs() < 0.01,
        "total internal reflection: {tir:?}"
    );
    let partial = prism(1.2);
    assert!(partial.x < 0.3, "below the critical angle: {partial:?}");
}

#[test]
fn absorption_follows_beer_lambert() {
    // Normal incidence through 2 units of glass keeping (0.5, 1, 1) per unit.
    let text = r#"
        settings max-depth=8
        material "white" { color 1 1 1; ambient 1; diffuse 0 }
        material "glass" { color 1 1 1; ambient 0; diffuse 0; ior 1.5; absorption 0.5 1 1 }
        box material="glass" { min -10 -2 -10; max 10 0 10 }
        sphere material="white" { center 0 -4 0; radius 0.5 }
    "#;
    let scene = load(text);
    let down = Ray::new(DVec3::new(0.0, 3.0, 0.0), DVec3::new(0.001, -1.0, 0.002));
    let c = li(&scene, &down, 0);
    assert!((c.x / c.y - 0.25).abs() < 2e-3, "{c:?}");
    assert_eq!(c.y, c.z);
    // Without absorption the red comes through like the green.
    let clear = load(&text.replace("absorption 0.5 1 1", ""));
    let c = li(&clear, &down, 0);
    assert!((c.x - c.y).abs() < 1e-12);
}

#[test]
fn dielectric_keys_are_checked() {
    let bad = |text: &str, key: &str| {
        let e = rootray::scene::format::load_str(text, Path::new("t.kdl")).unwrap_err();
        assert!(e.to_string().contains(key), "{e}");
    };
    bad(r#"material "g" { ior 0 }"#, "`ior`");
    bad(r#"material "g" { ior 1.5; reflect 0.5 }"#, "`reflect`");
    bad(r#"material "g" { absorption 0.5 0.5 0.5 }"#, "`absorption`");
    bad(
        r#"material "g" { ior 1.5; absorption 0 1 1 }"#,
        "`absorption`",
    );
    bad(r#"area-light { center 0 1 0; samples 10 }"#, "`samples`");
    bad(
        r#"area-light shape="rect" { center 0 1 0; edge-u 1 0 0; edge-v 2 0 0 }"#,
        "`edge-v`",
    );
    bad(r#"material "m" { pigment "plaid" }"#, "`pigment`");
    bad(
        r#"material "m" { pigment "gradient" { color-map { stop 1 0 0 0; stop 0 1 1 1 } } }"#,
        "`stop`",
    );
    bad(
        r#"material "m" { pigment "expression" { equation "x +" } }"#,
        "`equation`",
    );
    bad(r#"camera { aperture -1 }"#, "`aperture`");
}

/// A floor point lit by a rectangle light, half of which a wall hides.
fn penumbra(wall: bool, seed: u64) -> DVec3 {
    let wall = if wall {
        "box { min -10 1.9 -10; max 0 2 10 }"
    } else {
        ""
    };
    let text = format!(
        r#"
        material "floor" {{ color 1 1 1; ambient 0; diffuse 1 }}
        area-light shape="rect" {{ center 0 4 0; edge-u 2 0 0; edge-v 0 0 2; samples 16 }}
        plane material="floor" {{ size 40 }}
        {wall}
        "#
    );
    let scene = load(&text);
    li(
        &scene,
        &Ray::new(DVec3::new(0.001, 1.0, 1.0), DVec3::new(-0.001, -1.0, -1.0)),
        seed,
    )
}

#[test]
fn an_area_light_casts_a_soft_shadow_deterministically() {
    for seed in [0, 1, 12345] {
        let open = penumbra(false, seed);
        let half = penumbra(true, seed);
        // The wall hides the strata with x < 0 (two of four columns): with
        // the same seed the visible samples are the same, about half.
        let ratio = half.x / open.x;
        assert!((0.35..0.65).contains(&ratio), "seed {seed}: {ratio}");
        assert_eq!(half, penumbra(true, seed), "not deterministic");
    }
    assert_ne!(penumbra(true, 0), penumbra(true, 1));
}

#[test]
fn the_thin_lens_focuses_its_plane_and_blurs_the_rest() {
    let scene = load("camera { position 0 0 5; look-at 0 0 0; aperture 0.5; focus-distance 4 }");
    let frame = scene.camera.frame(64, 48).unwrap();
    assert!(frame.has_lens());
    let pinhole = frame.ray(20.3, 10.7);
    let at_depth = |r: &Ray, depth: f64| {
        // The view direction is -z: the plane at `depth` is z = 5 - depth.
        let t = (r.origin.z - (5.0 - depth)) / -r.dir.z;
        r.at(t)
    };
    let sharp = at_depth(&pinhole, 4.0);
    let mut spread: f64 = 0.0;
    for (a, b) in [(0.1, 0.2), (0.9, 0.5), (0.4, 0.99), (0.0, 0.0)] {
        let r = frame.lens_ray(20.3, 10.7, a, b);
        assert!((at_depth(&r, 4.0) - sharp).length() < 1e-5);
        spread = spread.max((at_depth(&r, 8.0) - at_depth(&pinhole, 8.0)).length());
    }
    // The circle of confusion at twice the focus distance: up to the lens
    // radius (0.25) times |8 - 4| / 4.
    assert!(spread > 0.1 && spread <= 0.25 + 1e-5, "{spread}");
    // Whole renders are the same for any thread count.
    let text =
        format!("{GLOW}\ncamera {{ position 0 0 5; aperture 0.3 }}\nsphere material=\"glow\"");
    let scene = load(&text);
    let a = accel::build(scene.world.clone(), Backend::Bvh).unwrap();
    let req = |threads| RenderRequest {
        width: 40,
        height: 30,
        spp: 4,
        aov: Aov::Color,
        threads,
    };
    let (one, _) = render(&scene, a.as_ref(), &req(1)).unwrap();
    let (three, _) = render(&scene, a.as_ref(), &req(3)).unwrap();
    assert_eq!(one.pixels, three.pixels);
}

/// The albedo seen along `ray` (ambient 1, no lights).
fn albedo(pigment: &str, shape: &str, ray: Ray, dir: &Path) -> DVec3 {
    let text = format!(
        r#"material "p" {{ ambient 1; diffuse 0; pigment {pigment} }}
        {shape}"#
    );
    let scene = rootray::scene::format::load_str(&text, &dir.join("t.kdl"))
        .unwrap_or_else(|e| panic!("{e}"));
    li(&scene, &ray, 0)
}

#[test]
fn pigments_colour_by_position_and_surface_coordinates() {
    let dir = std::env::temp_dir().join(format!("rootray-pigments-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // (Rays off the axes: the BVH backend misses some exactly axis-aligned
    // rays that Embree hits.)
    let down = |x: f64, z: f64| Ray::new(DVec3::new(x, 5.0, z), DVec3::new(0.0, -1.0, 1e-9));
    let plane = r#"plane material="p" { point 0 0.5 0; size 40 }"#;
    // Checker: unit cells of the two colours, scaled by its transform.
    let checker = r#""checker" { color-a 1 0 0; color-b 0 0 1; scale 2 }"#;
    assert_eq!(albedo(checker, plane, down(0.5, 0.5), &dir), DVec3::X);
    assert_eq!(albedo(checker, plane, down(2.5, 0.5), &dir), DVec3::Z);
    assert_eq!(albedo(checker, plane, down(-0.5, 0.5), &dir), DVec3::Z);
    // Gradient along x through a two-stop colour map, repeating.
    let gradient = r#""gradient" { direction 1 0 0; color-map { stop 0 0 0 0; stop 1 1 2 4 } }"#;
    let g = albedo(gradient, plane, down(0.25, 0.0), &dir);
    assert!((g - DVec3::new(0.25, 0.5, 1.0)).length() < 1e-12, "{g:?}");
    let g = albedo(gradient, plane, down(1.25, 0.0), &dir);
    assert!((g - DVec3::new(0.25, 0.5, 1.0)).length() < 1e-12, "{g:?}");
    // An expression of x, y, z, clamped to [0, 1], through the default map.
    let expr = r#""expression" { equation "x*x + k"; params k=0.1 }"#;
    let e = albedo(expr, plane, down(0.5, 0.0), &dir);
    assert!((e - DVec3::splat(0.35)).length() < 1e-12, "{e:?}");
    assert_eq!(albedo(expr, plane, down(3.0, 0.0), &dir), DVec3::ONE);
    // An image on a sphere by its (u, v): the left half of a 2x1 PNG is
    // red, the right half green (sRGB 255 is linear 1).
    let png = dir.join("halves.png");
    let mut img = image::RgbImage::new(2, 1);
    img.put_pixel(0, 0, image::Rgb([255, 0, 0]));
    img.put_pixel(1, 0, image::Rgb([0, 255, 0]));
    img.save(&png).unwrap();
    let sphere = r#"sphere material="p" { radius 1 }"#;
    let image = r#""image" { file "halves.png" }"#;
    // u = 0.5 + atan2(x, -z) / 2pi: the -x side (u = 0.25) is the red
    // texel's center, the +x side (u = 0.75) the green one's.
    let from = |x: f64| Ray::new(DVec3::new(x * 5.0, 0.0, 0.0), DVec3::new(-x, 1e-9, 0.0));
    let left = albedo(image, sphere, from(-1.0), &dir);
    assert!((left - DVec3::X).length() < 1e-6, "{left:?}");
    let right = albedo(image, sphere, from(1.0), &dir);
    assert!((right - DVec3::Y).length() < 1e-6, "{right:?}");
    // On a mesh by its texture coordinates: an OBJ quad in the x-z plane
    // whose `vt` put the red texel under x < 0 and the green under x > 0;
    // the same quad mirrored in u swaps them.
    for (name, u0, u1, left_is_red) in [("quad.obj", 0.0, 1.0, true), ("flip.obj", 1.0, 0.0, false)]
    {
        std::fs::write(
            dir.join(name),
            format!(
                "v -1 0 1\nv 1 0 1\nv 1 0 -1\nv -1 0 -1\nvt {u0} 0\nvt {u1} 0\nvt {u1} 1\nvt {u0} 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"
            ),
        )
        .unwrap();
        let mesh = format!(r#"mesh "{name}" material="p""#);
        let (red, green) = if left_is_red {
            (DVec3::X, DVec3::Y)
        } else {
            (DVec3::Y, DVec3::X)
        };
        let l = albedo(image, &mesh, down(-0.5, 0.2), &dir);
        assert!((l - red).length() < 1e-6, "{name}: {l:?}");
        let r = albedo(image, &mesh, down(0.5, -0.3), &dir);
        assert!((r - green).length() < 1e-6, "{name}: {r:?}");
    }
    // A glTF triangle's TEXCOORD_0: u = (x + 2) / 4 over the triangle.
    let mut bin = Vec::new();
    for v in [[-2f32, 0.0, 2.0], [2.0, 0.0, 2.0], [0.0, 0.0, -2.0]] {
        bin.extend(v.iter().flat_map(|c| c.to_le_bytes()));
    }
    for t in [[0f32, 0.0], [1.0, 0.0], [0.5, 1.0]] {
        bin.extend(t.iter().flat_map(|c| c.to_le_bytes()));
    }
    std::fs::write(dir.join("tri.bin"), &bin).unwrap();
    let gltf = r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1}}]}],
        "buffers":[{"uri":"tri.bin","byteLength":60}],
        "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[-2,0,-2],"max":[2,0,2]},
                     {"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}]}"#;
    std::fs::write(dir.join("tri.gltf"), gltf).unwrap();
    let mesh = r#"mesh "tri.gltf" material="p""#;
    let l = albedo(image, mesh, down(-1.0, 0.2), &dir);
    assert!((l - DVec3::X).length() < 1e-6, "glTF: {l:?}");
    let r = albedo(image, mesh, down(1.0, 0.2), &dir);
    assert!((r - DVec3::Y).length() < 1e-6, "glTF: {r:?}");
    // A missing image is an error naming the key.
    let text = r#"material "p" { pigment "image" { file "nope.png" } }"#;
    let e = rootray::scene::format::load_str(text, &dir.join("t.kdl")).unwrap_err();
    assert!(e.to_string().contains("`file`"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_glass_scene_renders_the_same_on_both_backends_and_any_thread_count() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/glass.kdl");
    let scene = rootray::scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let req = |threads| RenderRequest {
        width: 64,
        height: 48,
        spp: 4,
        aov: Aov::Color,
        threads,
    };
    let mut images = Vec::new();
    for a in accels(&scene) {
        for threads in [1, 3] {
            let (film, stats) = render(&scene, a.as_ref(), &req(threads)).unwrap();
            assert!(stats.rays.refraction > 0 && stats.rays.shadow > 0);
            images.push(film.pixels);
        }
    }
    for img in &images[1..] {
        assert!(img == &images[0], "backends or thread counts disagree");
    }
}
