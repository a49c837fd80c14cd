//! The scene language: `include`, named values (`let`), expressions in
//! values, `repeat` with `rand`, and `clock`. Each form must decode to the
//! same scene as the same values written out (compared by rendered pixels
//! on both backends and by the instance transforms), and its errors must
//! name the file, line and column.

use std::path::{Path, PathBuf};

use rootray::accel::{self, Backend};
use rootray::math::hash::unit_hash;
use rootray::render::aov::Aov;
use rootray::render::{render, RenderRequest};
use rootray::scene::format::{load, load_str, load_str_at, SceneFile};
use rootray::scene::Scene;

/// A fresh directory under the target dir for one test's files.
fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("scene-language-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Colour and hit-id pixels on every backend.
fn pixels(scene: &Scene) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for &backend in Backend::available() {
        let accel = accel::build(scene.world.clone(), backend).unwrap();
        for aov in [Aov::Color, Aov::Id] {
            let req = RenderRequest {
                width: 48,
                height: 36,
                spp: 1,
                aov,
                threads: 2,
            };
            let (film, _) = render(scene, accel.as_ref(), &req).unwrap();
            out.push(film.to_rgb8());
        }
    }
    out
}

/// The placements of every instance, in order, as f64 matrices.
fn transforms(scene: &Scene) -> Vec<[f64; 12]> {
    scene
        .world
        .instances
        .iter()
        .map(|i| {
            let m = i.transform.m;
            let c = m.matrix3.to_cols_array();
            let t = m.translation.to_array();
            [
                c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], t[0], t[1], t[2],
            ]
        })
        .collect()
}

fn same_scene(a: &Scene, b: &Scene) {
    assert_eq!(transforms(a), transforms(b));
    assert_eq!(a.materials.len(), b.materials.len());
    assert_eq!(format!("{:?}", a.camera), format!("{:?}", b.camera));
    assert_eq!(format!("{:?}", a.lights), format!("{:?}", b.lights));
    assert_eq!(format!("{:?}", a.materials), format!("{:?}", b.materials));
    assert!(pixels(a) == pixels(b), "the renders differ");
}

const WRITTEN_OUT: &str = r#"
camera { position 0 1.5 9; look-at 0 0.75 0; fov 40 }
point-light { position -4 6 5; intensity 0.9 }
material "gold" { color 0.9 0.7 0.2; specular 0.5; shininess 40 }
material "teal" { color 0.1 0.6 0.6 }
sphere material="gold" { center 0 1.5 0; radius 1.5 }
box material="teal" { min -3 -0.5 -3; max 3 0 3 }
object "bead" { sphere { radius 0.5 } }
instance "bead" { scale 0.75; translate 2.5 0.375 0 }
instance "bead" { scale 0.75; translate -2.5 0.375 0 }
"#;

#[test]
fn include_and_named_values_decode_to_the_written_out_scene() {
    let d = dir("include");
    std::fs::create_dir_all(d.join("shared")).unwrap();
    write(
        &d,
        "shared/materials.kdl",
        r#"// Shared by the scene below.
let gold_specular=0.5
material "gold" { color 0.9 0.7 "0.1 * 2"; specular gold_specular; shininess "4 * 10" }
material "teal" { color 0.1 0.6 0.6 }
"#,
    );
    let main = write(
        &d,
        "main.kdl",
        r#"
include "shared/materials.kdl"
let r=1.5 bead="r / 2"
let eye 0 "r" 9
camera { position eye; look-at 0 "r/2" 0; fov "40" }
point-light { position -4 6 5; intensity "0.9" }
sphere material="gold" { center 0 r 0; radius r }
box material="teal" { min "-2*r" -0.5 "-2*r"; max "2*r" 0 "2*r" }
object "bead" { sphere { radius 0.5 } }
repeat side 2 from=-1 step=2 {
    instance "bead" { scale bead; translate "-2.5*side" "bead/2" 0 }
}
"#,
    );
    let expanded = load(&main).unwrap();
    let written = load_str(WRITTEN_OUT, &d.join("written.kdl")).unwrap();
    same_scene(&expanded, &written);
}

