//! The KDL scene format and the mesh importers: every error names
//! file:line:col and the key, garbage never panics, instance transforms
//! compose in the documented order, and real third-party OBJ/glTF files
//! (fetched by scripts/fetch-assets.sh) import, or fail cleanly when broken.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use proptest::prelude::*;
use rootray::math::DVec3;
use rootray::scene::format::load_str;
use rootray::scene::{Scene, SceneError};
use rootray::world::GeometryKind;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Loads `text` as if it were the file `<repo>/test.kdl`, so relative mesh
/// paths resolve from the repository root.
fn load(text: &str) -> Result<Scene, SceneError> {
    load_str(text, &root().join("test.kdl"))
}

fn fails(text: &str) -> SceneError {
    match load(text) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

/// Asserts the error's line, column, key and a fragment of its message.
#[track_caller]
fn assert_error(text: &str, line: usize, col: usize, key: &str, fragment: &str) {
    let e = fails(text);
    assert_eq!(
        (e.line, e.col, e.key.as_deref()),
        (line, col, Some(key)),
        "wrong position or key in: {e}"
    );
    assert!(e.message.contains(fragment), "`{fragment}` not in: {e}");
    assert_eq!(e.file, root().join("test.kdl"));
    // The rendered form leads with file:line:col.
    assert!(
        e.to_string()
            .contains(&format!("test.kdl:{line}:{col}: `{key}`")),
        "{e}"
    );
}

// --- the shipped scenes ------------------------------------------------------

/// Geometries as placed: each instance's prototype's geometries.
fn placed_geometries(w: &rootray::world::World) -> usize {
    w.instances
        .iter()
        .map(|i| w.prototypes[i.prototype as usize].geometries.len())
        .sum()
}

#[test]
fn shipped_scenes_load() {
    // (scene, instances, geometries as placed): the primitives written at
    // the top level are one object placed once.
    for (name, instances, placed) in [
        ("spheres", 1, 5),
        ("meshes", 7, 7),
        ("instances", 51, 101),
        ("showcase", 4, 12),
    ] {
        let scene = rootray::scene::load(&root().join(format!("scenes/{name}.kdl")))
            .unwrap_or_else(|e| panic!("{e}"));
        let w = &scene.world;
        assert_eq!(
            (w.instances.len(), placed_geometries(w)),
            (instances, placed),
            "{name}"
        );
        assert!(!scene.lights.is_empty(), "{name}");
        assert_eq!(scene.materials.len(), scene.material_names.len());
    }
}

#[test]
fn values_and_defaults() {
    let s = load(
        r#"
        settings width=320 height=200 spp=8 max-depth=2
        background 0.1 0.2 0.3
        camera { position 1 2 3; look-at 0 0 0; fov 60; fov-axis "horizontal" }
        point-light { position 0 5 0; color 1 0.5 0.25; intensity 2; falloff #true }
        directional-light { direction 0 -1 0 }
        material "m" { color 1 0 0; reflect 0.5 }
        sphere radius=2 material="m" { center 0 1 0 }
        plane
        "#,
    )
    .unwrap();
    assert_eq!(
        (
            s.options.width,
            s.options.height,
            s.options.spp,
            s.options.max_depth
        ),
        (320, 200, 8, 2)
    );
    assert_eq!(s.background, DVec3::new(0.1, 0.2, 0.3));
    assert_eq!(s.camera.fov, 60.0);
    assert_eq!(
        s.camera.fov_axis,
        rootray::scene::camera::FovAxis::Horizontal
    );
    match &s.lights[0] {
        rootray::scene::light::Light::Point { color, falloff, .. } => {
            assert_eq!(
                *color,
                DVec3::new(2.0, 1.0, 0.5),
                "color is multiplied by intensity"
            );
            assert!(falloff);
        }
        l => panic!("{l:?}"),
    }
    assert_eq!(s.material_names, ["default", "m"]);
    assert_eq!(s.materials[1].reflect, 0.5);
    assert_eq!(
        s.materials[1].ambient,
        rootray::scene::material::Material::default().ambient
    );
    let w = &s.world;
    // Both top-level primitives in one object, placed once.
    assert_eq!((w.prototypes.len(), w.instances.len()), (1, 1));
    assert_eq!(w.prototypes[0].geometries.len(), 2);
    assert_eq!(w.prototypes[0].geometries[0].material, 1);
    assert_eq!(
        w.prototypes[0].geometries[1].material, 0,
        "default material"
    );
    let b = w.prototypes[0].geometries[0].bounds();
    assert_eq!((b.min.y, b.max.y), (-1.0, 3.0));
    let plane = w.prototypes[0].geometries[1].bounds();
    assert_eq!(plane.max.x, 50.0, "default plane size 100");
}

#[test]
fn default_material_can_be_redefined_once() {
    let s = load(r#"material "default" { color 0 1 0 }"#).unwrap();
    assert_eq!(s.materials.len(), 1);
    assert_eq!(s.materials[0].color, DVec3::Y);
    assert_error(
        "material \"default\" { color 0 1 0 }\nmaterial \"default\" { color 1 0 0 }",
        2,
        1,
        "material",
        "defined twice",
    );
}

// --- errors: position, key, message ------------------------------------------

#[test]
fn unknown_keys() {
    assert_error(
        "object \"a\" {\n    sphere { center 0 0 0; radiu 1 }\n}",
        2,
        28,
        "radiu",
        "unknown key `radiu` in `sphere`; expected one of: center, radius, material",
    );
    assert_error("sphere radiu=1", 1, 8, "radiu", "unknown key `radiu`");
    assert_error(
        "\n\nspher { }",
        3,
        1,
        "spher",
        "unknown key `spher` at the top level",
    );
    assert_error(
        "camera {\n  positon 0 0 1\n}",
        2,
        3,
        "positon",
        "expected one of: position,",
    );
    assert_error(
        "object \"a\" { camera }",
        1,
        14,
        "camera",
        "unknown key `camera` in `object`",
    );
    assert_error(
        "object \"a\" { sphere }\ninstance \"a\" { skew 1 }",
        2,
        16,
        "skew",
        "unknown key",
    );
}

#[test]
fn missing_and_repeated_keys() {
    assert_error(
        "point-light { color 1 1 1 }",
        1,
        1,
        "position",
        "`point-light` needs `position`",
    );
    assert_error("directional-light", 1, 1, "direction", "needs `direction`");
    assert_error(
        "sphere { radius 1; radius 2 }",
        1,
        20,
        "radius",
        "given twice",
    );
    assert_error(
        "sphere radius=1 { radius 2 }",
        1,
        19,
        "radius",
        "given twice",
    );
    assert_error("camera\ncamera", 2, 1, "camera", "given twice");
    assert_error(
        "object { sphere }",
        1,
        1,
        "object",
        "takes one argument, found 0",
    );
    assert_error("object \"a\" { }", 1, 1, "object", "no primitives");
    assert_error(
        "object \"a\" { sphere }\nobject \"a\" { sphere }",
        2,
        1,
        "object",
        "defined twice",
    );
    assert_error("sphere 1 2 3", 1, 8, "sphere", "takes no arguments");
}

// The keys a node accepts are the keys its decoder reads: whatever it did not
// read (a key, a positional argument) is refused after it returns, wherever the
// node is nested.

#[test]
fn unread_keys_are_refused_with_the_keys_the_decoder_read() {
    assert_error(
        "torus { major 1; minr 0.2 }",
        1,
        18,
        "minr",
        "unknown key `minr` in `torus`; expected one of: major, minor, solver, material",
    );
    // A key of another primitive is unknown here.
    assert_error(
        "sphere { radii 1 2 3 }",
        1,
        10,
        "radii",
        "unknown key `radii` in `sphere`",
    );
    assert_error(
        "settings width=8 colour=1",
        1,
        18,
        "colour",
        "unknown key `colour` in `settings`; expected one of: width, height, spp, max-depth, fps",
    );
    assert_error(
        "point-light { position 0 1 0; colour 1 1 1 }",
        1,
        31,
        "colour",
        "unknown key `colour` in `point-light`",
    );
    assert_error(
        "material \"m\" { color 1 0 0; shine 2 }",
        1,
        29,
        "shine",
        "unknown key `shine` in `material`",
    );
    assert_error(
        "object \"a\" { sphere }\ninstance-array \"a\" { count 2; spaceing 1 1 1 }",
        2,
        31,
        "spaceing",
        "unknown key `spaceing` in `instance-array`",
    );
}

#[test]
fn unread_keys_inside_composites_are_refused() {
    assert_error(
        "union {\n  sphere\n  box\n  colour \"red\"\n}",
        4,
        3,
        "colour",
        "unknown key `colour` in `union`; expected one of: sphere, plane, mesh, box,",
    );
    assert_error(
        "difference {\n  box\n  sphere { radiu 1 }\n}",
        3,
        12,
        "radiu",
        "unknown key `radiu` in `sphere`; expected one of: center, radius, material",
    );
    assert_error(
        "transform { translate 1 0 0; skew 1; sphere }",
        1,
        30,
        "skew",
        "unknown key `skew` in `transform`",
    );
    // Operands are nodes: a property of the same name is not an operand.
    assert_error(
        "union sphere=1 { sphere; box }",
        1,
        7,
        "sphere",
        "a node of its own",
    );
}

#[test]
fn unread_keys_inside_blob_members_are_refused() {
    assert_error(
        "blob {\n  point { center 0 0 0; radiu 1 }\n}",
        2,
        25,
        "radiu",
        "unknown key `radiu` in `point`; expected one of: kernel, radius, b, d, cutoff, weight, center, material",
    );
    // Each member kind takes its own skeleton keys only.
    assert_error(
        "blob { point { from 0 0 0 } }",
        1,
        16,
        "from",
        "unknown key `from` in `point`",
    );
    assert_error(
        "blob { sum { max { segment { from 0 0 0; to 1 0 0; center 0 0 0 } } } }",
        1,
        52,
        "center",
        "unknown key `center` in `segment`",
    );
    // An ellipsoid takes rotations, not the other transform lines.
    assert_error(
        "blob { ellipsoid { rotate-x 10; translate 1 0 0 } }",
        1,
        33,
        "translate",
        "unknown key `translate` in `ellipsoid`",
    );
    assert_error(
        "blob { implicit { equation \"x\"; bounds 0 0 0 1 1 1; kernel \"gaussian\" } }",
        1,
        53,
        "kernel",
        "unknown key `kernel` in `implicit`",
    );
    // The transform lines of a blob are similarities: no matrix.
    assert_error(
        "blob { point; matrix 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 }",
        1,
        15,
        "matrix",
        "`matrix` is not allowed in a blob",
    );
}

#[test]
fn single_keys_given_twice_are_refused() {
    assert_error(
        "torus { major 1; minor 0.2; major 2 }",
        1,
        29,
        "major",
        "`major` is given twice in `torus`",
    );
    assert_error(
        "quadric form=\"sphere\" { form \"ellipsoid\" }",
        1,
        25,
        "form",
        "`form` is given twice in `quadric`",
    );
    // Also for a key whose presence is all the decoder asks about.
    assert_error(
        "superellipsoid { shape 1 1; exponents 2 2 2; exponents 2 2 2 }",
        1,
        46,
        "exponents",
        "`exponents` is given twice",
    );
    assert_error(
        "blob { point { center 0 0 0; center 1 0 0 } }",
        1,
        30,
        "center",
        "`center` is given twice in `point`",
    );
    assert_error(
        "object \"a\" { sphere }\ninstance \"a\" { material \"default\"; material \"default\" }",
        2,
        36,
        "material",
        "`material` is given twice in `instance`",
    );
    assert_error(
        "object \"a\" nesting=\"flatten\" { sphere; nesting \"forward\" }",
        1,
        40,
        "nesting",
        "`nesting` is given twice in `object`",
    );
}

#[test]
fn repeatable_keys_may_repeat() {
    let t = instance_transform("translate 1 0 0; translate 0 2 0; rotate-z 90; rotate-z 90");
    let origin = t.point(DVec3::ZERO);
    assert!(
        (origin - DVec3::new(-1.0, -2.0, 0.0)).length() < 1e-12,
        "{origin:?}"
    );
    let s = load(
        "union { sphere; sphere { center 1 0 0 }; box }
        object \"a\" { sphere; sphere; instance \"b\"; instance \"b\" }
        object \"b\" { box }
        instance \"a\"",
    )
    .unwrap();
    assert_eq!(s.world.instances.len(), 4);
    for text in [
        "blob { point; point { center 1 0 0 }; sum { point; point }; translate 1 0 0; translate 0 1 0 }",
        "blob { ellipsoid { rotate-x 10; rotate-x 20; rotate-y 5 } }",
    ] {
        load(text).unwrap_or_else(|e| panic!("{text}: {e}"));
    }
}

#[test]
fn keys_read_only_in_some_branches_are_accepted() {
    for text in [
        "superellipsoid { shape 1 0.5 }",
        "superellipsoid { exponents 2 2 2 }",
        "quadric { coefficients 1 1 1 0 0 0 0 0 0 -1; clip -1 -1 -1 1 1 1 }",
        "quadric { form \"cylinder\"; radius 0.5; clip-z -1 1 }",
        "quadric { form \"ellipsoid\"; radii 1 2 3 }",
        "algebraic { equation \"x^2 + y^2 + z^2 - 1\"; bounds -1 -1 -1 1 1 1; normal \"central-difference\"; normal-step 0.001 }",
    ] {
        load(text).unwrap_or_else(|e| panic!("{text}: {e}"));
    }
}

#[test]
fn unread_positional_arguments_are_refused() {
    assert_error(
        "torus 1 { major 2 }",
        1,
        7,
        "torus",
        "`torus` takes no arguments (write values as children, e.g. `radius 1`), found 1",
    );
    assert_error(
        "mesh \"scenes/meshes/icosphere.obj\" \"again.obj\"",
        1,
        36,
        "mesh",
        "`mesh` takes one argument, found 2",
    );
    assert_error(
        "object \"a\" \"b\" { sphere }",
        1,
        12,
        "object",
        "`object` takes one argument, found 2",
    );
    assert_error(
        "union { sphere 2; box }",
        1,
        16,
        "sphere",
        "`sphere` takes no arguments",
    );
    assert_error(
        "blob { point 1 }",
        1,
        14,
        "point",
        "`point` takes no arguments",
    );
    assert_error(
        "object \"a\" { sphere }\ninstance \"a\" \"b\"",
        2,
        14,
        "instance",
        "`instance` takes one argument, found 2",
    );
}

#[test]
fn bad_values() {
    assert_error("sphere { radius #nan }", 1, 17, "radius", "must be finite");
    assert_error(
        "sphere { center 0 #inf 0 }",
        1,
        19,
        "center",
        "must be finite",
    );
    assert_error("sphere { center 0 1e31 0 }", 1, 19, "center", "too large");
    assert_error("sphere { radius -1 }", 1, 10, "radius", "must be positive");
    assert_error("sphere { radius 0 }", 1, 10, "radius", "must be positive");
    // A string where a number goes is an expression; the error points into it.
    assert_error(
        "sphere { radius \"2*one\" }",
        1,
        20,
        "radius",
        "unknown name `one`",
    );
    assert_error(
        "sphere { radius #true }",
        1,
        17,
        "radius",
        "must be a number, found a boolean",
    );
    assert_error(
        "sphere { center 0 0 }",
        1,
        10,
        "center",
        "takes 3 numbers, found 2",
    );
    assert_error("sphere { center x=1 }", 1, 17, "center", "plain arguments");
    assert_error("plane { normal 0 0 0 }", 1, 9, "normal", "non-zero vector");
    assert_error("plane { size 0 }", 1, 9, "size", "positive");
    assert_error("settings width=0", 1, 10, "width", "in 1..=65536");
    assert_error("settings width=1.5", 1, 10, "width", "must be an integer");
    assert_error("settings spp=65537", 1, 10, "spp", "in 1..=65536");
    assert_error(
        "settings width=65536 height=65536",
        1,
        1,
        "settings",
        "pixels",
    );
    assert_error("camera { fov 180 }", 1, 10, "fov", "between 0 and 180");
    assert_error(
        "camera { fov-axis \"diagonal\" }",
        1,
        10,
        "fov-axis",
        "\"vertical\" or \"horizontal\"",
    );
    assert_error(
        "camera { position 0 0 0; look-at 0 0 0 }",
        1,
        1,
        "camera",
        "equals `look-at`",
    );
    assert_error("camera { up 0 0 -1 }", 1, 1, "camera", "parallel");
    assert_error(
        "point-light { position 0 0 0; falloff 1 }",
        1,
        39,
        "falloff",
        "#true or #false",
    );
    assert_error(
        "point-light { position 0 0 0; intensity -1 }",
        1,
        31,
        "intensity",
        "non-negative",
    );
    assert_error(
        "material \"m\" { reflect 1.5 }",
        1,
        16,
        "reflect",
        "in [0, 1]",
    );
    assert_error(
        "material \"m\" { color -1 0 0 }",
        1,
        16,
        "color",
        "non-negative",
    );
    assert_error("background 1 1", 1, 1, "background", "takes 3 numbers");
    assert_error(
        "material 3 { }",
        1,
        10,
        "material",
        "must be followed by a name string",
    );
}

#[test]
fn bad_references() {
    assert_error(
        "material \"red\"\nsphere material=\"blue\"",
        2,
        8,
        "material",
        "unknown material `blue`; defined: default, red",
    );
    assert_error(
        "object \"ball\" { sphere }\ninstance \"bal\"",
        2,
        1,
        "instance",
        "unknown object `bal`; defined: ball",
    );
    assert_error(
        "object \"ball\" { sphere }\ninstance \"ball\" { material \"x\" }",
        2,
        19,
        "material",
        "unknown material `x`",
    );
}

#[test]
fn bad_transforms() {
    let obj = "object \"a\" { sphere }\n";
    assert_error(
        &format!("{obj}instance \"a\" {{ scale 0 }}"),
        2,
        16,
        "scale",
        "must not be zero",
    );
    assert_error(
        &format!("{obj}instance \"a\" {{ scale 1 2 }}"),
        2,
        16,
        "scale",
        "1 or 3 numbers",
    );
    assert_error(
        &format!("{obj}instance \"a\" {{ rotate 0 0 0 90 }}"),
        2,
        16,
        "rotate",
        "non-zero axis",
    );
    assert_error(
        &format!("{obj}instance \"a\" {{\n  matrix 1 0 0 0  0 1 0 0  0 0 0 0  0 0 0 1\n}}"),
        3,
        3,
        "matrix",
        "invertible affine",
    );
    assert_error(
        &format!("{obj}instance \"a\" {{ matrix 1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1 }}"),
        2,
        16,
        "matrix",
        "last row 0 0 0 1",
    );
    assert_error(
        &format!("{obj}instance \"a\" {{ scale 1e-60; scale 1e-60 }}"),
        2,
        1,
        "instance",
        "composed transform is singular",
    );
}

#[test]
fn syntax_errors_have_positions() {
    let e = fails("sphere {\n  center 0 0 0\n");
    assert_eq!((e.line, e.col), (1, 8), "{e}");
    assert!(e.message.starts_with("KDL syntax error"), "{e}");
    let e = fails("sphere { center 0 0 0 }\nsphere \"unterminated");
    assert_eq!(e.line, 2, "{e}");
}

#[test]
fn nesting_is_limited_before_parsing() {
    let deep = "a {".repeat(100_000);
    let e = fails(&deep);
    assert_eq!((e.line, e.col), (1, 3 * 257), "{e}");
    assert!(e.message.contains("nesting"), "{e}");
}

#[test]
fn unreadable_file() {
    let e = rootray::scene::load(Path::new("/nonexistent/scene.kdl")).unwrap_err();
    assert_eq!((e.line, e.key.as_deref()), (0, None));
    assert!(e.message.contains("cannot read"), "{e}");
}

// --- no panics on any input --------------------------------------------------

fn valid_scenes() -> Vec<String> {
    ["spheres", "meshes", "instances", "showcase"]
        .iter()
        .map(|n| std::fs::read_to_string(root().join(format!("scenes/{n}.kdl"))).unwrap())
        .collect()
}

/// Edits a valid scene at a byte position (clamped to a char boundary).
fn mutate(text: &str, pos: usize, op: u8, with: &str) -> String {
    let mut at = pos % (text.len() + 1);
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let mut end = (at + 1 + (pos % 7)).min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    match op % 3 {
        0 => format!("{}{}", &text[..at], &text[end..]),
        1 => format!("{}{with}{}", &text[..at], &text[at..]),
        _ => format!("{}{with}{}", &text[..at], &text[end..]),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = load(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn mutated_scenes_never_panic(
        which in 0usize..4,
        edits in proptest::collection::vec(
            (any::<usize>(), any::<u8>(), prop::sample::select(vec![
                "{", "}", ";", "\"", "0", "-1", "#nan", "#inf", "1e400", "-0", "=", " ", "\n",
                "radius", "mesh \"meshes/none.obj\"", "instance \"knot\"", "scale 0",
                "matrix 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1", "/*", "//", "é", "(t)", "#null",
            ])),
            1..6,
        ),
    ) {
        let mut text = valid_scenes()[which].clone();
        for (pos, op, with) in edits {
            text = mutate(&text, pos, op, with);
        }
        // As if the scene were in scenes/, so its mesh paths resolve.
        let _ = load_str(&text, &root().join("scenes/mutated.kdl"));
    }
}

// --- transforms --------------------------------------------------------------

fn instance_transform(body: &str) -> rootray::math::Transform {
    let s = load(&format!(
        "object \"a\" {{ sphere }}\ninstance \"a\" {{ {body} }}"
    ))
    .unwrap();
    s.world.instances.get(0).transform
}

#[test]
fn transforms_compose_in_written_order() {
    let p = DVec3::X;
    let near = |a: DVec3, b: DVec3| (a - b).length() < 1e-12;
    // Each line applies after the ones above it.
    assert!(near(
        instance_transform("scale 2; translate 1 0 0").point(p),
        DVec3::new(3.0, 0.0, 0.0)
    ));
    assert!(near(
        instance_transform("translate 1 0 0; scale 2").point(p),
        DVec3::new(4.0, 0.0, 0.0)
    ));
    assert!(near(
        instance_transform("rotate-z 90; translate 0 0 5").point(p),
        DVec3::new(0.0, 1.0, 5.0)
    ));
    assert!(near(
        instance_transform("translate 0 0 5; rotate-y 90").point(p),
        DVec3::new(5.0, 0.0, -1.0)
    ));
    assert!(near(
        instance_transform("rotate 0 0 1 90").point(p),
        DVec3::Y
    ));
    assert!(near(
        instance_transform("scale 1 2 3").point(DVec3::ONE),
        DVec3::new(1.0, 2.0, 3.0)
    ));
    // matrix is row-major: the translation is the last column.
    let m = instance_transform("matrix 1 0 0 7  0 1 0 8  0 0 1 9  0 0 0 1");
    assert!(near(m.point(DVec3::ZERO), DVec3::new(7.0, 8.0, 9.0)));
    let id = instance_transform("");
    assert!(id.is_identity());
}

#[test]
fn instance_material_override() {
    let s = load("material \"m\"\nobject \"a\" { sphere }\ninstance \"a\" { material \"m\" }\ninstance \"a\"")
        .unwrap();
    assert_eq!(s.world.instances.get(0).material, Some(1));
    assert_eq!(s.world.instances.get(1).material, None);
}

// --- meshes we ship ----------------------------------------------------------

fn meshes_of(s: &Scene) -> Vec<&rootray::shapes::mesh::TriangleMesh> {
    s.world
        .prototypes
        .iter()
        .flat_map(|p| &p.geometries)
        .filter_map(|g| match &g.kind {
            GeometryKind::Mesh(m) => Some(&**m),
            _ => None,
        })
        .collect()
}

#[test]
fn own_obj_meshes() {
    let s = load(
        r#"
        object "ball" { mesh "scenes/meshes/icosphere.obj" }
        object "knot" { mesh "scenes/meshes/torus-knot.obj" }
        object "again" { mesh "scenes/meshes/torus-knot.obj"; sphere }
        "#,
    )
    .unwrap();
    let m = meshes_of(&s);
    assert_eq!(m[0].triangle_count(), 320);
    assert!(m[0].normals.is_some());
    let b = m[0].bounds();
    assert!((b.max - DVec3::ONE).abs().max_element() < 1e-6, "{b:?}");
    // The knot's .mtl material is registered once and used.
    let gold = s
        .material_names
        .iter()
        .position(|n| n == "scenes/meshes/torus-knot.obj:gold")
        .unwrap();
    assert_eq!(
        s.materials[gold].color,
        DVec3::new(0.9f32 as f64, 0.65f32 as f64, 0.2f32 as f64)
    );
    assert_eq!(s.world.prototypes[1].geometries[0].material as usize, gold);
    // The second use shares the same mesh and material.
    assert!(std::ptr::eq(m[1], m[2]));
    assert_eq!(
        s.material_names
            .iter()
            .filter(|n| n.contains("gold"))
            .count(),
        1
    );
}

#[test]
fn mesh_material_key_overrides_the_file() {
    let s = load("material \"m\"\nmesh \"scenes/meshes/torus-knot.obj\" material=\"m\"").unwrap();
    assert_eq!(s.world.prototypes[0].geometries[0].material, 1);
}

#[test]
fn own_gltf_bakes_the_node_hierarchy() {
    let s = load("mesh \"scenes/meshes/pyramid.gltf\"").unwrap();
    let m = meshes_of(&s);
    assert_eq!(m.len(), 1);
    assert_eq!(m[0].triangle_count(), 6);
    // Root translation (0, 0.25, 0) lifts the apex from y=1 to y=1.25; the
    // child's 45 degree turn about y moves the base corners onto the axes.
    let b = m[0].bounds();
    assert!(
        (b.max.y - 1.25).abs() < 1e-6 && (b.min.y - 0.25).abs() < 1e-6,
        "{b:?}"
    );
    assert!((b.max.x - 0.5f64.sqrt()).abs() < 1e-6, "{b:?}");
    let red = s.world.prototypes[0].geometries[0].material as usize;
    assert_eq!(s.material_names[red], "scenes/meshes/pyramid.gltf:red");
    assert!(
        (s.materials[red].color - DVec3::new(0.8, 0.1, 0.1))
            .abs()
            .max_element()
            < 1e-6
    );
}

#[test]
fn broken_own_meshes_name_the_file() {
    assert_error(
        "\n  mesh \"scenes/meshes/bad-index.obj\"",
        2,
        3,
        "mesh",
        "bad-index.obj",
    );
    assert_error("mesh \"scenes/meshes/none.obj\"", 1, 1, "mesh", "not found");
    assert_error(
        "mesh \"scenes/spheres.kdl\"",
        1,
        1,
        "mesh",
        "unsupported mesh format `kdl`",
    );
    assert_error("mesh", 1, 1, "mesh", "one argument");
}

// --- third-party assets (scripts/fetch-assets.sh) ----------------------------

/// Runs the fetch script once per test binary; a failure fails the tests
/// that need the assets (they are not skipped).
fn assets() -> &'static Path {
    static FETCHED: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    let r = FETCHED.get_or_init(|| {
        let out = Command::new("bash")
            .arg(root().join("scripts/fetch-assets.sh"))
            .output()
            .map_err(|e| format!("cannot run fetch-assets.sh: {e}"))?;
        if !out.status.success() {
            return Err(format!(
                "fetch-assets.sh failed: {}\n{}",
                out.status,
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        Ok(root().join("assets"))
    });
    match r {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

fn load_asset(rel: &str) -> Result<Scene, SceneError> {
    let path = assets().join(rel);
    load_str(
        &format!("mesh \"{}\"", path.display()),
        &root().join("test.kdl"),
    )
}

#[test]
fn real_obj_files_import() {
    let s = load_asset("bunny.obj").unwrap();
    assert_eq!(meshes_of(&s)[0].triangle_count(), 3674);
    let s = load_asset("assimp/obj/spider.obj").unwrap();
    let tris: usize = meshes_of(&s).iter().map(|m| m.triangle_count()).sum();
    assert!(meshes_of(&s).len() > 1 && tris > 1000, "{tris}");
    assert_eq!(
        s.material_names
            .iter()
            .filter(|n| n.contains("spider.obj:"))
            .count(),
        5
    );
    let s = load_asset("assimp/obj/cube_usemtl.obj").unwrap();
    assert_eq!(
        meshes_of(&s)
            .iter()
            .map(|m| m.triangle_count())
            .sum::<usize>(),
        12
    );
    load_asset("assimp/obj/box.obj").unwrap();
}

fn area(m: &rootray::shapes::mesh::TriangleMesh) -> f64 {
    m.indices
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|k| DVec3::from_array(m.positions[k as usize].map(f64::from)));
            0.5 * (b - a).cross(c - a).length()
        })
        .sum()
}

/// assimp's `concave_polygon.obj`: one 66-sided face, a ring written as a
/// keyhole boundary. Its triangles cover the ring (the face's shoelace
/// area from the file's decimals, 0.245496687; the mesh holds f32), not the
/// 3.22 a fan covers.
#[test]
fn a_concave_obj_face_keeps_its_area() {
    let s = load_asset("assimp/obj/concave_polygon.obj").unwrap();
    let m = meshes_of(&s);
    assert_eq!(m.len(), 1);
    assert_eq!(m[0].triangle_count(), 64);
    let a = area(m[0]);
    assert!((a - 0.245_496_687).abs() < 1e-6, "area {a}");
}

/// assimp loads these; so do we: a Latin-1 material name (`regr01.obj`)
/// and an empty `usemtl` (`empty_mat.obj`), materials attached.
#[test]
fn latin1_and_empty_material_names_import() {
    let s = load_asset("assimp/obj/regr01.obj").unwrap();
    assert!(
        s.material_names
            .iter()
            .any(|n| n.ends_with("regr01.obj:Terraind\u{e6}k")),
        "{:?}",
        s.material_names
    );
    let s = load_asset("assimp/obj/empty_mat.obj").unwrap();
    assert!(meshes_of(&s)[0].triangle_count() > 0);
}

/// glTF 1.0, text and binary: the version, not a JSON type error.
#[test]
fn gltf_1_is_refused_with_its_version() {
    for rel in [
        "assimp/gltf1/BoxTextured.gltf",
        "assimp/gltf1/BoxTextured.glb",
    ] {
        let e = load_asset(rel).unwrap_err();
        assert!(
            e.message.contains("unsupported glTF version 1") && e.message.contains("only 2.0"),
            "{e}"
        );
    }
}

/// Invalid UTF-8 in a scene names its byte offset and line:col.
#[test]
fn invalid_utf8_in_a_scene_is_located() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.kdl");
    std::fs::write(&p, b"camera { position 0 0 5 }\nsph\xe9re { radius 1 }\n").unwrap();
    let e = rootray::scene::load(&p).unwrap_err();
    assert_eq!((e.line, e.col), (2, 4), "{e}");
    assert!(e.message.contains("invalid UTF-8 at byte 29"), "{e}");
}

/// A primitive whose `POSITION` names a missing accessor: an error naming
/// it, not a panic inside the glTF reader's validation.
#[test]
fn a_gltf_position_naming_a_missing_accessor_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let gltf = dir.path().join("broken.gltf");
    std::fs::write(
        &gltf,
        r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
           "meshes":[{"primitives":[{"attributes":{"POSITION":7}}]}]}"#,
    )
    .unwrap();
    let scene = dir.path().join("s.kdl");
    std::fs::write(&scene, "mesh \"broken.gltf\"\n").unwrap();
    let e = rootray::scene::load(&scene).unwrap_err();
    assert!(
        e.message
            .contains("POSITION names accessor 7, but the file has 0"),
        "{e}"
    );
    assert!(!e.message.contains("crashed"), "{e}");
}

#[test]
fn real_gltf_files_import() {
    for rel in [
        "assimp/gltf-box/BoxTextured.gltf",
        "assimp/gltf-embedded/BoxTextured.gltf",
    ] {
        let s = load_asset(rel).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(meshes_of(&s)[0].triangle_count(), 12, "{rel}");
    }
    let s = load_asset("assimp/glb/2CylinderEngine.glb").unwrap();
    let m = meshes_of(&s);
    assert!(m.len() > 10, "{}", m.len());
    assert!(s.world.prototypes[0].bounds().is_finite());
}

#[test]
fn broken_real_files_give_scene_errors() {
    for (rel, fragment) in [
        ("assimp/broken/empty.obj", ""),
        ("assimp/broken/malformed.obj", ""),
        ("assimp/broken/missing-bin/BoxTextured.gltf", "glTF"),
        ("assimp/broken/index-out-of-range/IndexOutOfRange.gltf", ""),
        ("assimp/broken/recursive-nodes/RecursiveNodes.gltf", ""),
        ("assimp/broken/BoxWithInfinites.glb", ""),
    ] {
        let e = match load_asset(rel) {
            Ok(_) => panic!("{rel} should be refused"),
            Err(e) => e,
        };
        assert_eq!(
            (e.line, e.col, e.key.as_deref()),
            (1, 1, Some("mesh")),
            "{e}"
        );
        eprintln!("{e}");
        let file = Path::new(rel).file_name().unwrap().to_str().unwrap();
        assert!(
            e.message.contains(file) && e.message.contains(fragment),
            "{e}"
        );
    }
}

#[test]
fn documented_example_loads() {
    let doc = std::fs::read_to_string(root().join("docs/scene-format.md")).unwrap();
    let start = doc.find("## A complete example").unwrap();
    let block = doc[start..].split("```kdl\n").nth(1).unwrap();
    let text = block.split("```").next().unwrap();
    // The example's mesh path is relative to scenes/.
    let s = load_str(text, &root().join("scenes/example.kdl")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(placed_geometries(&s.world), 3);
}

/// An animation reads its scene once: mesh files are imported by the first
/// decode and shared by every frame, and a scene without keyframed values
/// is decoded once for all times.
#[test]
fn frames_share_meshes_and_still_scenes_decode_once() {
    use rootray::scene::format::SceneFile;
    use rootray::world::GeometryKind;
    let dir = root().join("scenes");
    let mesh_of = |s: &Scene| {
        s.world
            .prototypes
            .iter()
            .flat_map(|p| &p.geometries)
            .find_map(|g| match &g.kind {
                GeometryKind::Mesh(m) => Some(m.clone()),
                _ => None,
            })
            .expect("a mesh")
    };
    // An animated blob beside a mesh: decoded per frame, the mesh shared.
    let text = r#"
        mesh "meshes/icosphere.obj"
        blob {
            point { center { key 0 0 0 0; key 1 1 0 0 } }
        }
    "#;
    let mut file = SceneFile::from_text(text.to_string(), &dir.join("anim.kdl"));
    let (a, b) = (file.at(0.0).unwrap(), file.at(1.0).unwrap());
    assert!(std::sync::Arc::ptr_eq(&mesh_of(&a), &mesh_of(&b)));
    assert!(!std::sync::Arc::ptr_eq(&a.world, &b.world), "re-decoded");
    let blob_at_origin = |s: &Scene| {
        let GeometryKind::Shape(blob) = &s.world.prototypes[0].geometries[1].kind else {
            panic!("the blob")
        };
        blob.contains(rootray::math::DVec3::ZERO).unwrap()
    };
    assert!(
        blob_at_origin(&a) && !blob_at_origin(&b),
        "keyframes sampled"
    );
    // Without keyframes: one decode serves every time.
    let mut still = SceneFile::read(&dir.join("meshes.kdl")).unwrap();
    let (c, d) = (still.at(0.0).unwrap(), still.at(5.0).unwrap());
    assert!(std::sync::Arc::ptr_eq(&c.world, &d.world));
}
