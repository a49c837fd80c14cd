//! Test and benchmark suites: polynomials with honestly known roots.
//!
//! * From-roots suites build the coefficients in double-double from the
//!   roots and round once ([`Poly::from_roots_and_pairs`]), so the reference
//!   is the construction roots.
//! * Torus suites intersect rays with `(x²+y²+z²+R²-r²)² - 4R²(x²+y²) = 0`.
//!   The reference roots are those of the quartic formed in double-double
//!   from the same f64 ray, isolated by derivative bracketing and bisected on
//!   verified sign changes of the double-double polynomial
//!   ([`reference_roots_dd`]). Suites come with and without the origin shift
//!   of [`RayConditioning`]; errors are always measured in the original `t`.
//!
//! Generation is deterministic (SplitMix64 seeded per suite) so tests and
//! benchmark rows are reproducible.

use super::extremes::{generate_extreme, Extreme};
use crate::math::{DVec3, Ray};
use crate::poly::wide_range::WideTerms;
use crate::poly::{DoubleDouble, Poly, RayConditioning, SolveMode, MAX_DEGREE};
use std::ops::{Add, Mul, Sub};

/// SplitMix64: tiny, fast, good enough for test-case generation. The one
/// generator of the benchmarks and the tests (suites, random rays, random
/// CSG trees), so every generated case is reproducible from its seed.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    /// Uniform in the cube `[-r, r]³`.
    pub fn in_cube(&mut self, r: f64) -> DVec3 {
        DVec3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
    }
    /// A uniformly distributed unit vector.
    pub fn unit_vector(&mut self) -> DVec3 {
        loop {
            let v = self.in_cube(1.0);
            let l = v.length();
            if l > 1e-3 && l <= 1.0 {
                return v / l;
            }
        }
    }
    /// A ray from a random point at distance `dist` of the origin aimed at
    /// a random point of the cube `[-spread, spread]³`, its direction not
    /// normalised: a mix of hits and misses on an object about the origin.
    pub fn ray_at(&mut self, dist: f64, spread: f64) -> Ray {
        let o = self.unit_vector() * dist;
        Ray::new(o, self.in_cube(spread) - o)
    }
}

/// One polynomial with its reference roots.
#[derive(Clone, Debug)]
pub struct Case {
    pub poly: Poly,
    pub t0: f64,
    pub t1: f64,
    /// Distinct real roots in `[t0, t1]` (in the *reported* variable mapped
    /// through `map`), increasing.
    pub roots: Vec<f64>,
    /// Maps solver output to the variable of `roots` (identity unless the
    /// ray was conditioned).
    pub map: RayConditioning,
    /// Relative distance within which a found root matches a reference one
    /// (per root: at least the suite's tolerance, widened to `16 u cond(r)`
    /// where the root's condition number says the f64 coefficients cannot
    /// pin it down better; capped at 1e-3).
    pub match_tol: Vec<f64>,
    /// Denominator floor of the relative error (roots at 0).
    pub scale_floor: f64,
    /// Relative condition number of each reference root ([`root_condition`],
    /// converted to the variable of `roots`): `u * cond` is the error that
    /// the rounding of the coefficients alone can cause.
    pub cond: Vec<f64>,
    /// Tangent points (no real root in exact arithmetic, but `p` within its
    /// f64 rounding bound of zero): a root reported within `1e-6` relative
    /// of one is neither spurious nor required.
    pub optional: Vec<f64>,
}

/// The suites of the issue. `Torus*` are quartic-only.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SuiteKind {
    Random,
    Cluster4,
    Cluster8,
    Double,
    Triple,
    Wilkinson,
    Magnitudes,
    SmallLeading,
    Ends,
    TorusRandom {
        shifted: bool,
    },
    TorusGrazing {
        shifted: bool,
    },
    TorusAxis {
        shifted: bool,
    },
    TorusFarEye {
        shifted: bool,
    },
    /// The families of [`super::extremes`].
    Extreme(Extreme),
}

impl SuiteKind {
    pub const FROM_ROOTS: [SuiteKind; 9] = [
        SuiteKind::Random,
        SuiteKind::Cluster4,
        SuiteKind::Cluster8,
        SuiteKind::Double,
        SuiteKind::Triple,
        SuiteKind::Wilkinson,
        SuiteKind::Magnitudes,
        SuiteKind::SmallLeading,
        SuiteKind::Ends,
    ];