#[test]
fn include_cycles_are_refused_with_the_chain() {
    let d = dir("cycle");
    let a = write(&d, "a.kdl", "sphere\ninclude \"b.kdl\"\n");
    write(&d, "b.kdl", "include \"c.kdl\"\n");
    write(&d, "c.kdl", "\n  include \"b.kdl\"\n");
    let e = load(&a).unwrap_err();
    assert_eq!(e.file, d.join("c.kdl"), "{e}");
    assert_eq!((e.line, e.col), (2, 3), "{e}");
    let chain = format!(
        "include cycle: {} -> {} -> {} -> {}",
        a.display(),
        d.join("b.kdl").display(),
        d.join("c.kdl").display(),
        d.join("b.kdl").display()
    );
    assert!(e.to_string().contains(&chain), "{e}");
    // Including oneself is the shortest cycle.
    let s = write(&d, "self.kdl", "include \"self.kdl\"\n");
    assert!(load(&s).unwrap_err().message.contains("include cycle"));
}

#[test]
fn errors_in_included_files_name_that_file() {
    let d = dir("errors");
    let main = write(&d, "main.kdl", "let k=2\ninclude \"part.kdl\"\n");
    write(&d, "part.kdl", "// part\nsphere { radius \"k * kk\" }\n");
    let e = load(&main).unwrap_err();
    assert_eq!(e.file, d.join("part.kdl"));
    assert_eq!((e.line, e.col, e.key.as_deref()), (2, 22, Some("radius")));
    assert!(e.message.contains("unknown name `kk`"), "{e}");
    assert!(e.message.contains("named values here: k"), "{e}");
    // Syntax errors and decoder checks too.
    write(
        &d,
        "part.kdl",
        "sphere { radius 1 }\nsphere { radius \"1 - k\" }\n",
    );
    let e = load(&main).unwrap_err();
    assert_eq!((e.line, e.col), (2, 10), "{e}");
    assert!(e.message.contains("positive"), "{e}");
    write(&d, "part.kdl", "sphere {\n");
    let e = load(&main).unwrap_err();
    assert_eq!(e.file, d.join("part.kdl"));
    assert!(e.message.contains("KDL syntax error"), "{e}");
    // Blocks of included files count where they are included.
    let deep = |n: usize| format!("{}sphere{}", "transform { ".repeat(n), " }".repeat(n));
    write(&d, "deep.kdl", &deep(200));
    load(&write(&d, "wrap1.kdl", "include \"deep.kdl\"")).unwrap();
    let wrap = write(
        &d,
        "wrap2.kdl",
        &format!(
            "{}include \"deep.kdl\"{}",
            "union { ".repeat(100),
            " }".repeat(100)
        ),
    );
    assert!(load(&wrap)
        .unwrap_err()
        .message
        .contains("nesting deeper than 256"));
    // A directory is no scene file.
    std::fs::create_dir_all(d.join("dir.kdl")).unwrap();
    let m = write(&d, "dir-include.kdl", "include \"dir.kdl\"\n");
    assert!(load(&m).unwrap_err().message.contains("is not a file"));
    // A missing include is an error at the include.
    let m = write(&d, "missing.kdl", "\n\ninclude \"nowhere.kdl\"\n");
    let e = load(&m).unwrap_err();
    assert_eq!((e.file.clone(), e.line, e.col), (m.clone(), 3, 1), "{e}");
    assert!(e.message.contains("cannot read"), "{e}");
}

