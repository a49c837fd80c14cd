//! The suites of root finding at the extremes: root magnitudes over 1e±150,
//! degree drops, roots at or near the interval ends, near-double real and
//! complex pairs on both sides of the tangent rule's line, huge intervals.
//!
//! The reference is the exact real roots of the *f64* polynomial a solver
//! is given, not the roots it was built from:
//!
//! * Where every root is well separated (magnitudes, degree drops, ends)
//!   the construction roots are within `u cond(r)` of the exact ones (one
//!   rounding per coefficient), inside the match tolerance
//!   `max(1e-12, 16 u cond)`; no complex pair is near the axis, so the
//!   f64 polynomial has no other real root.
//! * Where roots are nearly double, rounding decides: the reference roots
//!   and extrema come from bisection on the sign of the double-double value
//!   of the f64 coefficients ([`reference_roots_and_extrema_dd`]), whose
//!   error (`~1e-31` of `Σ|c_i||x|^i`) is far below the values that decide
//!   (the targets sit at `0.25 u` and beyond `8 u` of that sum).
//!
//! An extremum without a root where the exact `|p|` is within twice the
//! rule's line (`2 u Σ|c_i||x|^i`, [`crate::poly`]'s tangent rule) may be
//! reported (`optional`); beyond, a report is spurious. A root within its
//! tolerance or the solvers' end slack of an interval end, on either side,
//! is optional too: its side is not decided by the f64 coefficients.

use super::suites::{reference_roots_and_extrema_dd, root_condition, Case, Rng};
use crate::poly::wide_range::WideTerms;
use crate::poly::{DoubleDouble, Poly, RayConditioning};

/// The extreme families.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Extreme {
    /// Roots `±10^e`, `e` in `[-150, 150]` a decade apart at least, on
    /// `[-1e151, 1e151]` (or `[0, 1e151]`).
    Magnitudes150,
    /// A polynomial with its leading coefficient `1e-80` or exactly 0 (a
    /// trailing zero coefficient), on `[0, 1]` or `[-1e81, 1e81]` (where the
    /// root near `-1e80` the tiny term makes is inside).
    DegreeDrop,
    /// Roots at the interval ends or `1e-15 .. 1e-9` (relative) inside or
    /// outside them, intervals `[10^-3.., 10^3..]`.
    NearEnds,
    /// A pair `c ± δ` or `c ± iδ` whose extremum is `0.25 .. 1e4` units of
    /// `u Σ|c_i||c|^i` from zero, among other roots: near-double roots and
    /// grazing rays on both sides of the tangent line.
    NearDouble,
}

impl Extreme {
    pub const ALL: [Extreme; 4] = [
        Extreme::Magnitudes150,
        Extreme::DegreeDrop,
        Extreme::NearEnds,
        Extreme::NearDouble,
    ];

    pub fn name(&self) -> &'static str {
        match self {
            Extreme::Magnitudes150 => "magnitudes-1e150",
            Extreme::DegreeDrop => "degree-drop",
            Extreme::NearEnds => "near-ends",
            Extreme::NearDouble => "near-double",
        }
    }

    pub fn min_degree(&self) -> usize {
        match self {
            Extreme::Magnitudes150 | Extreme::DegreeDrop => 2,
            Extreme::NearEnds => 2,
            Extreme::NearDouble => 3,
        }
    }

    /// One case of degree `d` (clamped to what the family supports).
    pub fn case(&self, d: usize, rng: &mut Rng) -> Case {
        let d = d.max(self.min_degree());
        match self {
            Extreme::Magnitudes150 => magnitudes(d.min(8), rng),
            Extreme::DegreeDrop => degree_drop(d, rng),
            Extreme::NearEnds => near_ends(d, rng),
            Extreme::NearDouble => near_double(d, rng),
        }
    }
}

/// Match tolerance floor of the families (relative).
const BASE_TOL: f64 = 1e-12;

/// `max(BASE_TOL, min(1e-3, 16 u cond))`.
fn tolerance(cond: f64) -> f64 {
    let u = f64::EPSILON / 2.0;
    if cond.is_finite() {
        BASE_TOL.max((16.0 * u * cond).min(1e-3))
    } else {
        BASE_TOL
    }
}

