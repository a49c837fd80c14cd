//! `rootray diff`: figures, the heat image, JSON, and the exit codes (0
//! within the tolerance, 1 beyond it, 2 when the images cannot be compared)
//! on 8- and 16-bit PNGs and multi-layer EXRs.
#![cfg(feature = "cli")]

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::rootray;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A 4x2 RGB8 PNG: black but for `changes` (pixel index, value).
fn png8(dir: &Path, name: &str, changes: &[(usize, u8)]) -> PathBuf {
    let mut px = vec![0u8; 4 * 2 * 3];
    for &(i, v) in changes {
        px[3 * i..3 * i + 3].fill(v);
    }
    let p = dir.join(name);
    image::RgbImage::from_raw(4, 2, px)
        .unwrap()
        .save(&p)
        .unwrap();
    p
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)))
}

#[test]
fn identical_images_exit_0_and_different_ones_1_with_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let a = png8(dir.path(), "a.png", &[(1, 200)]);
    let b = png8(dir.path(), "b.png", &[(1, 200)]);
    let c = png8(dir.path(), "c.png", &[(1, 204), (5, 255)]);
    let o = rootray(&["diff", s(&a), s(&b)]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stdout).contains("0 of 8 pixels differ"));

    let heat = dir.path().join("heat.png");
    let o = rootray(&["diff", s(&a), s(&c), "--json", "-o", s(&heat)]);
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let v = json(&o);
    let l = &v["layers"][0];
    assert_eq!(v["within_tolerance"], false);
    assert_eq!(l["differing_pixels"], 2);
    assert_eq!(l["pixels"], 8);
    assert!((l["max_error"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    // 3 samples of 4 levels and 3 of 255 over 24 samples.
    let mse = (3.0 * 16.0 + 3.0 * 255.0 * 255.0) / 24.0 / (255.0 * 255.0);
    assert!((l["rmse"].as_f64().unwrap() - f64::sqrt(mse)).abs() < 1e-12);
    assert!((l["psnr_db"].as_f64().unwrap() - 10.0 * (1.0 / mse).log10()).abs() < 1e-9);
    // The heat image: the worst pixel red, an agreeing one dimmed black.
    let h = image::open(&heat).unwrap().to_rgb8();
    assert_eq!(h.get_pixel(1, 1).0, [255, 0, 0]);
    assert_eq!(h.get_pixel(0, 0).0, [0, 0, 0]);

    // Within a tolerance of 5 levels only the white pixel differs.
    let o = rootray(&["diff", s(&a), s(&c), "--json", "--tolerance", "0.02"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(json(&o)["layers"][0]["differing_pixels"], 1);
    let o = rootray(&["diff", s(&a), s(&c), "--tolerance", "1"]);
    assert_eq!(o.status.code(), Some(0));
}

#[test]
fn an_8_bit_and_a_16_bit_png_of_one_picture_are_equal() {
    let dir = tempfile::tempdir().unwrap();
    let a = png8(dir.path(), "a.png", &[(3, 17), (6, 255)]);
    let wide: Vec<u16> = image::open(&a)
        .unwrap()
        .to_rgb8()
        .into_raw()
        .iter()
        .map(|&v| v as u16 * 257)
        .collect();
    let b = dir.path().join("b16.png");
    image::ImageBuffer::<image::Rgb<u16>, _>::from_raw(4, 2, wide)
        .unwrap()
        .save(&b)
        .unwrap();
    assert_eq!(image::open(&b).unwrap().color(), image::ColorType::Rgb16);
    let o = rootray(&["diff", s(&a), s(&b)]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
}

fn exr(path: &Path, depth: &[f32]) {
    use exr::prelude::*;
    let size = Vec2(2, 2);
    let rgb = Layer::new(
        size,
        LayerAttributes::named("beauty"),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(smallvec::smallvec![
            AnyChannel::new("R", FlatSamples::F32(vec![0.5; 4])),
            AnyChannel::new("G", FlatSamples::F32(vec![0.25; 4])),
        ]),
    );
    let z = Layer::new(
        size,
        LayerAttributes::named("depth"),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(smallvec::smallvec![AnyChannel::new(
            "Z",
            FlatSamples::F32(depth.to_vec())
        )]),
    );
    Image::from_layers(
        ImageAttributes::new(IntegerBounds::from_dimensions(size)),
        vec![rgb, z],
    )
    .write()
    .to_file(path)
    .unwrap();
}

#[test]
fn exr_layers_are_compared_each_and_each_gets_a_heat_image() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
    exr(&a, &[1.0, 2.0, 3.0, 4.0]);
    exr(&b, &[1.0, 2.0, 3.5, 4.0]);
    let heat = dir.path().join("heat.png");
    let o = rootray(&["diff", s(&a), s(&b), "--json", "-o", s(&heat)]);
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let v = json(&o);
    let layers = v["layers"].as_array().unwrap();
    assert_eq!(layers.len(), 2);
    let by_name = |n: &str| layers.iter().find(|l| l["layer"] == n).unwrap();
    assert_eq!(by_name("beauty")["differing_pixels"], 0);
    assert_eq!(by_name("depth")["differing_pixels"], 1);
    assert_eq!(by_name("depth")["max_error"], 0.5);
    assert!(heat.exists());
    assert!(
        dir.path().join("heat-depth.png").exists() || dir.path().join("heat-beauty.png").exists()
    );
}

#[test]
fn missing_files_and_size_mismatches_exit_2_and_say_so() {
    let dir = tempfile::tempdir().unwrap();
    let a = png8(dir.path(), "a.png", &[]);
    let missing = dir.path().join("nope.png");
    let o = rootray(&["diff", s(&a), s(&missing)]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("nope.png") && err.contains("No such file"),
        "{err}"
    );

    let small = dir.path().join("small.png");
    image::RgbImage::new(2, 2).save(&small).unwrap();
    let o = rootray(&["diff", s(&a), s(&small)]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("size mismatch: 4x2 against 2x2"), "{err}");

    let text = dir.path().join("text.png");
    std::fs::write(&text, "not an image").unwrap();
    let o = rootray(&["diff", s(&a), s(&text)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("text.png: not a PNG or EXR"));
}
