//! The command line: exit codes, messages and outputs of `render`, `info`,
//! `check`. Bad input exits with 2 and a line naming file:line:col and the
//! key; never a panic or a backtrace.
#![cfg(feature = "cli")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::{rootray, shipped_scene as scene};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn write_temp(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn render_writes_a_png_and_a_closing_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.png");
    let o = rootray(&[
        "render",
        &scene("spheres.kdl"),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "64",
        "--height",
        "48",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (64, 48));
    let err = stderr(&o);
    assert!(
        err.contains("rays") && err.contains("Mrays/s"),
        "closing line: {err}"
    );
    // --quiet prints nothing.
    let o = rootray(&[
        "render",
        &scene("spheres.kdl"),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "8",
        "--height",
        "8",
        "--quiet",
    ]);
    assert!(o.status.success() && o.stderr.is_empty(), "{}", stderr(&o));
}

#[test]
fn every_aov_and_backend_renders() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (40u32, 30u32);
    let mut images: std::collections::HashMap<&str, Vec<u8>> = Default::default();
    for backend in rootray::accel::Backend::available() {
        for aov in ["color", "depth", "normal", "id", "hit"] {
            let out = dir.path().join(format!("{backend}-{aov}.png"));
            let b = backend.to_string();
            let o = rootray(&[
                "render",
                &scene("csg.kdl"),
                "-o",
                out.to_str().unwrap(),
                "--width",
                &w.to_string(),
                "--height",
                &h.to_string(),
                "--backend",
                &b,
                "--aov",
                aov,
                "--quiet",
            ]);
            assert!(o.status.success(), "{b} {aov}: {}", stderr(&o));
            let img = image::open(&out).unwrap().to_rgb8();
            assert_eq!(img.dimensions(), (w, h), "{b} {aov}");
            let px = img.into_raw();
            // Every backend draws the same image.
            let first = images.entry(aov).or_insert_with(|| px.clone());
            assert!(*first == px, "{aov}: {b} differs from the first backend");
        }
    }
    let black = |p: &[u8]| p == [0, 0, 0];
    let hit: Vec<bool> = images["hit"]
        .chunks(3)
        .map(|p| {
            assert!(p == [255, 255, 255] || black(p), "hit mask pixel {p:?}");
            !black(p)
        })
        .collect();
    let hits = hit.iter().filter(|&&h| h).count();
    assert!(
        hits > 0 && hits < hit.len(),
        "{hits} of {} pixels hit",
        hit.len()
    );
    // Depth, normal and id are black exactly where nothing is hit.
    for aov in ["depth", "normal", "id"] {
        for (i, p) in images[aov].chunks(3).enumerate() {
            assert_eq!(!black(p), hit[i], "{aov}: pixel {i} is {p:?}");
        }
    }
    // Depth is gray, the nearest hit white.
    let depth = &images["depth"];
    assert!(depth.chunks(3).all(|p| p[0] == p[1] && p[1] == p[2]));
    assert!(depth.chunks(3).any(|p| p[0] == 255));
    // The shaded image is not a mask.
    assert!(images["color"] != images["hit"]);
}

