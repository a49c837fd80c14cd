//! `rootray check SCENE`: parse and validate only.

use std::path::Path;

use super::CliError;

pub fn run(path: &Path, json: bool) -> Result<(), CliError> {
    let start = std::time::Instant::now();
    let scene = rootray::scene::load(path)?;
    if json {
        super::json::print(&serde_json::json!({
            "scene": path.display().to_string(),
            "ok": true,
            "objects": scene.world.prototypes.len(),
            "instances": scene.world.instances.len(),
            "lights": scene.lights.len(),
            "seconds": { "load": start.elapsed().as_secs_f64() },
        }));
        return Ok(());
    }
    println!(
        "{}: ok ({} objects, {} instances)",
        path.display(),
        scene.world.prototypes.len(),
        scene.world.instances.len()
    );
    Ok(())
}
