//! Instancing by ray transformation: hits on a transformed instance match the
//! same object built in world space (non-uniform scale and shear), t is the
//! world-space t, normals go by the inverse transpose; nested groups flatten
//! with composed transforms; cycles are refused.

mod common;

use std::path::Path;
use std::sync::Arc;

use rootray::accel::{self, Backend};
use rootray::math::{DMat3, DVec3, Ray, Transform};
use rootray::shapes::mesh::TriangleMesh;
use rootray::shapes::sphere::Sphere;
use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};

fn sheared() -> Transform {
    let rows = [
        [1.5, 0.4, 0.0, 0.3],
        [0.0, 0.7, 0.2, 1.0],
        [0.1, 0.0, 1.1, -0.5],
        [0.0, 0.0, 0.0, 1.0],
    ];
    Transform::from_rows(rows).unwrap()
}

fn world_of(geometry: GeometryKind, transform: Transform) -> Arc<World> {
    Arc::new(World {
        prototypes: vec![Prototype {
            name: "p".into(),
            geometries: vec![Geometry {
                kind: geometry,
                material: 0,
            }],
        }],
        instances: vec![Instance {
            prototype: 0,
            transform,
            material: None,
        }]
        .into(),
    })
}

/// The world-space ellipsoid {p : |M⁻¹(p - c)| = 1} as a quadric
/// (p - c)ᵀ Q (p - c) = 1 with Q = M⁻ᵀ M⁻¹, intersected directly.
fn ellipsoid_oracle(xf: &Transform, ray: &Ray) -> Option<(f64, DVec3)> {
    let minv: DMat3 = xf.inv.matrix3;
    let q = minv.transpose() * minv;
    let c = xf.m.translation;
    let oc = ray.origin - c;
    let a = ray.dir.dot(q * ray.dir);
    let b = 2.0 * ray.dir.dot(q * oc);
    let cc = oc.dot(q * oc) - 1.0;
    let disc = b * b - 4.0 * a * cc;
    if disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / (2.0 * a);
    let p = ray.at(t);
    Some((t, (q * (p - c)).normalize()))
}

#[test]
fn transformed_sphere_matches_the_world_space_ellipsoid() {
    let xf = sheared();
    let world = world_of(
        GeometryKind::Shape(Arc::new(Sphere::new(DVec3::ZERO, 1.0))),
        xf,
    );
    let scene = common::scene_of((*world).clone());
    for &backend in Backend::available() {
        let mut checked = 0;
        let accel = accel::build(world.clone(), backend).unwrap();
        for i in 0..40 {
            for j in 0..40 {
                let o = DVec3::new(0.0, 0.0, 6.0);
                let target = xf.m.translation
                    + DVec3::new(-2.0 + 0.1 * i as f64, -2.0 + 0.1 * j as f64, 0.0);
                let ray = Ray::new(o, target - o).rounded_to_f32();
                let oracle = ellipsoid_oracle(&xf, &ray);
                let hit = accel.intersect(&ray, 0.0, f64::INFINITY);
                match (oracle, hit) {
                    (None, None) => {}
                    (Some((t, n)), Some(h)) => {
                        assert!(
                            (h.t() - t).abs() <= 1e-9 * t,
                            "{backend}: t {} vs oracle {t}",
                            h.t()
                        );
                        let sp = scene.world.interaction(&ray, &h);
                        assert!(
                            sp.n.dot(n) > 1.0 - 1e-9,
                            "{backend}: normal {:?} vs {n:?}",
                            sp.n
                        );
                        checked += 1;
                    }
                    // Grazing rays: the two may disagree within rounding.
                    (Some((t, _)), None)
                    | (
                        None,
                        Some(rootray::world::Hit {
                            surface: rootray::shapes::SurfaceHit { t, .. },
                            ..
                        }),
                    ) => {
                        let p = ray.at(t);
                        let r = xf.inv.transform_point3(p).length();
                        assert!(
                            (r - 1.0).abs() < 1e-6,
                            "{backend}: only grazing rays may disagree"
                        );
                    }
                }
            }
        }
        assert!(checked > 300, "{backend}: {checked}");
    }
}