#[test]
fn thread_count_does_not_change_the_image() {
    let dir = tempfile::tempdir().unwrap();
    let mut images = Vec::new();
    for threads in ["1", "2", "5"] {
        let out = dir.path().join(format!("t{threads}.png"));
        let o = rootray(&[
            "render",
            &scene("showcase.kdl"),
            "-o",
            out.to_str().unwrap(),
            "--width",
            "96",
            "--height",
            "64",
            "--spp",
            "4",
            "--threads",
            threads,
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        images.push(std::fs::read(&out).unwrap());
    }
    assert_eq!(images[0], images[1]);
    assert_eq!(images[0], images[2]);
}

#[test]
fn bad_scene_exits_2_naming_file_line_col_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let bad = write_temp(
        dir.path(),
        "bad.kdl",
        "camera { fov 40 }\nsphere { radius -1 }\n",
    );
    let out = dir.path().join("x.png");
    for args in [
        vec!["render", bad.to_str().unwrap(), "-o", out.to_str().unwrap()],
        vec!["check", bad.to_str().unwrap()],
        vec!["info", bad.to_str().unwrap()],
    ] {
        let o = rootray(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        assert!(err.contains("bad.kdl:2:"), "{err}");
        assert!(err.contains("radius"), "{err}");
        assert!(
            !err.contains("panicked") && !err.contains("backtrace"),
            "{err}"
        );
        // The error line, then the scene's line with a caret under the
        // column.
        let lines: Vec<&str> = err.trim_end().lines().collect();
        assert_eq!(lines.len(), 4, "error and snippet: {err}");
        assert_eq!(lines[2], "2 | sphere { radius -1 }", "{err}");
        assert!(
            lines[3].starts_with("  |") && lines[3].ends_with('^'),
            "{err}"
        );
    }
    assert!(!out.exists(), "no output on failure");
}

#[test]
fn absurd_sizes_and_missing_files_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let o = rootray(&[
        "render",
        &scene("spheres.kdl"),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "100000",
        "--height",
        "100000",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = rootray(&[
        "render",
        &scene("spheres.kdl"),
        "-o",
        out.to_str().unwrap(),
        "--spp",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // One set of limits for the command line and the scene format: a side
    // of at most 65,536 even where the pixel count would pass, and at most
    // 1,024 threads (a million used to spawn threads without end).
    for args in [
        &["--width", "268435456", "--height", "1"][..],
        &["--threads", "1000000"][..],
    ] {
        let o = rootray(
            &[
                &["render", &scene("spheres.kdl"), "-o", out.to_str().unwrap()][..],
                args,
            ]
            .concat(),
        );
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("65536") || stderr(&o).contains("1024"),
            "{}",
            stderr(&o)
        );
    }
    let o = rootray(&["check", "/nonexistent/scene.kdl"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("/nonexistent/scene.kdl"));
    let o = rootray(&[
        "render",
        "--backend",
        "nope",
        &scene("spheres.kdl"),
        "-o",
        "x.png",
    ]);
    assert_eq!(o.status.code(), Some(2));
    // An unwritable output is an I/O failure (1), with no partial file.
    let o = rootray(&[
        "render",
        &scene("spheres.kdl"),
        "-o",
        "/nonexistent/dir/x.png",
        "--width",
        "8",
        "--height",
        "8",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
}

#[test]
fn info_and_check_report_counts() {
    let o = rootray(&["info", &scene("instances-100k.kdl")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("200001 instances"), "{text}");
    assert!(text.contains("B/instance"), "{text}");
    assert!(text.contains("instanced"), "{text}");
    let o = rootray(&["check", &scene("showcase.kdl")]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("ok"));
}

#[test]
fn generate_forest_writes_a_scene_that_info_counts() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().display().to_string();
    let o = rootray(&[
        "generate",
        "forest",
        "--plants",
        "3",
        "--instances",
        "50",
        "--resolution",
        "64",
        "-o",
        &out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    // "3 plants, U unique triangles; 50 instances, I instanced triangles"
    let numbers: Vec<&str> = text
        .lines()
        .last()
        .unwrap()
        .split(|c: char| !c.is_ascii_digit())
        .filter(|w| !w.is_empty())
        .collect();
    assert_eq!(numbers.len(), 4, "{text}");
    let scene = dir.path().join("forest.kdl").display().to_string();
    let o = rootray(&["info", &scene]);
    assert!(o.status.success(), "{}", stderr(&o));
    let info = String::from_utf8_lossy(&o.stdout);
    let want = format!("{} unique triangles, {} instanced", numbers[1], numbers[3]);
    assert!(info.contains(&want), "{info} lacks {want}");
    let o = rootray(&["generate", "forest", "--plants", "0", "-o", &out]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--plants 0"), "{}", stderr(&o));
}

#[cfg(not(feature = "embree"))]
#[test]
fn embree_backend_is_refused_when_not_built() {
    let o = rootray(&[
        "render",
        &scene("spheres.kdl"),
        "-o",
        "/tmp/never.png",
        "--backend",
        "embree",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no Embree backend"), "{}", stderr(&o));
}

/// Negative interval ends in any float spelling are values, not options.
#[test]
fn roots_accepts_negative_exponent_interval_ends() {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_rootray"))
        .args(["roots", "--interval", "-1e+16", "1e+16", "--solver", "auto"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(b"-1 0 1\n").unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "-1 1");
}

/// Rays on which the implicit solver gave up are reported, not hidden (the
/// shadow rays cross `sin(1e5 x)` thousands of times).
#[test]
fn render_reports_rays_the_implicit_solver_gave_up_on() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("budget.kdl");
    std::fs::write(
        &scene,
        r#"camera { position 0 0 5; look-at 0 0 0; fov 30 }
point-light { position 2 3 5 }
intersection {
    implicit { equation "sin(100000*x) - y"; bounds -1 -1 -1 1 1 1 }
    sphere { radius 0.9 }
}
"#,
    )
    .unwrap();
    let out = dir.path().join("b.png");
    let o = rootray(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "8",
        "--height",
        "6",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("stopped at their evaluation budget"),
        "{}",
        stderr(&o)
    );
}

/// `bench accuracy` on one shipped scene at a tiny size: the report, CSVs
/// and plot exist, the torus solvers were measured and the implicit keys
/// (no implicit in the scene) were not, and the reference compared with
/// itself has no error.
#[test]
fn bench_accuracy_writes_its_tables_and_the_reference_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("acc");
    let o = rootray(&[
        "bench",
        "accuracy",
        &scene("torus.kdl"),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "16",
        "--height",
        "12",
        "--repeats",
        "1",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "accuracy.md",
        "accuracy.csv",
        "accuracy-summary.csv",
        "accuracy.svg",
    ] {
        let len = std::fs::metadata(out.join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 0, "{f} missing or empty");
    }
    assert!(std::fs::read_to_string(out.join("accuracy.svg"))
        .unwrap()
        .contains("<svg"));
    let csv = std::fs::read_to_string(out.join("accuracy.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let reference: Vec<&Vec<&str>> = rows
        .iter()
        .filter(|r| r[col("setting")].starts_with("reference"))
        .collect();
    assert_eq!(reference.len(), 2, "{csv}");
    for r in reference {
        for c in ["holes", "speckles", "other object"] {
            assert_eq!(r[col(c)], "0", "{c}: {csv}");
        }
        for c in ["depth max rel", "normal max °"] {
            assert_eq!(r[col(c)], "0", "{c}: {csv}");
        }
        assert_eq!(r[col("PSNR dB")], "inf", "{csv}");
        assert!(r[col("CPU ms")].parse::<f64>().unwrap() > 0.0, "{csv}");
    }
    let settings: Vec<&str> = rows.iter().map(|r| r[col("setting")]).collect();
    assert_eq!(
        settings
            .iter()
            .filter(|s| s.starts_with("torus solver="))
            .count(),
        5
    );
    assert!(!settings.iter().any(|s| s.starts_with("implicit")), "{csv}");
}

#[test]
fn bench_accuracy_refuses_an_unknown_scene_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let o = rootray(&[
        "bench",
        "accuracy",
        "no-such-scene.kdl",
        "-o",
        dir.path().to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no-such-scene.kdl") && stderr(&o).contains("cannot read the scene"),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("panicked"));
}

/// A FIFO or a directory as `-o` is refused with exit 2 before rendering, a
/// missing directory with exit 1 (I/O), each naming the path given; the
/// FIFO stays a FIFO.
#[cfg(unix)]
#[test]
fn render_refuses_an_output_that_is_not_a_regular_file() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.png");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let missing = dir.path().join("no").join("x.png");
    for (out, says, code) in [
        (fifo.clone(), "is a FIFO".to_string(), 2),
        (dir.path().to_path_buf(), "is a directory".to_string(), 2),
        (
            missing.clone(),
            format!(
                "directory {} does not exist",
                missing.parent().unwrap().display()
            ),
            1,
        ),
    ] {
        let o = rootray(&[
            "render",
            &scene("spheres.kdl"),
            "-q",
            "--width",
            "8",
            "--height",
            "6",
            "-o",
            out.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{err}");
        assert!(
            err.contains(&out.display().to_string()) && err.contains(&says),
            "{err}"
        );
        assert!(!err.contains(".rootray-"), "{err}");
    }
    let meta = std::fs::symlink_metadata(&fifo).unwrap();
    assert!(meta.file_type().is_fifo());
}
