//! Coincident surfaces resolve to one surface, the same on both backends:
//! two hits whose `t` agree within their error bounds go to the smaller
//! address (`world::ClosestHit`), so a shared shell shows one object, not
//! noise.

use std::path::Path;

use rootray::accel::{self, Backend};
use rootray::render::aov::primary_hit;

/// The same torus three times: as placed, turned a full turn and turned a
/// quarter turn about its own axis (the same surface, rounded differently).
const SCENE: &str = r#"
camera { position 0 4 6; look-at 0 0 0; fov 40 }
object "ring" { torus { major 1.5; minor 0.5 } }
instance "ring" { rotate-x 90 }
instance "ring" { rotate-x 90; rotate-y 360 }
instance "ring" { rotate-x 90; rotate-y 90 }
"#;

#[test]
fn a_shared_shell_shows_its_first_object_on_every_backend() {
    let scene = rootray::scene::format::load_str(SCENE, Path::new("coincident.kdl")).unwrap();
    let (w, h) = (120u32, 90u32);
    let frame = scene.camera.frame(w, h).unwrap();
    for &backend in Backend::available() {
        let accel = accel::build(scene.world.clone(), backend).unwrap();
        let mut hits = 0;
        for y in 0..h {
            for x in 0..w {
                if let Some(hit) = primary_hit(accel.as_ref(), &frame, x, y) {
                    hits += 1;
                    assert_eq!(hit.prim.instance, 0, "{backend}: pixel {x},{y}: {hit:?}");
                }
            }
        }
        assert!(hits > 1000, "{backend}: {hits} hits");
    }
}