#[test]
fn instanced_mesh_matches_the_mesh_with_the_transform_baked_in() {
    let xf = sheared();
    let mesh = common::icosahedron();
    let baked = TriangleMesh {
        positions: mesh
            .positions
            .iter()
            .map(|p| {
                let q = xf.point(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
                [q.x as f32, q.y as f32, q.z as f32]
            })
            .collect(),
        ..mesh.clone()
    };
    let instanced = world_of(GeometryKind::Mesh(Arc::new(mesh)), xf);
    let flat = world_of(GeometryKind::Mesh(Arc::new(baked)), Transform::IDENTITY);
    for &backend in Backend::available() {
        let a = accel::build(instanced.clone(), backend).unwrap();
        let b = accel::build(flat.clone(), backend).unwrap();
        let mut hits = 0;
        for i in 0..30 {
            for j in 0..30 {
                let o = DVec3::new(0.3, 1.0, 6.0);
                let ray = Ray::new(
                    o,
                    DVec3::new(-1.5 + 0.1 * i as f64, -1.0 + 0.1 * j as f64, 0.0) - o,
                )
                .rounded_to_f32();
                match (
                    a.intersect(&ray, 0.0, f64::INFINITY),
                    b.intersect(&ray, 0.0, f64::INFINITY),
                ) {
                    (Some(x), Some(y)) => {
                        // Baked vertices are rounded to f32: agreement to f32 precision.
                        assert!((x.t() - y.t()).abs() < 1e-5 * x.t(), "{backend}");
                        hits += 1;
                    }
                    (None, None) => {}
                    (x, y) => {
                        // Only silhouette rays may differ, by the vertex rounding.
                        let t = x.or(y).unwrap().t();
                        let p = ray.at(t);
                        let r = xf.inv.transform_point3(p).length();
                        assert!(r > 0.7, "{backend}: interior ray differs ({x:?} vs {y:?})");
                    }
                }
            }
        }
        assert!(hits > 200, "{hits}");
    }
}

#[test]
fn uniform_scale_keeps_world_space_t() {
    let xf = Transform::translate(DVec3::new(0.0, 0.0, -3.0))
        .then(&Transform::scale(DVec3::splat(2.0)).unwrap());
    let world = world_of(
        GeometryKind::Shape(Arc::new(Sphere::new(DVec3::ZERO, 1.0))),
        xf,
    );
    for &backend in Backend::available() {
        let accel = accel::build(world.clone(), backend).unwrap();
        let ray = Ray::new(DVec3::new(0.0, 0.0, 7.0), DVec3::new(0.0, 0.0, -1.0));
        assert_eq!(
            accel.intersect(&ray, 0.0, f64::INFINITY).unwrap().t(),
            8.0,
            "{backend}"
        );
        // Direction of length 4: t is in units of the ray's own direction.
        let ray = Ray::new(DVec3::new(0.0, 0.0, 7.0), DVec3::new(0.0, 0.0, -4.0));
        assert_eq!(
            accel.intersect(&ray, 0.0, f64::INFINITY).unwrap().t(),
            2.0,
            "{backend}"
        );
    }
}

#[test]
fn nested_groups_flatten_with_composed_transforms() {
    let text = r#"
        object "ball" { sphere { radius 0.5 } }
        object "pair" { instance "ball" { translate 1 0 0 }; instance "ball" { translate -1 0 0 } }
        object "quad" { instance "pair" { translate 0 2 0 }; instance "pair" { translate 0 -2 0 } }
        object "top" { instance "quad" { scale 2 } }
        instance "top" { translate 0 0 -10 }
    "#;
    let scene = rootray::scene::format::load_str(text, Path::new("groups.kdl")).unwrap();
    assert_eq!(
        scene.world.instances.len(),
        4,
        "three levels of groups flatten to 4 balls"
    );
    for &backend in Backend::available() {
        let accel = accel::build(scene.world.clone(), backend).unwrap();
        // The ball at (2, 4, -10) after scale 2: radius 1.
        let ray = Ray::new(DVec3::new(2.0, 4.0, 0.0), DVec3::new(0.0, 0.0, -1.0));
        assert_eq!(
            accel.intersect(&ray, 0.0, f64::INFINITY).unwrap().t(),
            9.0,
            "{backend}"
        );
        let miss = Ray::new(DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, 0.0, -1.0));
        assert!(accel.intersect(&miss, 0.0, f64::INFINITY).is_none());
    }
}