#[test]
fn expression_errors_point_into_the_expression() {
    let p = Path::new("scene.kdl");
    let cases: &[(&str, usize, usize, &str)] = &[
        ("sphere radius=\"1 +\"", 1, 19, "unexpected end"),
        ("sphere { radius \"sqrt(-1)\" }", 1, 18, "undefined"),
        (
            "let p 1 2 3\nsphere { radius \"p * 2\" }",
            2,
            18,
            "is a vector",
        ),
        (
            "let p 1 2\nsphere { center p }",
            2,
            10,
            "takes 3 numbers, found 2",
        ),
        ("let pi=3", 1, 5, "built-in name"),
        ("let sin=3", 1, 5, "built-in name"),
        ("let \"a-b\"=3", 1, 5, "cannot be a name"),
        ("repeat i \"-1\" { sphere }", 1, 10, "whole number"),
        ("repeat i 2 by=3 { sphere }", 1, 12, "unknown key `by`"),
        ("repeat i 2", 1, 1, "block is missing"),
        ("settings width=\"w\"", 1, 17, "unknown name `w`"),
        ("let w=1.5\nsettings width=w", 2, 10, "must be an integer"),
        ("sphere radius=\"1 = 2\"", 1, 18, "not an equation"),
    ];
    for &(text, line, col, what) in cases {
        let e = load_str(text, p).unwrap_err();
        assert_eq!((e.line, e.col), (line, col), "{text}: {e}");
        assert!(e.message.contains(what), "{text}: {e}");
    }
    // A string stays a string where one goes, whatever values exist.
    let s = load_str(
        "let gold=1\nmaterial \"gold\" { color 1 gold 0 }\nsphere material=\"gold\"",
        p,
    )
    .unwrap();
    assert_eq!(s.material_names[1], "gold");
    // Integers from expressions.
    let s = load_str("let w=64\nsettings width=\"w*2\" height=w", p).unwrap();
    assert_eq!((s.options.width, s.options.height), (128, 64));
}

/// `repeat` with `rand` gives exactly the instances written out with the
/// same hash, and the same on every load.
#[test]
fn repeat_and_rand_place_reproducibly() {
    let p = Path::new("scene.kdl");
    let looped = r#"
object "tree" { sphere { radius 0.2 } }
let n=200 extent=50
repeat i n {
    let s="0.5 + rand(i, 3)"
    instance "tree" {
        scale s
        rotate-y "360 * rand(i, 4)"
        translate "extent * (rand(i, 1) - 0.5)" "s * 0.2" "extent * (rand(i, 2) - 0.5)"
    }
}
"#;
    let mut written = String::from("object \"tree\" { sphere { radius 0.2 } }\n");
    for i in 0..200 {
        let i = i as f64;
        let s = 0.5 + unit_hash(i, 3.0);
        written.push_str(&format!(
            "instance \"tree\" {{ scale {s:?}; rotate-y {:?}; translate {:?} {:?} {:?} }}\n",
            360.0 * unit_hash(i, 4.0),
            50.0 * (unit_hash(i, 1.0) - 0.5),
            s * 0.2,
            50.0 * (unit_hash(i, 2.0) - 0.5),
        ));
    }
    let a = load_str(looped, p).unwrap();
    let b = load_str(&written, p).unwrap();
    assert_eq!(a.world.instances.len(), 200);
    assert_eq!(transforms(&a), transforms(&b));
    assert_eq!(transforms(&a), transforms(&load_str(looped, p).unwrap()));
    // The values are spread, not constant.
    let xs: Vec<f64> = transforms(&a).iter().map(|m| m[9]).collect();
    assert!(xs.iter().any(|&x| x < -20.0) && xs.iter().any(|&x| x > 20.0));
    // rand is in [0, 1) and depends on both arguments.
    assert_ne!(unit_hash(1.0, 0.0), unit_hash(2.0, 0.0));
    assert_ne!(unit_hash(1.0, 0.0), unit_hash(1.0, 1.0));
    assert_eq!(unit_hash(-0.0, 0.0), unit_hash(0.0, 0.0));
}

#[test]
fn expansion_is_bounded() {
    let e = load_str(
        "repeat i 4096 { repeat j 4096 { sphere } }",
        Path::new("s.kdl"),
    )
    .unwrap_err();
    assert!(e.message.contains("expands to more than"), "{e}");
}