    /// The extreme families ([`super::extremes`]).
    pub const EXTREMES: [SuiteKind; 4] = [
        SuiteKind::Extreme(Extreme::ALL[0]),
        SuiteKind::Extreme(Extreme::ALL[1]),
        SuiteKind::Extreme(Extreme::ALL[2]),
        SuiteKind::Extreme(Extreme::ALL[3]),
    ];

    pub fn torus(shifted: bool) -> [SuiteKind; 4] {
        [
            SuiteKind::TorusRandom { shifted },
            SuiteKind::TorusGrazing { shifted },
            SuiteKind::TorusAxis { shifted },
            SuiteKind::TorusFarEye { shifted },
        ]
    }

    pub fn is_torus(&self) -> bool {
        matches!(
            self,
            SuiteKind::TorusRandom { .. }
                | SuiteKind::TorusGrazing { .. }
                | SuiteKind::TorusAxis { .. }
                | SuiteKind::TorusFarEye { .. }
        )
    }

    /// Suites whose roots are simple and reasonably conditioned, so that
    /// their errors measure the solver rather than the problem: the
    /// accuracy axis of the benchmark's Pareto table. (Clusters, multiple
    /// roots and Wilkinson's polynomials are limited by conditioning alone:
    /// there every solver's error is the same few digits.)
    pub fn well_conditioned(&self) -> bool {
        self.is_torus()
            || matches!(
                self,
                SuiteKind::Random
                    | SuiteKind::Ends
                    | SuiteKind::Magnitudes
                    | SuiteKind::SmallLeading
            )
    }

    /// Smallest degree the suite makes sense for.
    pub fn min_degree(&self) -> usize {
        match self {
            SuiteKind::Triple => 3,
            SuiteKind::Cluster4 | SuiteKind::Cluster8 | SuiteKind::Double | SuiteKind::Ends => 2,
            SuiteKind::SmallLeading => 2,
            SuiteKind::Extreme(e) => e.min_degree(),
            _ => 1,
        }
    }

    pub fn name(&self) -> String {
        let torus = |n: &str, s: bool| format!("torus-{n}{}", if s { "-shifted" } else { "" });
        match *self {
            SuiteKind::Random => "random".into(),
            SuiteKind::Cluster4 => "cluster-1e-4".into(),
            SuiteKind::Cluster8 => "cluster-1e-8".into(),
            SuiteKind::Double => "double".into(),
            SuiteKind::Triple => "triple".into(),
            SuiteKind::Wilkinson => "wilkinson".into(),
            SuiteKind::Magnitudes => "magnitudes".into(),
            SuiteKind::SmallLeading => "small-leading".into(),
            SuiteKind::Ends => "ends".into(),
            SuiteKind::TorusRandom { shifted } => torus("random", shifted),
            SuiteKind::TorusGrazing { shifted } => torus("grazing", shifted),
            SuiteKind::TorusAxis { shifted } => torus("axis", shifted),
            SuiteKind::TorusFarEye { shifted } => torus("far-eye", shifted),
            SuiteKind::Extreme(e) => e.name().into(),
        }
    }
}

/// `count` cases of `kind` at `degree` (ignored for torus suites, which
/// are quartics). Deterministic in `seed`.
pub fn generate(kind: SuiteKind, degree: usize, count: usize, seed: u64) -> Vec<Case> {
    if let SuiteKind::Extreme(e) = kind {
        return generate_extreme(e, degree.clamp(1, MAX_DEGREE), count, seed);
    }
    let mut rng = Rng::new(seed ^ (degree as u64) << 32);
    (0..count)
        .map(|_| match kind {
            k if k.is_torus() => torus_case(k, &mut rng),
            _ => from_roots_case(kind, degree.clamp(1, MAX_DEGREE), &mut rng),
        })
        .collect()
}

