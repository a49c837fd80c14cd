//! glTF node graphs that reuse a mesh become instances of one prototype,
//! not copies: small glTF files written here (JSON + a .bin), a
//! tetrahedron placed by many nodes, by a node graph 18 levels deep, and by
//! `EXT_mesh_gpu_instancing`.

use std::path::PathBuf;
use std::time::Instant;

use rootray::accel::{self, Backend};
use rootray::render::aov::primary_hit;
use rootray::scene::format::load_str;
use rootray::scene::{Scene, SceneError};
use rootray::world::GeometryKind;

/// A closed tetrahedron, outward winding: 4 vertices (48 bytes of f32),
/// 12 u16 indices (24 bytes).
const TETRA_POSITIONS: [f32; 12] = [0., 0., 0., 1., 0., 0., 0., 1., 0., 0., 0., 1.];
const TETRA_INDICES: [u16; 12] = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3];

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("rootray-gltf-instancing-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes `name.gltf` and `name.bin`: the tetrahedron as mesh 0 (accessors
/// 0 and 1), `extra` f32 arrays as further accessors (2, 3, ...; each with
/// its glTF type), `meshes` copies of mesh 0, and the given nodes and roots.
fn write_gltf(
    name: &str,
    nodes: &str,
    roots: &str,
    meshes: usize,
    extra: &[(&[f32], &str)],
) -> PathBuf {
    let mut bin: Vec<u8> = Vec::new();
    bin.extend(TETRA_POSITIONS.iter().flat_map(|v| v.to_le_bytes()));
    bin.extend(TETRA_INDICES.iter().flat_map(|v| v.to_le_bytes()));
    let mut views = vec![
        r#"{"buffer":0,"byteOffset":0,"byteLength":48}"#.to_string(),
        r#"{"buffer":0,"byteOffset":48,"byteLength":24}"#.to_string(),
    ];
    let mut accessors = vec![
        r#"{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,1]}"#
            .to_string(),
        r#"{"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}"#.to_string(),
    ];
    for (data, ty) in extra {
        let width = match *ty {
            "VEC3" => 3,
            "VEC4" => 4,
            _ => 1,
        };
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{},"byteLength":{}}}"#,
            bin.len(),
            4 * data.len()
        ));
        accessors.push(format!(
            r#"{{"bufferView":{},"componentType":5126,"count":{},"type":"{ty}"}}"#,
            views.len() - 1,
            data.len() / width
        ));
        bin.extend(data.iter().flat_map(|v| v.to_le_bytes()));
    }
    let mesh = r#"{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}"#;
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[{roots}]}}],
"nodes":[{nodes}],"meshes":[{}],
"buffers":[{{"uri":"{name}.bin","byteLength":{}}}],"bufferViews":[{}],"accessors":[{}],
"extensionsUsed":["EXT_mesh_gpu_instancing"]}}"#,
        vec![mesh; meshes].join(","),
        bin.len(),
        views.join(","),
        accessors.join(",")
    );
    let d = dir();
    std::fs::write(d.join(format!("{name}.bin")), &bin).unwrap();
    let path = d.join(format!("{name}.gltf"));
    std::fs::write(&path, json).unwrap();
    path
}

fn load(text: &str) -> Result<Scene, SceneError> {
    load_str(text, &dir().join("test.kdl"))
}

fn unique_meshes(s: &Scene) -> usize {
    s.world
        .prototypes
        .iter()
        .flat_map(|p| &p.geometries)
        .filter(|g| matches!(g.kind, GeometryKind::Mesh(_)))
        .count()
}