/// Any number may follow the clock: camera, lights, transforms, primitive
/// parameters, materials.
#[test]
fn clock_animates_any_value() {
    let p = Path::new("scene.kdl");
    let text = r#"
camera { position "sin(clock)" 1 "5 + clock"; look-at 0 0 0 }
point-light { position 0 5 5; intensity "1 - clock / 4" }
material "m" { color "clock / 2" 0.5 0.5 }
sphere material="m" { radius "1 + clock" }
object "o" { box }
instance "o" { translate "clock * 2" 0 0 }
"#;
    for t in [0.0, 0.5, 1.25] {
        let s = load_str_at(text, p, t).unwrap();
        let written = format!(
            r#"
camera {{ position {:?} 1 {:?}; look-at 0 0 0 }}
point-light {{ position 0 5 5; intensity {:?} }}
material "m" {{ color {:?} 0.5 0.5 }}
sphere material="m" {{ radius {:?} }}
object "o" {{ box }}
instance "o" {{ translate {:?} 0 0 }}
"#,
            t.sin(),
            5.0 + t,
            1.0 - t / 4.0,
            t / 2.0,
            1.0 + t,
            t * 2.0
        );
        same_scene(&s, &load_str(&written, p).unwrap());
    }
    // Keyframes: linear between keys, the end values held outside.
    for (t, want) in [
        (-1.0, 1.0),
        (0.0, 1.0),
        (0.5, 2.0),
        (2.0, 5.0),
        (3.0, 4.0),
        (9.0, 3.0),
    ] {
        let s = load_str_at("sphere radius=\"keys(clock, 0, 1, 2, 5, 4, 3)\"", p, t).unwrap();
        let b = s.world.bounds();
        assert!((b.max.x - want).abs() < 1e-12, "t = {t}: {b:?}");
    }
    for (text, what) in [
        ("sphere radius=\"keys(clock, 1, 2, 0, 3)\"", "must increase"),
        ("sphere radius=\"keys(clock, 1)\"", "pairs"),
    ] {
        assert!(
            load_str(text, p).unwrap_err().message.contains(what),
            "{text}"
        );
    }
    // One SceneFile decodes every frame; a scene without `clock` is decoded
    // once for all times.
    let mut file = SceneFile::from_text(text.to_string(), p);
    let a = file.at(0.0).unwrap();
    let b = file.at(1.0).unwrap();
    assert_ne!(format!("{:?}", a.camera), format!("{:?}", b.camera));
    let mut still = SceneFile::from_text("let r=2\nsphere radius=r".into(), p);
    still.at(0.0).unwrap();
    still.at(1.0).unwrap();
    assert_eq!(still.times().load, std::time::Duration::ZERO);
}

/// `render --clock T` renders the scene at time T: the same pixels as
/// the scene with T written in, and another image at another time.
#[cfg(feature = "cli")]
#[test]
fn render_clock_option_sets_the_scene_time() {
    let d = dir("clock-cli");
    let scene = |clock: &str| {
        format!(
            "settings width=40 height=30\n\
             camera {{ position \"2 * sin({clock})\" 1 5; look-at 0 0 0 }}\n\
             point-light {{ position 3 5 5 }}\n\
             sphere {{ center \"{clock} / 2\" 0 0; radius \"0.5 + {clock} / 4\" }}\n"
        )
    };
    let animated = write(&d, "animated.kdl", &scene("clock"));
    let fixed = write(&d, "fixed.kdl", &scene("1.5"));
    let render = |scene: &Path, out: &str, extra: &[&str]| {
        let out = d.join(out);
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_rootray"))
            .arg("render")
            .arg(scene)
            .arg("-o")
            .arg(&out)
            .args(["--quiet"])
            .args(extra)
            .status()
            .unwrap();
        assert!(status.success());
        // Pixels, not file bytes: the PNG's metadata names the scene file.
        image::open(out).unwrap().to_rgb8().into_raw()
    };
    let at = render(&animated, "at.png", &["--clock", "1.5"]);
    assert_eq!(at, render(&fixed, "fixed.png", &[]));
    assert_ne!(at, render(&animated, "zero.png", &[]));
    assert_eq!(
        render(&animated, "zero-explicit.png", &["--clock", "0"]),
        render(&animated, "zero-again.png", &[])
    );
}
