//! Output files of `rootray render` and `rootray merge`: the format the
//! extension names, standard output, OpenEXR layers read back with the `exr`
//! crate, PNG bit depths and metadata, crop windows, tiles merged bit for
//! bit into the single-process image, and numbered animation frames.
#![cfg(feature = "cli")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use exr::prelude::{read, FlatSamples, ReadChannels, ReadLayers};

mod common;
use common::rootray;

fn ok(args: &[&str]) -> Output {
    let o = rootray(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn shipped(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
        .display()
        .to_string()
}

fn path(dir: &Path, name: &str) -> String {
    dir.join(name).display().to_string()
}

/// A unit sphere 5 units in front of the camera, filling the middle of a
/// 33 x 33 image whose center pixel's ray is the view axis.
const SPHERE: &str = r#"
settings width=33 height=33 spp=2
camera { position 0 0 5; look-at 0 0 0; fov 40 }
point-light { position 3 3 5 }
sphere radius=1 { center 0 0 0 }
"#;

fn sphere_scene(dir: &Path) -> String {
    let p = dir.join("sphere.kdl");
    std::fs::write(&p, SPHERE).unwrap();
    p.display().to_string()
}

#[test]
fn the_extension_names_the_format_and_others_exit_2() {
    let d = tempfile::tempdir().unwrap();
    let s = sphere_scene(d.path());
    ok(&["render", &s, "-o", &path(d.path(), "a.exr"), "--quiet"]);
    ok(&["render", &s, "-o", &path(d.path(), "a.jpg"), "--quiet"]);
    ok(&["render", &s, "-o", &path(d.path(), "a.PNG"), "--quiet"]);
    let bytes = |n: &str| std::fs::read(d.path().join(n)).unwrap();
    assert_eq!(&bytes("a.exr")[..4], &[0x76, 0x2f, 0x31, 0x01]);
    assert_eq!(&bytes("a.jpg")[..3], &[0xff, 0xd8, 0xff]);
    assert_eq!(&bytes("a.PNG")[..8], b"\x89PNG\r\n\x1a\n");
    for bad in ["a.tiff", "noextension"] {
        let out = path(d.path(), bad);
        let o = rootray(&["render", &s, "-o", &out, "--quiet"]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(
            stderr(&o).contains(&out) && stderr(&o).contains(".png, .exr or .jpg"),
            "{}",
            stderr(&o)
        );
        assert!(!Path::new(&out).exists());
    }
}

#[test]
fn dash_writes_the_png_to_standard_output() {
    let d = tempfile::tempdir().unwrap();
    let s = sphere_scene(d.path());
    let o = ok(&["render", &s, "-o", "-", "--quiet"]);
    ok(&["render", &s, "-o", &path(d.path(), "a.png"), "--quiet"]);
    assert_eq!(o.stdout, std::fs::read(d.path().join("a.png")).unwrap());
    assert!(!d.path().join("-").exists() && !Path::new("-").exists());
    let o = rootray(&["render", &s, "-o", "-", "--frames", "0..1", "--quiet"]);
    assert_eq!(o.status.code(), Some(2));
}

#[cfg(unix)]
#[test]
fn new_files_follow_the_umask_and_a_missing_directory_is_named() {
    use std::os::unix::fs::PermissionsExt;
    let d = tempfile::tempdir().unwrap();
    let s = sphere_scene(d.path());
    // The child runs under umask 022 through the shell.
    let out = path(d.path(), "m.exr");
    let st = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "umask 022 && exec '{}' render '{s}' -o '{out}' --quiet",
            env!("CARGO_BIN_EXE_rootray")
        ))
        .status()
        .unwrap();
    assert!(st.success());
    let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o644);
    let missing = path(d.path(), "no/such/dir/a.png");
    let o = rootray(&["render", &s, "-o", &missing, "--quiet"]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains(&missing) && e.contains("does not exist") && !e.contains(".rootray-"),
        "{e}"
    );
}

fn exr_channels(file: &str) -> (Vec<(String, FlatSamples)>, (usize, usize)) {
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(file)
        .unwrap();
    let layer = &image.layer_data[0];
    let channels = layer
        .channel_data
        .list
        .iter()
        .map(|c| (c.name.to_string(), c.sample_data.clone()))
        .collect();
    (channels, (layer.size.0, layer.size.1))
}