/// Fills `out` (up to `n` entries) with reals in `[lo, hi]` that keep a
/// relative gap `gap` from each other and from `avoid`.
fn spaced(rng: &mut Rng, n: usize, lo: f64, hi: f64, gap: f64, avoid: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = Vec::with_capacity(n);
    let mut tries = 0;
    while v.len() < n && tries < 10_000 {
        tries += 1;
        let x = rng.range(lo, hi);
        if v.iter().chain(avoid).all(|&y| (x - y).abs() >= gap) {
            v.push(x);
        }
    }
    v
}

/// `n_real` real roots in `[lo, hi]` (spaced by `gap` and away from
/// `avoid`) and as many complex pairs as fit in `total - n_real`.
fn random_mix(
    rng: &mut Rng,
    total: usize,
    lo: f64,
    hi: f64,
    gap: f64,
    avoid: &[f64],
) -> (Vec<f64>, Vec<(f64, f64)>) {
    let n_pairs = if total >= 2 {
        rng.below(total / 2 + 1)
    } else {
        0
    };
    let n_pairs = n_pairs.min(total / 2);
    let real = spaced(rng, total - 2 * n_pairs, lo, hi, gap, avoid);
    let pairs = (0..n_pairs)
        .map(|_| (rng.range(lo, hi), rng.range(0.05, 0.8) * (hi - lo)))
        .collect();
    (real, pairs)
}

fn from_roots_case(kind: SuiteKind, d: usize, rng: &mut Rng) -> Case {
    let d = d.max(kind.min_degree());
    let (t0, t1) = (0.0, 1.0);
    let mut special: Vec<f64> = Vec::new();
    let mut match_tol = 1e-6;
    let (mut real, pairs, t0, t1, scale) = match kind {
        SuiteKind::Random => {
            let (r, p) = random_mix(rng, d, -0.2, 1.2, 0.02, &[]);
            (r, p, t0, t1, 1.0)
        }
        SuiteKind::Cluster4 | SuiteKind::Cluster8 => {
            let delta = if kind == SuiteKind::Cluster4 {
                1e-4
            } else {
                1e-8
            };
            let c = rng.range(0.2, 0.8);
            let n = if d >= 3 && rng.below(2) == 0 { 3 } else { 2 };
            // A 1e-8 cluster is numerically a multiple root: its roots are
            // determined to ~u^(1/n) only (1e-8 for pairs, 1e-5 for triples).
            match_tol = match (kind, n) {
                (SuiteKind::Cluster4, _) => 1e-6,
                (_, 2) => 1e-5,
                _ => 1e-4,
            };
            special = (0..n).map(|i| c + i as f64 * delta).collect();
            let (r, p) = random_mix(rng, d - n, -0.2, 1.2, 0.05, &special);
            (r, p, t0, t1, 1.0)
        }
        SuiteKind::Double | SuiteKind::Triple => {
            let m = if kind == SuiteKind::Double { 2 } else { 3 };
            match_tol = if m == 2 { 1e-6 } else { 1e-4 };
            let c = rng.range(0.1, 0.9);
            special = vec![c; m];
            let (r, p) = random_mix(rng, d - m, -0.2, 1.2, 0.05, &[c]);
            (r, p, t0, t1, 1.0)
        }
        SuiteKind::Wilkinson => {
            // Integer roots: the coefficients are exact in f64 up to n = 16.
            match_tol = 1e-4;
            let r = (1..=d).map(|i| i as f64).collect();
            (r, vec![], 0.5, d as f64 + 0.5, 1.0)
        }
        SuiteKind::Magnitudes => {
            let mut r = Vec::new();
            while r.len() < d {
                let x = 10f64.powf(rng.range(-6.0, 6.0));
                if r.iter().all(|&y: &f64| (x - y).abs() > 0.05 * x.max(y)) {
                    r.push(x);
                }
            }
            (r, vec![], 0.0, 2e6, 1.0)
        }
        SuiteKind::SmallLeading => {
            // One root far outside the interval; scaling by it leaves a
            // leading coefficient of 1e-8..1e-14 relative to the others.
            let big = 10f64.powf(rng.range(8.0, 14.0)) * if rng.below(2) == 0 { 1.0 } else { -1.0 };
            let (mut r, p) = random_mix(rng, d - 1, -0.2, 1.2, 0.02, &[]);
            r.push(big);
            (r, p, t0, t1, -1.0 / big)
        }
        SuiteKind::Ends => {
            special = vec![0.0, 1.0];
            let (r, p) = random_mix(rng, d - 2, 0.05, 0.95, 0.02, &special);
            (r, p, t0, t1, 1.0)
        }
        _ => unreachable!("torus suites are generated by torus_case"),
    };
    real.extend_from_slice(&special);
    let poly = Poly::from_roots_and_pairs(&real, &pairs).scale(scale);
    let mut roots: Vec<f64> = real.into_iter().filter(|&x| x >= t0 && x <= t1).collect();
    roots.sort_by(f64::total_cmp);
    roots.dedup();
    let cond: Vec<f64> = roots.iter().map(|&r| root_condition(&poly, r)).collect();
    let match_tol = cond
        .iter()
        .map(|&k| conditioned_tol(k, match_tol))
        .collect();
    Case {
        poly,
        t0,
        t1,
        roots,
        map: RayConditioning::from_interval(0.0, 1.0),
        match_tol,
        scale_floor: 1e-12 * t0.abs().max(t1.abs()),
        cond,
        optional: vec![],
    }
}

