use rootray::math::{Aabb, DVec3, Ray};
use rootray::poly::{SolveMode, Solver};
use rootray::shapes::algebraic::{parse::parse, Algebraic, NormalMethod};
use rootray::shapes::Shape;
fn main() {
    for solver in Solver::ALL {
        for n in 1..=8 {
            let f = parse(&format!("(x^2+y^2+z^2)^{n} - 4^{n}"), &[]).unwrap();
            let s = Algebraic::new(
                f,
                Aabb::new(DVec3::splat(-2.2), DVec3::splat(2.2)),
                None,
                solver,
                NormalMethod::Gradient,
            );
            for &d in &[5.0, 1e4] {
                let ray = Ray::new(DVec3::new(0.3, -0.2, d), DVec3::new(0.0, 0.0, -1.0));
                let want = d - (4.0f64 - 0.13).sqrt();
                let h = s.intersect(&ray, 0.0, f64::INFINITY).map(|h| h.t);
                if h.map_or(true, |t| (t - want).abs() > 1e-9 * d) {
                    let (seg, p) = s.segment(&ray, 0.0, f64::INFINITY).unwrap();
                    let all = solver.solve(&p, 0.0, 1.0, SolveMode::All);
                    let first = solver.solve(&p, 0.0, 1.0, SolveMode::First);
                    println!("{solver} deg {} d {d}: got {h:?} want {want}; all {:?} first {:?} seg {} {} poly {:?}", 2*n, &all[..], &first[..], seg.lo, seg.hi, p.coeffs());
                }
            }
        }
    }
}