#[test]
fn an_exr_holds_the_beauty_and_every_aov_in_scene_units() {
    let d = tempfile::tempdir().unwrap();
    let s = sphere_scene(d.path());
    let out = path(d.path(), "all.exr");
    ok(&["render", &s, "-o", &out, "--quiet"]);
    let (channels, size) = exr_channels(&out);
    assert_eq!(size, (33, 33));
    let names: Vec<&str> = channels.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "B",
            "G",
            "R",
            "depth.Z",
            "error.Y",
            "hit.Y",
            "id.geometry",
            "id.instance",
            "normal.X",
            "normal.Y",
            "normal.Z",
            "position.X",
            "position.Y",
            "position.Z"
        ]
    );
    let f = |name: &str, x: usize, y: usize| -> f32 {
        match &channels.iter().find(|(n, _)| n == name).unwrap().1 {
            FlatSamples::F32(v) => v[y * 33 + x],
            other => panic!("{name}: {other:?}"),
        }
    };
    let u = |name: &str, x: usize, y: usize| -> u32 {
        match &channels.iter().find(|(n, _)| n == name).unwrap().1 {
            FlatSamples::U32(v) => v[y * 33 + x],
            other => panic!("{name}: {other:?}"),
        }
    };
    // The center ray runs down the axis: it meets the sphere 4 units away at
    // (0, 0, 1), normal +z.
    assert!(
        (f("depth.Z", 16, 16) - 4.0).abs() < 1e-5,
        "{}",
        f("depth.Z", 16, 16)
    );
    assert!((f("position.Z", 16, 16) - 1.0).abs() < 1e-5);
    assert!(f("position.X", 16, 16).abs() < 1e-5);
    assert!((f("normal.Z", 16, 16) - 1.0).abs() < 1e-5);
    assert_eq!(f("hit.Y", 16, 16), 1.0);
    let err = f("error.Y", 16, 16);
    assert!(err > 0.0 && err < 1e-9, "error bound {err}");
    assert_eq!(f("error.Y", 0, 0), 0.0);
    assert_eq!((u("id.instance", 16, 16), u("id.geometry", 16, 16)), (0, 0));
    assert!(f("R", 16, 16) > 0.0, "the lit sphere has radiance");
    // The corner misses.
    assert_eq!(f("depth.Z", 0, 0), f32::INFINITY);
    assert_eq!(f("hit.Y", 0, 0), 0.0);
    assert_eq!(u("id.instance", 0, 0), u32::MAX);
    // Off the axis, depth is the distance to the hit point in scene units.
    let (x, y) = (12, 20);
    let p = [
        f("position.X", x, y),
        f("position.Y", x, y),
        f("position.Z", x, y) - 5.0,
    ];
    let dist = p.iter().map(|c| c * c).sum::<f32>().sqrt();
    assert!((f("depth.Z", x, y) - dist).abs() < 1e-4);

    // A list picks layers.
    let out = path(d.path(), "two.exr");
    ok(&["render", &s, "-o", &out, "--aov", "depth,normal", "--quiet"]);
    let names: Vec<String> = exr_channels(&out).0.into_iter().map(|(n, _)| n).collect();
    assert_eq!(names, ["depth.Z", "normal.X", "normal.Y", "normal.Z"]);
    // A PNG holds one, and not position.
    for aov in ["depth,normal", "position", "error"] {
        let o = rootray(&[
            "render",
            &s,
            "-o",
            &path(d.path(), "x.png"),
            "--aov",
            aov,
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(2), "{aov}");
    }
}

#[test]
fn png_metadata_and_16_bit_samples() {
    let d = tempfile::tempdir().unwrap();
    let s = sphere_scene(d.path());
    let (p8, p16) = (path(d.path(), "8.png"), path(d.path(), "16.png"));
    ok(&["render", &s, "-o", &p8, "--quiet"]);
    ok(&["render", &s, "-o", &p16, "--bit-depth", "16", "--quiet"]);
    let decode =
        |p: &str| rootray::render::png::PngImage::decode(&std::fs::read(p).unwrap()).unwrap();
    let (a, b) = (decode(&p8), decode(&p16));
    assert_eq!((a.bits, b.bits), (8, 16));
    let text = |i: &rootray::render::png::PngImage, k: &str| {
        i.text
            .iter()
            .find(|(key, _)| key == k)
            .map(|(_, v)| v.clone())
            .unwrap()
    };
    assert_eq!(
        text(&a, "Software"),
        format!("rootray {}", env!("CARGO_PKG_VERSION"))
    );
    assert_eq!(
        text(&a, "rootray:scene-hash"),
        rootray::render::metadata::scene_hash(SPHERE.as_bytes())
    );
    assert!(text(&a, "rootray:settings").contains("spp=2"));
    // The 16-bit image is the 8-bit one with finer steps.
    for (k, &v8) in a.data.iter().enumerate() {
        let v16 = u16::from_be_bytes([b.data[2 * k], b.data[2 * k + 1]]);
        assert!(
            (v16 as f64 / 257.0 - v8 as f64).abs() <= 0.51,
            "sample {k}: {v8} vs {v16}"
        );
    }
}