/// A case from reference `roots` (any order, any place): those well inside
/// `[t0, t1]` are required, those within their tolerance or the end slack
/// of an end optional, the rest dropped; plus the optional `touches`.
fn case_from(poly: Poly, t0: f64, t1: f64, roots: &[f64], touches: Vec<f64>) -> Case {
    let slack = 8.0 * (f64::EPSILON / 2.0) * t0.abs().max(t1.abs());
    let mut required = Vec::new();
    let mut optional = touches;
    for &r in roots {
        let tol = tolerance(root_condition(&poly, r)) * r.abs() + slack;
        let near_end = (r - t0).abs() <= tol || (r - t1).abs() <= tol;
        if near_end {
            optional.push(r.clamp(t0, t1));
        } else if r > t0 && r < t1 {
            required.push(r);
        }
    }
    required.sort_by(f64::total_cmp);
    required.dedup();
    let cond: Vec<f64> = required.iter().map(|&r| root_condition(&poly, r)).collect();
    Case {
        poly,
        t0,
        t1,
        match_tol: cond.iter().map(|&k| tolerance(k)).collect(),
        roots: required,
        map: RayConditioning::from_interval(0.0, 1.0),
        scale_floor: f64::MIN_POSITIVE,
        cond,
        optional,
    }
}

/// Distinct decades in `[-150, 150]`, random signs; rejected and drawn
/// again while a coefficient of the monic product leaves the normal range.
fn magnitudes(d: usize, rng: &mut Rng) -> Case {
    loop {
        let mut exps: Vec<i32> = Vec::new();
        while exps.len() < d {
            let e = rng.range(-150.0, 150.0).round() as i32;
            if exps.iter().all(|&f| (f - e).abs() >= 1) {
                exps.push(e);
            }
        }
        let positive_only = rng.below(2) == 0;
        let roots: Vec<f64> = exps
            .iter()
            .map(|&e| {
                let sign = if positive_only || rng.below(2) == 0 {
                    1.0
                } else {
                    -1.0
                };
                sign * 10f64.powi(e)
            })
            .collect();
        let poly = Poly::from_roots(&roots);
        let normal = poly
            .coeffs()
            .iter()
            .all(|c| c.is_finite() && c.abs() >= f64::MIN_POSITIVE);
        // The double-double product loses digits where its low parts
        // underflow (coefficients near 1e-230 came out 1e-6 off): the
        // construction roots are a reference only where each is a root of
        // the f64 polynomial to a few units of backward error.
        let exact = roots.iter().all(|&r| {
            let w = WideTerms::new(poly.coeffs(), r);
            let (v, bound) = w.eval_with_bound();
            v.abs() <= 4.0 * (f64::EPSILON / 2.0) * w.magnitude_sum() + bound
        });
        if !normal || !exact {
            continue;
        }
        let t0 = if positive_only { 0.0 } else { -1e151 };
        return case_from(poly, t0, 1e151, &roots, vec![]);
    }
}

/// `d - 1` well-separated roots in `[0.05, 0.95]` (some pairs instead),
/// then `x^d` with coefficient `1e-80` or `0`.
fn degree_drop(d: usize, rng: &mut Rng) -> Case {
    let n_pairs = rng.below((d - 1) / 2 + 1);
    let n_real = d - 1 - 2 * n_pairs;
    let mut real: Vec<f64> = Vec::new();
    while real.len() < n_real {
        let x = rng.range(0.05, 0.95);
        if real.iter().all(|&y| (x - y).abs() >= 0.03) {
            real.push(x);
        }
    }
    let pairs: Vec<(f64, f64)> = (0..n_pairs)
        .map(|_| (rng.range(0.0, 1.0), rng.range(0.1, 0.8)))
        .collect();
    let q = Poly::from_roots_and_pairs(&real, &pairs);
    let eps = if rng.below(3) == 0 { 0.0 } else { 1e-80 };
    let mut c = q.coeffs().to_vec();
    c.push(eps);
    let poly = Poly::new(&c);
    let (t0, t1) = if rng.below(2) == 0 {
        (0.0, 1.0)
    } else {
        (-1e81, 1e81)
    };
    let mut roots = real;
    if eps != 0.0 {
        // The sum of all roots is -c_{d-1} / eps; the others are O(1).
        roots.push(-q.leading() / eps);
    }
    case_from(poly, t0, t1, &roots, vec![])
}