#[test]
fn instance_cycles_are_refused_with_the_position() {
    let text = "object \"a\" { sphere; instance \"b\" }\nobject \"b\" { instance \"a\" }\ninstance \"a\"\n";
    let err = rootray::scene::format::load_str(text, Path::new("cycle.kdl")).unwrap_err();
    assert!(err.message.contains("cycle: a -> b -> a"), "{err}");
    assert_eq!(err.line, 2, "{err}");
}

#[test]
fn the_100k_scene_holds_each_definition_once() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/instances-100k.kdl");
    let scene = rootray::scene::load(&path).unwrap();
    assert_eq!(
        scene.world.prototypes.len(),
        3,
        "plane, thing, gem: defined once"
    );
    assert_eq!(scene.world.instances.len(), 1 + 2 * 100_000);
}

#[test]
fn forwarded_groups_give_the_same_hits_as_flattened_ones() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/groups.kdl");
    let text = std::fs::read_to_string(&path).unwrap();
    let forwarded = text
        .replace(
            "object \"grove\" {",
            "object \"grove\" nesting=\"forward\" {",
        )
        .replace("object \"tree\" {", "object \"tree\" nesting=\"forward\" {");
    assert_ne!(text, forwarded);
    let flat = rootray::scene::format::load_str(&text, &path).unwrap();
    let nested = rootray::scene::format::load_str(&forwarded, &path).unwrap();
    assert!(
        nested.world.instances.len() < 10,
        "the grove is one group: {}",
        nested.world.instances.len()
    );
    assert!(
        flat.world.instances.len() > 200,
        "flattened: {}",
        flat.world.instances.len()
    );

    let frame = flat.camera.frame(120, 80).unwrap();
    for &backend in Backend::available() {
        let a = accel::build(flat.world.clone(), backend).unwrap();
        let b = accel::build(nested.world.clone(), backend).unwrap();
        let mut hits = 0;
        for y in 0..80 {
            for x in 0..120 {
                let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
                let (ha, hb) = (
                    a.intersect(&ray, 0.0, f64::INFINITY),
                    b.intersect(&ray, 0.0, f64::INFINITY),
                );
                match (ha, hb) {
                    (Some(p), Some(q)) => {
                        // Array placements are f32 records: flattening rounds
                        // the composed matrix once, forwarding rounds each
                        // level's, so the two place a leaf a few f32 ulps
                        // apart.
                        assert!(
                            (p.t() - q.t()).abs() <= 1e-6 * p.t(),
                            "{backend} {x},{y}: {} vs {}",
                            p.t(),
                            q.t()
                        );
                        assert_eq!(
                            flat.world.material_of(&p),
                            nested.world.material_of(&q),
                            "{backend} {x},{y}"
                        );
                        hits += 1;
                    }
                    (None, None) => {}
                    (p, q) => panic!("{backend} {x},{y}: {p:?} vs {q:?}"),
                }
                let shadow = Ray::new(ray.origin, ray.dir);
                assert_eq!(
                    a.occluded(&shadow, 0.0, 100.0),
                    b.occluded(&shadow, 0.0, 100.0)
                );
            }
        }
        assert!(hits > 5000, "{hits}");
    }
}

/// The boxes of all instances, each prototype's box computed once, are the
/// boxes of the instances one by one (and their union the world's).
#[test]
fn instance_boxes_in_one_pass_equal_the_boxes_one_by_one() {
    let scene =
        rootray::scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/instances.kdl"))
            .unwrap();
    let w = &scene.world;
    let all = w.instance_bounds_all();
    assert_eq!(all.len(), w.instances.len());
    assert!(all.len() > 10);
    for (i, b) in all.iter().enumerate() {
        assert_eq!(*b, w.instance_bounds(i), "instance {i}");
    }
    let union = all
        .iter()
        .fold(rootray::math::Aabb::EMPTY, |u, b| u.union(*b));
    assert_eq!(union, w.bounds());
}