/// Renders `scene` whole and in `n` tiles (with `extra` arguments), merges
/// the tiles and returns (single-process bytes, merged bytes).
fn whole_and_merged(
    dir: &Path,
    scene: &str,
    ext: &str,
    n: u32,
    extra: &[&str],
) -> (Vec<u8>, Vec<u8>) {
    let whole = path(dir, &format!("whole.{ext}"));
    let mut args = vec!["render", scene, "-o", &whole, "--quiet"];
    args.extend(extra);
    ok(&args);
    let tiles: Vec<String> = (0..n)
        .map(|i| path(dir, &format!("tile{i}.{ext}")))
        .collect();
    for (i, t) in tiles.iter().enumerate() {
        let tile = format!("{i}/{n}");
        // Different thread counts for good measure.
        let threads = (i % 3 + 1).to_string();
        let mut args = vec![
            "render",
            scene,
            "-o",
            t,
            "--tile",
            &tile,
            "--threads",
            &threads,
            "--quiet",
        ];
        args.extend(extra);
        ok(&args);
    }
    let merged = path(dir, &format!("merged.{ext}"));
    // In any order.
    let mut args = vec!["merge".to_string()];
    args.extend(tiles.iter().rev().cloned());
    args.extend(["-o".to_string(), merged.clone()]);
    let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    ok(&args);
    (
        std::fs::read(whole).unwrap(),
        std::fs::read(merged).unwrap(),
    )
}

#[test]
fn four_tiles_merge_into_the_single_process_image_bit_for_bit() {
    let d = tempfile::tempdir().unwrap();
    // spp=2: the Sobol samples of a tile's pixels are the whole image's.
    let scene = shipped("quadrics.kdl");
    let size = ["--width", "70", "--height", "45", "--backend", "bvh"];
    for ext in ["png", "exr"] {
        let (whole, merged) = whole_and_merged(d.path(), &scene, ext, 4, &size);
        assert!(
            whole == merged,
            "{ext}: merged tiles differ from the whole render"
        );
    }
    let (whole, merged) = whole_and_merged(
        d.path(),
        &scene,
        "png",
        3,
        &[&size[..], &["--bit-depth", "16"]].concat(),
    );
    assert!(whole == merged, "16-bit PNG");
    // Tiles of a crop window merge into the crop render.
    let crop = [&size[..], &["--crop", "10", "5", "61", "40"]].concat();
    for ext in ["png", "exr"] {
        let (whole, merged) = whole_and_merged(d.path(), &scene, ext, 4, &crop);
        assert!(whole == merged, "{ext} crop");
    }
}

#[test]
fn tiles_that_do_not_fit_are_refused_with_exit_2() {
    let d = tempfile::tempdir().unwrap();
    let s = sphere_scene(d.path());
    let t = |i: u32, n: u32, extra: &[&str]| {
        let out = path(d.path(), &format!("t{i}-{n}-{}.png", extra.len()));
        let tile = format!("{i}/{n}");
        let mut args = vec!["render", &s, "-o", &out, "--tile", &tile, "--quiet"];
        args.extend(extra);
        ok(&args);
        out
    };
    let (a, b, c) = (t(0, 3, &[]), t(1, 3, &[]), t(2, 3, &[]));
    let other = t(2, 3, &["--spp", "3"]);
    let m = path(d.path(), "m.png");
    let gap = rootray(&["merge", &a, &c, "-o", &m]);
    assert_eq!(gap.status.code(), Some(2));
    assert!(stderr(&gap).contains("uncovered"), "{}", stderr(&gap));
    let overlap = rootray(&["merge", &a, &b, &b, &c, "-o", &m]);
    assert!(stderr(&overlap).contains("overlap"), "{}", stderr(&overlap));
    let settings = rootray(&["merge", &a, &b, &other, "-o", &m]);
    assert_eq!(settings.status.code(), Some(2));
    assert!(
        stderr(&settings).contains("settings"),
        "{}",
        stderr(&settings)
    );
    let format = rootray(&["merge", &a, &b, &c, "-o", &path(d.path(), "m.exr")]);
    assert_eq!(format.status.code(), Some(2));
    assert!(!Path::new(&m).exists());
    ok(&["merge", &a, &b, &c, "-o", &m]);
    for bad in [
        &["--tile", "3/3"][..],
        &["--tile", "0/40"],
        &["--tile", "x"],
        &["--crop", "0", "0", "34", "5"],
    ] {
        let mut args = vec!["render", &s, "-o", &m, "--quiet"];
        args.extend(bad);
        assert_eq!(rootray(&args).status.code(), Some(2), "{bad:?}");
    }
    // A depth PNG is normalised over the image: no tiles of it.
    let o = rootray(&[
        "render", &s, "-o", &m, "--aov", "depth", "--tile", "0/2", "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn frames_take_a_step_and_a_number_pattern() {
    let d = tempfile::tempdir().unwrap();
    let scene = shipped("blob-anim.kdl");
    let out = path(d.path(), "f-###.png");
    ok(&[
        "render",
        &scene,
        "-o",
        &out,
        "--frames",
        "2..6:2",
        "--width",
        "24",
        "--height",
        "18",
        "--backend",
        "bvh",
        "--quiet",
    ]);
    let files: Vec<PathBuf> = ["f-002.png", "f-004.png", "f-006.png"]
        .iter()
        .map(|n| d.path().join(n))
        .collect();
    for f in &files {
        assert!(f.exists(), "{}", f.display());
    }
    assert!(!d.path().join("f-003.png").exists());
    assert_ne!(
        std::fs::read(&files[0]).unwrap(),
        std::fs::read(&files[2]).unwrap()
    );
    let o = rootray(&[
        "render", &scene, "-o", &out, "--frames", "2..6:0", "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
}