/// Relative condition number of the simple root `r` of `p`:
/// `cond(r) = Σ|c_i||r|^i / (|r| |p'(r)|)`, so that relative coefficient
/// perturbations of size `ε` move `r` by about `ε cond(r) |r|`. Infinite at
/// a multiple root.
pub fn root_condition(p: &Poly, r: f64) -> f64 {
    // Where `|r|^n` leaves the f64 range, the same ratio over a common
    // power of two.
    let (_, bound) = p.eval_with_bound(r);
    if r != 0.0 && (bound.is_nan() || bound >= 1e250) {
        return WideTerms::new(p.coeffs(), r).root_condition();
    }
    let (_, d) = p.eval_with_derivative(r);
    let m: f64 = p
        .coeffs()
        .iter()
        .rev()
        .fold(0.0, |acc, c| acc * r.abs() + c.abs());
    m / (r.abs().max(f64::MIN_POSITIVE) * d.abs())
}

/// `max(base, min(1e-3, 16 u cond))`; `base` where `cond` is infinite.
fn conditioned_tol(cond: f64, base: f64) -> f64 {
    if cond.is_finite() {
        base.max((16.0 * f64::EPSILON * 0.5 * cond).min(1e-3))
    } else {
        base
    }
}

/// Torus (major radius `R`, tube radius `r`, axis z) used by the suites.
pub const TORUS_R: f64 = 1.0;
pub const TORUS_TUBE: f64 = 0.4;