/// `rootray info`'s triangle counts see through forwarded groups: a group
/// of three placed meshes, placed twice, has the mesh's triangles once as
/// unique and six times as instanced, flattened or forwarded.
#[test]
fn forwarded_groups_count_their_triangles() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let scene = |nesting: &str| {
        let text = format!(
            "object \"m\" {{ mesh \"meshes/icosphere.obj\" }}\n\
             object \"g\" nesting=\"{nesting}\" {{\n\
             instance \"m\" {{ translate 0 0 0 }}\ninstance \"m\" {{ translate 3 0 0 }}\ninstance \"m\" {{ translate 6 0 0 }}\n}}\n\
             instance \"g\" {{ translate 0 0 0 }}\ninstance \"g\" {{ translate 0 5 0 }}\n"
        );
        rootray::scene::format::load_str(&text, &dir.join("x.kdl"))
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let (flat, nested) = (scene("flatten"), scene("forward"));
    let (unique, instanced) = flat.world.triangle_count();
    assert!(unique > 0);
    assert_eq!(instanced, 6 * unique);
    assert_eq!(nested.world.triangle_count(), (unique, instanced));
}

/// Arrays of arrays flatten into one run of composed f32 records: element
/// (i, j) of a 4-array of 3-arrays sits at the sum of both offsets, to f32
/// precision, and explicit placements keep their f64 transform exactly.
#[test]
fn arrays_of_arrays_flatten_into_composed_records() {
    let text = r#"
        object "ball" { sphere { radius 0.1 } }
        object "row" { instance-array "ball" { count 3; spacing 0.5 0 0 } }
        instance-array "row" { count 1 4 1; spacing 0 0.25 0; origin 0.1 0.2 0.3 }
        instance "ball" { translate 0.1 0.2 0.3; rotate-y 30 }
    "#;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/inline.kdl");
    let s = rootray::scene::format::load_str(text, &path).unwrap();
    let w = &s.world;
    assert_eq!(w.instances.len(), 1 + 12);
    assert_eq!(w.instances.runs().len(), 1);
    let explicit = w.instances.get(0).transform;
    // Lines apply in the order written: the move, then the turn.
    let exact = Transform::rotate(DVec3::Y, 30.0)
        .unwrap()
        .then(&Transform::translate(DVec3::new(0.1, 0.2, 0.3)));
    assert_eq!(explicit, exact);
    let mut seen: Vec<DVec3> = (1..13)
        .map(|i| w.instances.get(i).transform.point(DVec3::ZERO))
        .collect();
    seen.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
    let mut want = Vec::new();
    for i in 0..3 {
        for j in 0..4 {
            want.push(DVec3::new(0.1 + 0.5 * i as f64, 0.2 + 0.25 * j as f64, 0.3));
        }
    }
    for (p, q) in seen.iter().zip(&want) {
        assert!((*p - *q).abs().max_element() <= 1e-7, "{p} vs {q}");
    }
}

