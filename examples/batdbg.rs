use std::collections::HashMap;
use rootray::implicit::solve::*;
use rootray::implicit::surface::*;
use rootray::implicit::compile;
use rootray::math::DVec3;
fn main() {
    let tape = compile("max(sqrt(x^2+y^2+z^2) - 1, 0.6 - sqrt((x-0.3)^2+y^2+z^2))", &HashMap::new()).unwrap();
    let o = DVec3::new(2.495696216015622, 5.401774985999964, 0.7696280906973152);
    let d = DVec3::new(-2.853696216015569, -5.428674985999805, -0.5759280906972799);
    let mut buf = Buffers::default();
    let mut g = TapeRay { tape: &tape, o, d, buf: &mut buf };
    for i in 0..=20 { let t = 0.7 + 0.2 * i as f64 / 20.0; println!("{t:.3} {}", g.value(t)); }
    let mut out = Vec::new();
    find_roots_lipschitz(&mut g, 0.6, 1.2, 1e-15, true, &mut out);
    println!("{out:?}");
    use rootray::shapes::Shape;
    let s = rootray::implicit::ImplicitSurface::new("i", tape.clone(), rootray::math::Aabb::new(DVec3::splat(-1.1), DVec3::splat(1.1))).with_method(Method::Lipschitz);
    let ray = rootray::math::Ray::new(o, d);
    let (t0, t1) = s.bounds().ray_range(&ray, 0.0, f64::INFINITY).unwrap();
    let dt = min_width(o.abs().max_element(), d.abs().max_element(), t1, 1.1);
    println!("{t0} {t1} {dt} {:?}", s.intersect(&ray, 0.0, f64::INFINITY));
    let mut out = Vec::new();
    let mut g = TapeRay { tape: &tape, o, d, buf: &mut buf };
    find_roots_lipschitz(&mut g, t0, t1, dt, true, &mut out);
    println!("{out:?}");
}
#[allow(dead_code)]
fn unused() {}
