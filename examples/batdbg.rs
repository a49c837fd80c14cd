use rootray::math::{DVec3, Ray};
use rootray::shapes::Shape;
fn main() {
    let s = rootray::scene::load(std::path::Path::new("scenes/batman.kdl")).unwrap();
    let g = s.world.prototypes.iter().find(|p| p.name.starts_with("implicit-2d")).unwrap();
    let rootray::scene::world::GeometryKind::Shape(sh) = &g.geometries[0].kind else { panic!() };
    let mut bad = 0;
    let n = 20000;
    let o = DVec3::new(3.0, 4.0, 16.0);
    for k in 0..n {
        let x = -2.0 + 4.0 * ((k * 7919) % n) as f64 / n as f64 + 1e-7;
        let y = -1.0 + 1.5 * ((k * 104729) % n) as f64 / n as f64;
        let p = DVec3::new(x, y, 0.75);
        let r = Ray::new(o, p - o);
        match sh.intersect(&r, 0.0, f64::INFINITY) {
            Some(h) if (h.t - 1.0).abs() < 1e-9 && h.normal.z > 0.0 => {}
            h => {
                bad += 1;
                if bad < 10 {
                    println!("{x} {y}: {h:?}");
                }
            }
        }
    }
    println!("bad {bad} of {n}");
}
