use rootray::accel::{self, Backend};
use rootray::render::aov::primary_hit;
use rootray::scene::world::GeometryKind;
fn main() {
    let s = rootray::scene::load(std::path::Path::new("scenes/batman.kdl")).unwrap();
    let acc = accel::build(s.world.clone(), Backend::Bvh).unwrap();
    let frame = s.camera.frame(320, 240).unwrap();
    let g = s
        .world
        .prototypes
        .iter()
        .find(|p| p.name.starts_with("implicit-2d"))
        .unwrap();
    let GeometryKind::Shape(sh) = &g.geometries[0].kind else {
        panic!()
    };
    let mut bad = 0;
    for y in 0..240 {
        for x in 0..320 {
            let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
            let t = (0.75 - ray.origin.z) / ray.dir.z;
            let p = ray.at(t);
            let inside = sh.contains(p - rootray::math::DVec3::Z * 1e-9).unwrap();
            let h = primary_hit(acc.as_ref(), &frame, x, y);
            if inside && h.map(|h| h.surface.normal.z) != Some(1.0) {
                bad += 1;
                if bad < 5 {
                    println!("{x},{y} p={p:?} tcap={t} {:?}", h.map(|h| h.surface));
                }
            }
        }
    }
    println!("bad {bad}");
}
