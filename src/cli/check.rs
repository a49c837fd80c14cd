//! `rootray check SCENE`: parse and validate only.

use std::path::Path;

use super::CliError;

pub fn run(path: &Path) -> Result<(), CliError> {
    let scene = rootray::scene::load(path)?;
    println!(
        "{}: ok ({} objects, {} instances)",
        path.display(),
        scene.world.prototypes.len(),
        scene.world.instances.len()
    );
    Ok(())
}
