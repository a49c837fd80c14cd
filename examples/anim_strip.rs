//! Writes a film strip of an animated scene: frames side by side in one PNG
//! (`docs/blob-anim-strip.png` is 8 frames of `scenes/blob-anim.kdl`).
//!
//! ```text
//! cargo run --release --example anim_strip -- scenes/blob-anim.kdl docs/blob-anim-strip.png 0 6 12 18 24 30 36 42
//! ```

use std::path::Path;
use std::process::ExitCode;

use rootray::accel::{self, Backend};
use rootray::render::aov::Aov;
use rootray::render::{render, RenderRequest};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;

fn frame(scene_path: &Path, n: u32) -> Result<Vec<u8>, String> {
    let fps = rootray::scene::load(scene_path)
        .map_err(|e| e.to_string())?
        .options
        .fps;
    let scene =
        rootray::scene::format::load_at(scene_path, n as f64 / fps).map_err(|e| e.to_string())?;
    let accel = accel::build(scene.world.clone(), Backend::default_available())
        .map_err(|e| e.to_string())?;
    let req = RenderRequest {
        width: WIDTH,
        height: HEIGHT,
        spp: 1,
        aov: Aov::Color,
        threads: 0,
    };
    let (film, _) = render(&scene, accel.as_ref(), &req).map_err(|e| e.to_string())?;
    Ok(film.to_rgb8())
}

fn run(args: &[String]) -> Result<(), String> {
    let [scene, out, frames @ ..] = args else {
        return Err("usage: anim_strip SCENE OUT.png FRAME...".into());
    };
    let frames: Vec<u32> = frames
        .iter()
        .map(|f| {
            f.parse()
                .map_err(|_| format!("`{f}` is not a frame number"))
        })
        .collect::<Result<_, _>>()?;
    if frames.is_empty() {
        return Err("no frames given".into());
    }
    let mut strip = image::RgbImage::new(WIDTH * frames.len() as u32, HEIGHT);
    for (k, &n) in frames.iter().enumerate() {
        let px = frame(Path::new(scene), n)?;
        for (i, rgb) in px.chunks_exact(3).enumerate() {
            let (x, y) = (i as u32 % WIDTH, i as u32 / WIDTH);
            strip.put_pixel(
                k as u32 * WIDTH + x,
                y,
                image::Rgb([rgb[0], rgb[1], rgb[2]]),
            );
        }
    }
    strip.save(out).map_err(|e| format!("{out}: {e}"))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