/// Both backends' closest hits over a `w` x `h` frame of the scene's camera
/// (primitive and t bit for bit), and their shadow verdicts from each hit
/// along `dirs` up to `shadow_t`; returns the primitives hit.
fn same_hits_and_shadows(
    s: &rootray::scene::Scene,
    w: u32,
    h: u32,
    dirs: &[DVec3],
    shadow_t: f64,
) -> Vec<rootray::world::PrimRef> {
    let bvh = accel::build(s.world.clone(), Backend::Bvh).unwrap();
    let embree = accel::build(s.world.clone(), Backend::Embree).unwrap();
    let frame = s.camera.frame(w, h).unwrap();
    let mut prims = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
            let (a, b) = (
                bvh.intersect(&ray, 0.0, f64::INFINITY),
                embree.intersect(&ray, 0.0, f64::INFINITY),
            );
            match (a, b) {
                (Some(p), Some(q)) => {
                    assert_eq!(p.prim, q.prim, "{x},{y}");
                    assert_eq!(p.t().to_bits(), q.t().to_bits(), "{x},{y}");
                    prims.push(p.prim);
                    let at = ray.at(p.t());
                    for &dir in dirs {
                        let shadow = Ray::new(at + dir * 1e-3, dir);
                        assert_eq!(
                            bvh.occluded(&shadow, 0.0, shadow_t),
                            embree.occluded(&shadow, 0.0, shadow_t),
                            "shadow {x},{y} {dir}"
                        );
                    }
                }
                (None, None) => {}
                (p, q) => panic!(
                    "{x},{y}: bvh {:?} embree {:?}",
                    p.map(|h| h.t()),
                    q.map(|h| h.t())
                ),
            }
        }
    }
    prims
}

/// The inline scene `text`, checked to be past the clustering threshold (a
/// quarter million instances); `None` where Embree, the reference, is not
/// built in.
fn clustered_scene(text: &str) -> Option<rootray::scene::Scene> {
    if !Backend::available().contains(&Backend::Embree) {
        return None;
    }
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/inline.kdl");
    let s = rootray::scene::format::load_str(text, &path).unwrap();
    assert!(s.world.instances.len() > 1 << 18);
    Some(s)
}