/// Quartic coefficients (constant first) of the torus along `o + t d`,
/// generic so the same code runs in f64 and in double-double.
pub fn torus_quartic<T>(o: [T; 3], d: [T; 3], big_r: T, r: T) -> [T; 5]
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T> + From<f64>,
{
    let two = T::from(2.0);
    let dot = |a: [T; 3], b: [T; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    // |x(t)|^2 + R^2 - r^2 = A t^2 + B t + C; x^2 + y^2 = Ap t^2 + Bp t + Cp.
    let a = dot(d, d);
    let b = two * dot(o, d);
    let c = dot(o, o) + big_r * big_r - r * r;
    let ap = d[0] * d[0] + d[1] * d[1];
    let bp = two * (o[0] * d[0] + o[1] * d[1]);
    let cp = o[0] * o[0] + o[1] * o[1];
    let k = T::from(4.0) * big_r * big_r;
    [
        c * c - k * cp,
        two * b * c - k * bp,
        b * b + two * a * c - k * ap,
        two * a * b,
        a * a,
    ]
}

/// Slab intersection of `o + t d` with the torus's bounding box.
fn box_interval(o: [f64; 3], d: [f64; 3]) -> Option<(f64, f64)> {
    let ext = [TORUS_R + TORUS_TUBE, TORUS_R + TORUS_TUBE, TORUS_TUBE];
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for i in 0..3 {
        // Slightly enlarged box: roots exactly on it must stay inside.
        let e = ext[i] * (1.0 + 1e-6);
        let inv = 1.0 / d[i];
        let (a, b) = ((-e - o[i]) * inv, (e - o[i]) * inv);
        let (a, b) = if a < b { (a, b) } else { (b, a) };
        t0 = t0.max(a);
        t1 = t1.min(b);
    }
    (t0 < t1 && t1.is_finite()).then_some((t0, t1))
}

fn normalize(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

fn random_unit(rng: &mut Rng) -> [f64; 3] {
    loop {
        let v = [
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ];
        let n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        if n2 > 1e-3 && n2 <= 1.0 {
            return normalize(v);
        }
    }
}

fn random_in_box(rng: &mut Rng) -> [f64; 3] {
    let e = TORUS_R + TORUS_TUBE;
    [
        rng.range(-e, e),
        rng.range(-e, e),
        rng.range(-TORUS_TUBE, TORUS_TUBE),
    ]
}

/// A ray for the given torus suite, hitting the bounding box.
fn torus_ray(kind: SuiteKind, rng: &mut Rng) -> ([f64; 3], [f64; 3]) {
    let look_at = |eye: [f64; 3], target: [f64; 3]| {
        normalize([target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]])
    };
    match kind {
        SuiteKind::TorusRandom { .. } => {
            let eye = random_unit(rng).map(|v| v * rng.range(3.0, 5.0));
            (eye, look_at(eye, random_in_box(rng)))
        }
        SuiteKind::TorusFarEye { .. } => {
            let eye = random_unit(rng).map(|v| v * 200.0 * TORUS_R);
            (eye, look_at(eye, random_in_box(rng)))
        }
        SuiteKind::TorusAxis { .. } => {
            if rng.below(2) == 0 {
                // Down the axis through the hole (often no root at all).
                let (x, y) = (rng.range(-0.3, 0.3), rng.range(-0.3, 0.3));
                let eye = [x, y, 5.0];
                (
                    eye,
                    look_at(
                        eye,
                        [x * rng.range(0.0, 1.0), y * rng.range(0.0, 1.0), -5.0],
                    ),
                )
            } else {
                // In the equatorial plane through the hole: four roots.
                let ang = rng.range(0.0, std::f64::consts::TAU);
                let eye = [5.0 * ang.cos(), 5.0 * ang.sin(), rng.range(-0.1, 0.1)];
                let tgt = [rng.range(-0.05, 0.05), rng.range(-0.05, 0.05), 0.0];
                (eye, look_at(eye, tgt))
            }
        }
        SuiteKind::TorusGrazing { .. } => {
            // Tangent at a surface point, moved inside by delta along the
            // normal: two roots ~sqrt(delta) apart.
            let (u, v) = (
                rng.range(0.0, std::f64::consts::TAU),
                rng.range(0.0, std::f64::consts::TAU),
            );
            let n = [v.cos() * u.cos(), v.cos() * u.sin(), v.sin()];
            let ring = TORUS_R + TORUS_TUBE * v.cos();
            let p = [ring * u.cos(), ring * u.sin(), TORUS_TUBE * v.sin()];
            let delta = 10f64.powf(rng.range(-12.0, -3.0));
            let inside = [
                p[0] - delta * n[0],
                p[1] - delta * n[1],
                p[2] - delta * n[2],
            ];
            let w = random_unit(rng);
            let dn = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
            let tan = normalize([w[0] - dn * n[0], w[1] - dn * n[1], w[2] - dn * n[2]]);
            let eye = [
                inside[0] - 3.0 * tan[0],
                inside[1] - 3.0 * tan[1],
                inside[2] - 3.0 * tan[2],
            ];
            (eye, tan)
        }
        _ => unreachable!(),
    }
}

fn torus_case(kind: SuiteKind, rng: &mut Rng) -> Case {
    let shifted = matches!(
        kind,
        SuiteKind::TorusRandom { shifted: true }
            | SuiteKind::TorusGrazing { shifted: true }
            | SuiteKind::TorusAxis { shifted: true }
            | SuiteKind::TorusFarEye { shifted: true }
    );
    loop {
        let (o, d) = torus_ray(kind, rng);
        let Some((te, tx)) = box_interval(o, d) else {
            continue;
        };
        let dd = |v: [f64; 3]| v.map(DoubleDouble::new);
        let cref = torus_quartic(dd(o), dd(d), TORUS_R.into(), TORUS_TUBE.into());
        let (roots, extrema) = reference_roots_and_extrema_dd(&cref, te, tx);
        let (poly, t0, t1, map) = if shifted {
            let map = RayConditioning::from_interval(te, tx);
            let (os, ds) = map.ray(o, d);
            let c = torus_quartic(os, ds, TORUS_R, TORUS_TUBE);
            (Poly::new(&c), 0.0, 1.0, map)
        } else {
            let c = torus_quartic(o, d, TORUS_R, TORUS_TUBE);
            (
                Poly::new(&c),
                te,
                tx,
                RayConditioning::from_interval(0.0, 1.0),
            )
        };
        // Extrema that the f64 polynomial cannot tell from a tangent root
        // (a grazing ray that misses by less than the rounding): reporting
        // them is the documented tangent behaviour, omitting them is fine.
        let optional = extrema
            .into_iter()
            .filter(|&t| poly.touches_zero(map.to_s(t)))
            .filter(|&t| roots.iter().all(|&r| (r - t).abs() > 1e-6 * t.abs()))
            .collect();
        // cond in s, converted: δt/t = t_scale s (δs/s) / t.
        let cond = roots
            .iter()
            .map(|&t| {
                let s = map.to_s(t);
                root_condition(&poly, s) * (map.t_scale * s / t).abs()
            })
            .collect();
        return Case {
            poly,
            t0,
            t1,
            match_tol: vec![1e-6; roots.len()],
            roots,
            map,
            scale_floor: 1e-12 * tx.abs(),
            cond,
            optional,
        };
    }
}

/// Real roots in `[t0, t1]` of the double-double polynomial `c`, by
/// derivative bracketing with pure bisection on the sign of the
/// double-double value: every reported root is a verified sign change,
/// located to ~1e-30 relative. Slow; for references only.
pub fn reference_roots_dd(c: &[DoubleDouble], t0: f64, t1: f64) -> Vec<f64> {
    reference_roots_and_extrema_dd(c, t0, t1).0
}

/// [`reference_roots_dd`] plus the interior critical points of `c` (the
/// roots of its derivative), where tangent roots can sit.
pub fn reference_roots_and_extrema_dd(
    c: &[DoubleDouble],
    t0: f64,
    t1: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = c.len() - 1;
    if n == 0 {
        return (vec![], vec![]);
    }
    let mut extrema = vec![];
    let mut chain: Vec<Vec<DoubleDouble>> = vec![c.to_vec()];
    for k in 1..n {
        let prev = &chain[k - 1];
        let d: Vec<DoubleDouble> = (1..prev.len())
            .map(|i| DoubleDouble::new(i as f64) * prev[i])
            .collect();
        chain.push(d);
    }
    let (a, b) = (DoubleDouble::new(t0), DoubleDouble::new(t1));
    let mut crit: Vec<DoubleDouble> = vec![];
    for q in chain.iter().rev() {
        let mut pts = vec![a];
        pts.extend(
            crit.iter()
                .copied()
                .filter(|&x| x.to_f64() > t0 && x.to_f64() < t1),
        );
        pts.push(b);
        let mut next = vec![];
        for w in pts.windows(2) {
            let (mut lo, mut hi) = (w[0], w[1]);
            let flo = DoubleDouble::horner(q, lo);
            let fhi = DoubleDouble::horner(q, hi);
            if flo.hi == 0.0 {
                next.push(lo);
                continue;
            }
            if fhi.hi == 0.0 || flo.is_sign_negative() == fhi.is_sign_negative() {
                continue;
            }
            for _ in 0..200 {
                let mid = (lo + hi) * DoubleDouble::new(0.5);
                if mid == lo || mid == hi || (hi - lo).to_f64() <= 1e-31 * mid.to_f64().abs() {
                    break;
                }
                let fm = DoubleDouble::horner(q, mid);
                if fm.hi == 0.0 {
                    lo = mid;
                    hi = mid;
                    break;
                }
                if fm.is_sign_negative() == flo.is_sign_negative() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            next.push((lo + hi) * DoubleDouble::new(0.5));
        }
        if fhi_is_root(q, b) {
            next.push(b);
        }
        if q.len() == c.len() {
            extrema = crit.iter().map(|x| x.to_f64()).collect();
        }
        crit = next;
    }
    let mut v: Vec<f64> = crit.iter().map(|x| x.to_f64()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    (v, extrema)
}

fn fhi_is_root(q: &[DoubleDouble], b: DoubleDouble) -> bool {
    DoubleDouble::horner(q, b).hi == 0.0
}

/// Outcome of scoring one solve against a case.
#[derive(Clone, Debug, Default)]
pub struct Score {
    /// Relative error of each matched reference root.
    pub errors: Vec<f64>,
    /// The condition number of each matched root (parallel to `errors`).
    pub conds: Vec<f64>,
    pub missed: usize,
    pub spurious: usize,
    pub reference: usize,
}

impl Case {
    /// The reference roots relevant in `mode` (just the first for `First`).
    pub fn expected(&self, mode: SolveMode) -> &[f64] {
        match mode {
            SolveMode::All => &self.roots,
            SolveMode::First => &self.roots[..self.roots.len().min(1)],
        }
    }

    fn rel(&self, x: f64, r: f64) -> f64 {
        (x - r).abs() / r.abs().max(self.scale_floor).max(f64::MIN_POSITIVE)
    }

    /// Matches `found` (solver output, unmapped) against the reference: a
    /// reference root is missed if no found root is within `match_tol`, a
    /// found root is spurious if no reference root is. A cluster reported as
    /// one root is therefore not a miss.
    pub fn score(&self, found: &[f64], mode: SolveMode) -> Score {
        let expected = self.expected(mode);
        let mapped: Vec<f64> = found.iter().map(|&s| self.map.to_t(s)).collect();
        let mut sc = Score {
            reference: expected.len(),
            ..Score::default()
        };
        for ((&r, &tol), &cond) in expected.iter().zip(&self.match_tol).zip(&self.cond) {
            let e = mapped
                .iter()
                .map(|&x| self.rel(x, r))
                .fold(f64::INFINITY, f64::min);
            if e <= tol {
                sc.errors.push(e);
                sc.conds.push(cond);
            } else {
                sc.missed += 1;
            }
        }
        // In `First` mode an optional root (a tangent, a root at an end)
        // before the first required one is a correct answer: it is first.
        if mode == SolveMode::First && sc.missed > 0 {
            let before_first = |x: f64| expected.first().is_none_or(|&r| x < r);
            let optional_first = mapped.first().is_some_and(|&x| {
                before_first(x) && self.optional.iter().any(|&r| self.rel(x, r) <= 1e-6)
            });
            if optional_first {
                sc.missed = 0;
            }
        }
        for &x in &mapped {
            // For `First`, any root before the expected one is spurious,
            // and a later one is judged against all reference roots.
            let matched = self
                .roots
                .iter()
                .zip(&self.match_tol)
                .any(|(&r, &tol)| self.rel(x, r) <= tol)
                || self.optional.iter().any(|&r| self.rel(x, r) <= 1e-6);
            if !matched {
                sc.spurious += 1;
            }
        }
        sc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torus_reference_on_axis_ray() {
        // Along the x axis through the centre: |t| = R ± r.
        let o = [-5.0, 0.0, 0.0].map(DoubleDouble::new);
        let d = [1.0, 0.0, 0.0].map(DoubleDouble::new);
        let c = torus_quartic(o, d, TORUS_R.into(), TORUS_TUBE.into());
        let r = reference_roots_dd(&c, 0.0, 10.0);
        let want = [3.6, 4.4, 5.6, 6.4];
        assert_eq!(r.len(), 4);
        for (x, w) in r.iter().zip(want) {
            assert!((x - w).abs() < 1e-14, "{r:?}");
        }
    }

    #[test]
    fn generation_is_deterministic() {
        let a = generate(SuiteKind::Random, 6, 5, 1);
        let b = generate(SuiteKind::Random, 6, 5, 1);
        assert_eq!(a[4].poly, b[4].poly);
        assert!(generate(SuiteKind::TorusGrazing { shifted: true }, 4, 5, 2)
            .iter()
            .all(|c| c.roots.len() >= 2));
    }
}