/// Roots at or near both ends of `[a, b]`, `a = 10^(-3..0)`,
/// `b = a 10^(1..6)`, and `d - 2` inside.
fn near_ends(d: usize, rng: &mut Rng) -> Case {
    const OFFSETS: [f64; 7] = [0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9];
    let a = 10f64.powf(rng.range(-3.0, 0.0));
    let b = a * 10f64.powf(rng.range(1.0, 6.0));
    let mut roots = vec![
        a * (1.0 + OFFSETS[rng.below(OFFSETS.len())]),
        b * (1.0 + OFFSETS[rng.below(OFFSETS.len())]),
    ];
    // Log-uniform inside, spaced by half the room each would have on an
    // even grid (so that `d - 2` always fit).
    let gap = 0.4 * (b / a).ln() / d as f64;
    while roots.len() < d {
        let x = a * (b / a).powf(rng.range(0.1, 0.9));
        if roots.iter().all(|&y| (x / y).ln().abs() >= gap) {
            roots.push(x);
        }
    }
    let poly = Poly::from_roots(&roots);
    case_from(poly, a, b, &roots, vec![])
}

/// Distances of the pair's extremum from zero, in units of
/// `u Σ|c_i||c|^i`: inside the rule's line (0.25) and beyond twice it.
const PAIR_LEVELS: [f64; 5] = [0.25, 8.0, 16.0, 64.0, 1e4];

/// A pair at `c` in `[0.2, 0.8]`, real or complex, its extremum a level of
/// [`PAIR_LEVELS`] from zero, times `d - 2` other roots or pairs away from
/// `c`; on `[0, 1]`, or on `[0, 8]` with everything scaled by 8 (the
/// grazing ray at `t = 4` of a degree-10 surface).
fn near_double(d: usize, rng: &mut Rng) -> Case {
    let scale = if rng.below(2) == 0 { 1.0 } else { 8.0 };
    let c = rng.range(0.2, 0.8) * scale;
    let n_pairs = rng.below((d - 2) / 2 + 1);
    let n_real = d - 2 - 2 * n_pairs;
    let mut real: Vec<f64> = Vec::new();
    while real.len() < n_real {
        let x = rng.range(-0.2, 1.2) * scale;
        if real
            .iter()
            .chain([&c])
            .all(|&y| (x - y).abs() >= 0.05 * scale)
        {
            real.push(x);
        }
    }
    let pairs: Vec<(f64, f64)> = (0..n_pairs)
        .map(|_| (rng.range(-0.2, 1.2) * scale, rng.range(0.1, 0.8) * scale))
        .collect();
    // The rest r(x), and Σ|c_i||c|^i of (x - c)^2 r(x): δ^2 |r(c)| is the
    // extremum's distance from zero.
    let rest = Poly::from_roots_and_pairs(&real, &pairs);
    let double = Poly::from_roots_and_pairs(&[real.clone(), vec![c, c]].concat(), &pairs);
    let sigma = double
        .coeffs()
        .iter()
        .rev()
        .fold(0.0, |m, v| m * c.abs() + v.abs());
    let level = PAIR_LEVELS[rng.below(PAIR_LEVELS.len())];
    let delta = (level * (f64::EPSILON / 2.0) * sigma / rest.eval(c).abs()).sqrt();
    let poly = if rng.below(2) == 0 {
        Poly::from_roots_and_pairs(&[real, vec![c - delta, c + delta]].concat(), &pairs)
    } else {
        Poly::from_roots_and_pairs(&real, &[pairs, vec![(c, delta)]].concat())
    };
    let (t0, t1) = (0.0, scale);
    let dd: Vec<DoubleDouble> = poly
        .coeffs()
        .iter()
        .map(|&v| DoubleDouble::new(v))
        .collect();
    let (roots, extrema) = reference_roots_and_extrema_dd(&dd, t0, t1);
    let touches = extrema
        .into_iter()
        .filter(|&x| {
            let v = DoubleDouble::horner(&dd, DoubleDouble::new(x)).to_f64();
            let m = poly
                .coeffs()
                .iter()
                .rev()
                .fold(0.0, |m, v| m * x.abs() + v.abs());
            v.abs() <= 4.0 * (f64::EPSILON / 2.0) * m
        })
        .collect();
    case_from(poly, t0, t1, &roots, touches)
}

/// `count` cases of `kind` at degree `d`, deterministic in `seed`.
pub fn generate_extreme(kind: Extreme, d: usize, count: usize, seed: u64) -> Vec<Case> {
    let mut rng = Rng::new(seed ^ ((d as u64) << 32) ^ 0x5eed_0e47);
    (0..count).map(|_| kind.case(d, &mut rng)).collect()
}
