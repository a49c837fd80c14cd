//! `--json` on `render`, `info`, `check`, `roots` and `bench *`: stdout
//! parses as JSON and carries the settings, stage times, ray counts and
//! figures the text output shows.
#![cfg(feature = "cli")]

use std::process::{Command, Output, Stdio};

mod common;
use common::{rootray, shipped_scene as scene};

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)))
}

#[test]
fn render_json_has_settings_stage_times_rays_and_memory() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.png");
    let o = rootray(&[
        "render",
        &scene("spheres.kdl"),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "40",
        "--height",
        "30",
        "--spp",
        "2",
        "--backend",
        "bvh",
        "--json",
    ]);
    let v = json(&o);
    assert_eq!(v["width"], 40);
    assert_eq!(v["height"], 30);
    assert_eq!(v["spp"], 2);
    assert_eq!(v["backend"], "bvh");
    for stage in ["parse", "mesh_load", "bvh_build", "render"] {
        assert!(v["seconds"][stage].as_f64().unwrap() >= 0.0, "{stage}: {v}");
    }
    assert_eq!(v["rays"]["primary"], 40 * 30 * 2);
    let kinds: u64 = ["primary", "shadow", "reflection"]
        .iter()
        .map(|k| v["rays"][k].as_u64().unwrap())
        .sum();
    assert_eq!(v["rays"]["total"].as_u64().unwrap(), kinds);
    assert!(v["peak_memory_bytes"].as_u64().unwrap() > 0);
    assert_eq!(v["implicit_budget_exhausted"], 0);
    assert!(out.exists());
}

#[test]
fn info_and_check_json_count_the_scene() {
    let v = json(&rootray(&["info", &scene("spheres.kdl"), "--json"]));
    assert_eq!(v["primitives"]["sphere"], 4);
    assert_eq!(v["primitives"]["plane"], 1);
    assert_eq!(v["lights"], 2);
    assert_eq!(v["bounds"]["min"][0], -20.0);
    let v = json(&rootray(&["check", &scene("spheres.kdl"), "--json"]));
    assert_eq!(v["ok"], true);
    assert_eq!(v["instances"], 1);
    // A bad scene is still an error on stderr with exit 2, nothing on stdout.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.kdl");
    std::fs::write(&bad, "sphere radius=-1\n").unwrap();
    let o = rootray(&["check", bad.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
}

#[test]
fn roots_json_is_one_object_per_polynomial() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rootray"))
        .args(["roots", "--json", "--solver", "sturm"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"-6 11 -6 1\n# none\n1 0 1\n")
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    let lines: Vec<serde_json::Value> = String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["line"], 1);
    assert_eq!(lines[0]["solver"], "sturm");
    let roots: Vec<f64> = lines[0]["roots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_f64().unwrap())
        .collect();
    assert_eq!(roots.len(), 3);
    for (r, want) in roots.iter().zip([1.0, 2.0, 3.0]) {
        assert!((r - want).abs() < 1e-12, "{roots:?}");
    }
    assert_eq!(lines[1]["line"], 3);
    assert_eq!(lines[1]["roots"], serde_json::json!([]));
}

#[test]
fn bench_accuracy_and_bvh_json_carry_their_tables() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let tiny = ["--width", "16", "--height", "12", "--repeats", "1", "-q"];
    let mut args = vec!["bench", "accuracy", "-o", d, "--json"];
    let torus = scene("torus.kdl");
    args.push(&torus);
    args.extend(tiny);
    let v = json(&rootray(&args));
    let rows = v["rows"].as_array().unwrap();
    let reference = rows.iter().find(|r| r["setting"] == "reference").unwrap();
    assert_eq!(reference["holes"], 0.0);
    assert!(reference["CPU ms"].as_f64().unwrap() > 0.0);
    assert!(!v["summary"].as_array().unwrap().is_empty());

    let quadrics = scene("quadrics.kdl");
    let mut args = vec!["bench", "bvh", &quadrics, "-o", d, "--no-raw", "--json"];
    args.extend(tiny);
    let v = json(&rootray(&args));
    assert_eq!(v["cross_check_passed"], true);
    let settings = v["settings"].as_array().unwrap();
    assert!(settings.iter().all(|s| s["scene"] == "quadrics"));
    assert!(settings.iter().any(|s| s["build ms"].is_number()));
}

#[test]
fn bench_roots_json_has_rows_and_pareto_points_and_checks_its_directory_first() {
    // A file where the directory should be: refused before the sweep.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("file");
    std::fs::write(&file, "").unwrap();
    let start = std::time::Instant::now();
    let o = rootray(&["bench", "roots", "--quick", "-o", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot write the results here"));
    assert!(
        start.elapsed().as_secs_f64() < 2.0,
        "checked before the sweep"
    );

    let out = dir.path().join("plots");
    let v = json(&rootray(&[
        "bench",
        "roots",
        "--quick",
        "--json",
        "-o",
        out.to_str().unwrap(),
    ]));
    assert_eq!(v["quick"], true);
    let rows = v["rows"].as_array().unwrap();
    assert!(rows
        .iter()
        .any(|r| r["method"] == "sturm" && r["ns_per_solve"].is_number()));
    assert!(v["pareto"]
        .as_array()
        .unwrap()
        .iter()
        .any(|p| p["pareto"] == true));
    let svg = std::fs::read_to_string(out.join("roots-pareto.svg")).unwrap();
    assert!(svg.contains("<svg"));
}
