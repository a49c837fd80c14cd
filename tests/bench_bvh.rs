//! `rootray bench bvh` at toy sizes: every build setting of both backends
//! gives the reference's hits on a bare OBJ (framed by the default camera,
//! with the raw library paths beside) and on an implicit scene, the tables
//! and plots are written, and an output directory that cannot be written
//! fails before anything is measured.
#![cfg(feature = "cli")]

use std::path::Path;

mod common;
use common::rootray;

/// A bumpy 6 x 6 grid of quads as OBJ.
fn grid_obj(path: &Path) {
    let n = 6;
    let mut s = String::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, z) = (i as f64 - 3.0, j as f64 - 3.0);
            s += &format!("v {x} {} {z}\n", 0.3 * (x * 1.3).sin() * (z * 0.7).cos());
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i + 1;
            s += &format!(
                "f {} {} {}\nf {} {} {}\n",
                a,
                a + n + 1,
                a + 1,
                a + 1,
                a + n + 1,
                a + n + 2
            );
        }
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn bench_bvh_cross_checks_every_setting_and_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("grid.obj");
    grid_obj(&obj);
    let kdl = dir.path().join("implicit.kdl");
    std::fs::write(
        &kdl,
        "camera { position 0 1 6; look-at 0 0 0 }\n\
         sphere { center -0.8 0 0; radius 0.7 }\n\
         torus { major 0.6; minor 0.2 }\n\
         box { min -3 -1 -3; max 3 -0.8 3 }\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = rootray(&[
        "bench",
        "bvh",
        obj.to_str().unwrap(),
        kdl.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "24",
        "--height",
        "18",
        "--repeats",
        "1",
        "-q",
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let md = std::fs::read_to_string(out.join("bvh.md")).unwrap();
    assert!(
        md.contains("Cross-check: every setting that promises the reference's hits gave them"),
        "{md}"
    );
    // Every setting of both scenes has a row, each saying "same" (the
    // robust-off Embree rows may differ, but not on these scenes).
    let settings = if cfg!(feature = "embree") { 18 } else { 12 };
    let csv = std::fs::read_to_string(out.join("bvh.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2 * settings, "{csv}");
    assert!(rows.iter().all(|r| r.ends_with(",same")), "{csv}");
    assert!(rows.iter().any(|r| r.contains("obvhs bvh2 very-slow")));
    // The OBJ has a raw library row per setting; the implicit scene none.
    let raw = std::fs::read_to_string(out.join("bvh-raw.csv")).unwrap();
    assert_eq!(raw.lines().skip(1).count(), settings, "{raw}");
    assert!(raw.lines().skip(1).all(|r| r.starts_with("grid,")));
    for svg in ["bvh-grid.svg", "bvh-implicit.svg"] {
        let text = std::fs::read_to_string(out.join(svg)).unwrap();
        assert!(text.contains("<svg"), "{svg}");
    }
}

#[test]
fn bench_bvh_refuses_an_unwritable_output_before_measuring() {
    let dir = tempfile::tempdir().unwrap();
    // A directory below a regular file cannot be created, whoever runs it.
    let file = dir.path().join("a-file");
    std::fs::write(&file, "").unwrap();
    let out = file.join("results");
    let o = rootray(&[
        "bench",
        "bvh",
        "builtin:terrain-1m",
        "-o",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("cannot write the results here"), "{stderr}");
    // No progress line: nothing was built.
    assert!(!stderr.contains("terrain-1m:"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}

#[test]
fn bench_bvh_refuses_unknown_scenes_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for scene in ["builtin:nope", "no/such/file.obj"] {
        let o = rootray(&["bench", "bvh", scene, "-o", out.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{scene}: {stderr}");
        assert!(stderr.starts_with("error: "), "{stderr}");
    }
}