/// Past a quarter million instances the BVH backend builds its top level
/// as Morton-ordered clusters; its hits stay those of Embree, whose
/// instance arrays share nothing with that code, bit for bit.
#[test]
fn a_clustered_top_level_gives_the_embree_hits() {
    let Some(s) = clustered_scene(
        r#"
        camera { position 0 6 -12; look-at 0 0 60; fov 60 }
        object "knot" { torus { major 0.3; minor 0.08 } }
        object "ball" { sphere { radius 0.15 } }
        instance-array "knot" { count 600 1 450; spacing 0.5 1 0.5; origin -150 0 -5; jitter 0.3; random-rotate-y #true; rotate-x 90 }
        instance-array "ball" { count 200 1 100; spacing 1.5 1 1.5; origin -150 0.5 -5; jitter 0.4; seed 7 }
    "#,
    ) else {
        return;
    };
    let hits = same_hits_and_shadows(&s, 96, 64, &[DVec3::new(0.3, 1.0, 0.2)], 100.0).len();
    assert!(hits > 2000, "{hits} hits");
}

/// The clustered top level's trees are cut at Morton bits: here a block
/// that extends along all three axes (so every axis is cut), with three
/// balls at each spot of the grid (equal codes, cut in the middle, and
/// equal hits, which the closest-hit rule must settle the same way on both
/// backends), seen from inside. Hits, instance ids and shadows are
/// Embree's bit for bit.
#[test]
fn a_clustered_block_of_coincident_instances_gives_the_embree_hits() {
    let Some(s) = clustered_scene(
        r#"
        camera { position 1 2.5 -3; look-at 20 12 40; fov 70 }
        object "ball" { sphere { radius 0.3 } }
        object "knot" { torus { major 0.25; minor 0.07 } }
        instance-array "ball" { count 60 3 60; spacing 1 0 1; origin -30 0 -5 }
        instance-array "knot" { count 60 50 90; spacing 1.5 0.7 1.5; origin -30 1 -5; jitter 0.3; random-rotate-y #true; rotate-x 50; seed 5 }
    "#,
    ) else {
        return;
    };
    let dirs = [DVec3::new(0.3, 1.0, 0.2), DVec3::new(-1.0, 0.1, 0.4)];
    let prims = same_hits_and_shadows(&s, 80, 60, &dirs, 60.0);
    let hits = prims.len();
    let balls = prims.iter().filter(|p| p.instance < 60 * 3 * 60).count();
    assert!(hits > 2000 && balls > 100, "{hits} hits, {balls} on balls");
}

/// From the clustering threshold on, Embree places instances through the
/// BVH backend's clustered top level too (asking its prototype scenes from
/// inside it); one below, through its instance arrays. On either side, and
/// for shapes, meshes (whose triangle filters then run in a nested query)
/// and an explicit instance, every AOV is the same pixels on both backends.
#[cfg(feature = "cli")]
#[test]
fn aovs_agree_between_backends_at_the_clustering_threshold() {
    if !Backend::available().contains(&Backend::Embree) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("octa.obj"),
        "v 0.3 0 0\nv -0.3 0 0\nv 0 0.3 0\nv 0 -0.3 0\nv 0 0 0.3\nv 0 0 -0.3\n\
         f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n",
    )
    .unwrap();
    // 2^18 - 1 and 2^18 instances in all.
    for (tori, last) in [(511 * 512, 510), (511 * 512, 511)] {
        let scene = dir.path().join(format!("field-{last}.kdl"));
        std::fs::write(
            &scene,
            format!(
                r#"
settings width=64 height=40 spp=1
background 0.04 0.05 0.08
camera {{ position 0 2.5 -3; look-at 60 0 80; fov 70 }}
point-light {{ position 20 40 30 }}
material "gold" {{ color 0.85 0.65 0.25 }}
object "t" {{ torus material="gold" {{ major 0.3; minor 0.1 }} }}
object "o" {{ mesh "octa.obj" }}
instance-array "t" {{ count 511 1 512; spacing 1 1 1; origin -100 0 -10; jitter 0.25; random-rotate-y #true; seed 3 }}
instance-array "o" {{ count {last} 1 1; spacing 1 1 1; origin -100 0.6 -9.5; jitter 0.2; random-rotate-y #true; seed 4 }}
instance "o" {{ scale 3; translate 2 1 3 }}
"#
            ),
        )
        .unwrap();
        let (s, n) = (scene.to_str().unwrap(), tori + last + 1);
        assert!(n == (1 << 18) - 1 || n == 1 << 18);
        for aov in ["color", "depth", "normal", "id"] {
            let mut images = Vec::new();
            for backend in ["embree", "bvh"] {
                let out = dir.path().join(format!("{last}-{aov}-{backend}.png"));
                let o = common::rootray(&[
                    "render",
                    s,
                    "-o",
                    out.to_str().unwrap(),
                    "--backend",
                    backend,
                    "--aov",
                    aov,
                    "--quiet",
                ]);
                assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                images.push(image::open(&out).unwrap().to_rgb8().into_raw());
            }
            assert!(
                images[0] == images[1],
                "{n} instances, {aov}: the backends differ"
            );
            let lit = images[0].chunks(3).filter(|p| p != &[0, 0, 0]).count();
            assert!(lit > 1000, "{n} instances, {aov}: {lit} pixels drawn");
        }
    }
}

/// Bulk placements are costed before they are allocated: past the memory
/// limit the scene is refused at once, naming the estimate and the limit,
/// for one array and for an array of arrays alike.
#[test]
fn placements_past_the_memory_limit_are_refused_before_allocating() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/inline.kdl");
    let cases = [
        "object \"b\" { sphere {} }\ninstance-array \"b\" { count 512 512 512 }",
        "object \"b\" { sphere {} }\nobject \"r\" { instance-array \"b\" { count 10000 } }\ninstance-array \"r\" { count 1 10000 1 }",
    ];
    for text in cases {
        let start = std::time::Instant::now();
        let err = rootray::scene::format::SceneFile::from_text(text.into(), &path)
            .with_memory_limit(1 << 30)
            .at(0.0)
            .unwrap_err()
            .to_string();
        assert!(err.contains("memory limit of 1.1 GB"), "{err}");
        assert!(err.contains("estimated"), "{err}");
        assert!(start.elapsed().as_secs_f64() < 1.0, "{:?}", start.elapsed());
    }
    let fits = "object \"b\" { sphere {} }\ninstance-array \"b\" { count 100 100 1 }";
    let s = rootray::scene::format::SceneFile::from_text(fits.into(), &path)
        .with_memory_limit(1 << 30)
        .at(0.0)
        .unwrap();
    assert_eq!(s.world.instances.len(), 10_000);
}