/// Nodes 0..n, each placing mesh `mesh_of(k)` at x = 2k.
fn row(n: usize, mesh_of: impl Fn(usize) -> usize) -> (String, String) {
    let nodes: Vec<String> = (0..n)
        .map(|k| format!(r#"{{"mesh":{},"translation":[{},0,0]}}"#, mesh_of(k), 2 * k))
        .collect();
    let roots: Vec<String> = (0..n).map(|k| k.to_string()).collect();
    (nodes.join(","), roots.join(","))
}

const CAMERA: &str = "camera { position 5 1.5 -4; look-at 5 0.3 0; fov 100 }\n";

/// Primary hits of both backends at 64x48: `(t, instance)` per pixel.
fn hits(s: &Scene) -> Vec<Vec<Option<f64>>> {
    let frame = s.camera.frame(64, 48).unwrap();
    [Backend::Embree, Backend::Bvh]
        .into_iter()
        .filter(|b| cfg!(feature = "embree") || *b == Backend::Bvh)
        .map(|b| {
            let accel = accel::build(s.world.clone(), b).unwrap();
            (0..48)
                .flat_map(|y| (0..64).map(move |x| (x, y)))
                .map(|(x, y)| primary_hit(accel.as_ref(), &frame, x, y).map(|h| h.t()))
                .collect()
        })
        .collect()
}

#[test]
fn nodes_reusing_a_mesh_become_instances_of_one_prototype() {
    const N: usize = 6;
    let (nodes, roots) = row(N, |_| 0);
    let shared = write_gltf("shared", &nodes, &roots, 1, &[]);
    let s = load(&format!("{CAMERA}mesh \"{}\"", shared.display())).unwrap();
    assert_eq!(unique_meshes(&s), 1);
    assert_eq!(s.world.instances.len(), N);
    assert_eq!(s.world.triangle_count(), (4, 4 * N));

    // The same placements as N distinct meshes, each used once, are baked
    // into copies: the same picture, pixel for pixel.
    let (nodes, roots) = row(N, |k| k);
    let copies = write_gltf("copies", &nodes, &roots, N, &[]);
    let c = load(&format!("{CAMERA}mesh \"{}\"", copies.display())).unwrap();
    assert_eq!(unique_meshes(&c), N);
    assert_eq!(c.world.instances.len(), 1);
    assert_eq!(c.world.triangle_count(), (4 * N, 4 * N));
    let (a, b) = (hits(&s), hits(&c));
    let mut hit = 0;
    for (a, b) in a.iter().zip(&b) {
        for (p, q) in a.iter().zip(b) {
            match (p, q) {
                (Some(p), Some(q)) => {
                    hit += 1;
                    assert!((p - q).abs() <= 1e-9 * p.abs(), "t {p} vs {q}");
                }
                (None, None) => {}
                _ => panic!("instanced {p:?} vs baked {q:?}"),
            }
        }
    }
    // (The row fills about 80 of the 64x48 pixels, per backend compared.)
    assert!(hit > 50 * a.len(), "{hit} hits over {} backends", a.len());

    // Inside an object placed by an instance array: one level, N x 3.
    let s = load(&format!(
        "object \"e\" {{ mesh \"{}\" }}\ninstance-array \"e\" {{ count 3; spacing 0 0 5 }}",
        shared.display()
    ))
    .unwrap();
    assert_eq!(s.world.instances.len(), 3 * N);
    assert_eq!(s.world.triangle_count(), (4, 12 * N));
    assert_eq!(s.world.prototypes.len(), 1);

    // As one solid the file is one mesh: every placement a merged copy.
    let s = load(&format!(
        "difference {{ mesh \"{}\"; sphere {{ center 0 0 0; radius 0.2 }} }}",
        shared.display()
    ))
    .unwrap();
    assert_eq!(s.world.instances.len(), 1);
}

/// Level k holds nodes 2k and 2k+1 (the second moved along x by 2^k), each
/// with both nodes of level k+1 as children; the last level places the
/// mesh. Every path through the graph is one placement: 2^levels of them.
fn deep_graph(name: &str, levels: usize) -> PathBuf {
    let mut nodes = Vec::new();
    for k in 0..levels {
        let children = if k + 1 < levels {
            format!(r#","children":[{},{}]"#, 2 * k + 2, 2 * k + 3)
        } else {
            r#","mesh":0"#.to_string()
        };
        nodes.push(format!(r#"{{"translation":[0,0,0]{children}}}"#));
        nodes.push(format!(
            r#"{{"translation":[{},0,0]{children}}}"#,
            1u64 << k
        ));
    }
    write_gltf(name, &nodes.join(","), "0,1", 1, &[])
}

#[test]
fn a_deep_node_graph_costs_instance_records_not_copies() {
    let deep = deep_graph("deep", 18);
    let start = Instant::now();
    let s = load(&format!("mesh \"{}\"", deep.display())).unwrap();
    let took = start.elapsed();
    assert_eq!(s.world.instances.len(), 1 << 18);
    assert_eq!(s.world.triangle_count(), (4, 4 << 18));
    assert_eq!(unique_meshes(&s), 1);
    eprintln!("2^18 placements of one mesh: loaded in {took:?}");
    // Every x position 0..2^18 is met once.
    let mut xs: Vec<i64> = s
        .world
        .instances
        .iter()
        .map(|p| p.transform.m.translation.x as i64)
        .collect();
    xs.sort_unstable();
    assert!(xs.iter().enumerate().all(|(i, &x)| x == i as i64));

    // Beyond the importer's visit limit: refused, located at the node.
    let e = match load(&format!(
        "\n  mesh \"{}\"",
        deep_graph("deeper", 21).display()
    )) {
        Ok(_) => panic!("2^21 placements should be refused"),
        Err(e) => e,
    };
    assert_eq!((e.line, e.col, e.key.as_deref()), (2, 3, Some("mesh")));
    assert!(e.message.contains("node visits"), "{e}");
}

#[test]
fn gpu_instancing_gives_one_run_of_records() {
    let t: &[f32] = &[0., 0., 0., 3., 0., 0., 0., 0., 4.];
    // Identity, a quarter turn about y, a half turn about x.
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let r: &[f32] = &[0., 0., 0., 1., 0., h, 0., h, 1., 0., 0., 0.];
    let sc: &[f32] = &[1., 1., 1., 2., 2., 2., 1., 1., 1.];
    let node = r#"{"mesh":0,"translation":[0,10,0],
        "extensions":{"EXT_mesh_gpu_instancing":{"attributes":{"TRANSLATION":2,"ROTATION":3,"SCALE":4}}}}"#;
    let path = write_gltf(
        "gpu",
        node,
        "0",
        1,
        &[(t, "VEC3"), (r, "VEC4"), (sc, "VEC3")],
    );
    let s = load(&format!("mesh \"{}\"", path.display())).unwrap();
    assert_eq!(s.world.instances.len(), 3);
    assert_eq!(s.world.instances.runs().len(), 1);
    assert_eq!(s.world.triangle_count(), (4, 12));
    let p: Vec<_> = s.world.instances.iter().map(|p| p.transform).collect();
    let close =
        |a: rootray::math::DVec3, b: [f64; 3]| (a - rootray::math::DVec3::from(b)).length() < 1e-6;
    // Vertex (1, 0, 0) of each instance: the node's translation after the
    // instance's own scale, rotation and translation.
    let v = rootray::math::DVec3::X;
    assert!(close(p[0].point(v), [1., 10., 0.]), "{:?}", p[0].point(v));
    assert!(close(p[1].point(v), [3., 10., -2.]), "{:?}", p[1].point(v));
    assert!(close(p[2].point(v), [1., 10., 4.]), "{:?}", p[2].point(v));

    // Listed as required, the extension is still read.
    let text = std::fs::read_to_string(&path).unwrap().replace(
        r#""extensionsUsed""#,
        r#""extensionsRequired":["EXT_mesh_gpu_instancing"],"extensionsUsed""#,
    );
    let required = path.with_file_name("gpu-required.gltf");
    std::fs::write(&required, text).unwrap();
    let s = load(&format!("mesh \"{}\"", required.display())).unwrap();
    assert_eq!(s.world.instances.len(), 3);

    // Attributes of different lengths are refused, naming the node.
    let bad = node.replace(r#""SCALE":4"#, r#""SCALE":0"#);
    let path = write_gltf(
        "gpu-bad",
        &bad,
        "0",
        1,
        &[(t, "VEC3"), (r, "VEC4"), (sc, "VEC3")],
    );
    let e = match load(&format!("mesh \"{}\"", path.display())) {
        Ok(_) => panic!("mismatched attributes should be refused"),
        Err(e) => e,
    };
    assert!(
        e.message.contains("node 0") && e.message.contains("SCALE"),
        "{e}"
    );
}
