//! Run time against accuracy for every solver, degree and suite, with the
//! third-party baselines (cargo feature `baselines`, on by default) measured
//! side by side in the same run. Called by `rootray bench roots [--quick]`
//! (which also draws the Pareto plot) and by `benches/roots.rs`.
//!
//! Timing: `std::time::Instant` around repeated passes over a suite's
//! pre-generated cases (results fed to `black_box`), repeated until a pass
//! lasts long enough; then every method of the suite is timed in turn for
//! several rounds and keeps its best ([`time_side_by_side`]); ns per solve
//! is that time over the number of solves.
//! Errors: relative, per matched reference root ([`Case::score`]).

use super::pareto;
use super::suites::{generate, Case, SuiteKind};
use super::table::fmt_e;
use crate::poly::{Roots, SolveMode, Solver};
use std::hint::black_box;
use std::time::Instant;

/// Degrees measured by the benchmark.
pub const DEGREES: [usize; 7] = [2, 3, 4, 6, 8, 10, 16];

/// A root finder under test: ours or a baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    Ours(Solver),
    /// `kurbo::common::solve_{quadratic,cubic,quartic}` (quartic: Alg. 1010).
    #[cfg(feature = "baselines")]
    Kurbo,
    /// `polycool` (Yuksel's method; `Poly<N>` up to degree 9, `PolyDyn` above).
    #[cfg(feature = "baselines")]
    Polycool,
    /// The `roots` crate (analytic to degree 4, its Sturm solver above).
    #[cfg(feature = "baselines")]
    RootsCrate,
}

impl Method {
    pub fn all() -> Vec<Method> {
        #[allow(unused_mut)]
        let mut v: Vec<Method> = Solver::ALL.into_iter().map(Method::Ours).collect();
        #[cfg(feature = "baselines")]
        v.extend([Method::Kurbo, Method::Polycool, Method::RootsCrate]);
        v
    }

    pub fn name(&self) -> String {
        match self {
            Method::Ours(s) => s.name().to_string(),
            #[cfg(feature = "baselines")]
            Method::Kurbo => "kurbo".into(),
            #[cfg(feature = "baselines")]
            Method::Polycool => "polycool".into(),
            #[cfg(feature = "baselines")]
            Method::RootsCrate => "roots-crate".into(),
        }
    }

    #[cfg_attr(not(feature = "baselines"), allow(unused_variables))]
    pub fn supports(&self, degree: usize) -> bool {
        match self {
            Method::Ours(_) => true,
            #[cfg(feature = "baselines")]
            Method::Kurbo => degree <= 4,
            #[cfg(feature = "baselines")]
            _ => degree >= 1,
        }
    }

    /// Solves one case into the caller's reused `out` (cleared first: the
    /// roots in the interval, sorted) and returns their number. Every
    /// method writes into the same reused buffer, as a renderer's hot loop
    /// does, so no method pays for a copy the others do not.
    pub fn solve(&self, c: &Case, mode: SolveMode, out: &mut Roots) -> usize {
        match self {
            Method::Ours(s) => {
                s.solve_into(&c.poly, c.t0, c.t1, mode, out);
                out.len()
            }
            #[cfg(feature = "baselines")]
            _ => baselines::solve(*self, c, mode, out),
        }
    }
}

#[cfg(feature = "baselines")]
mod baselines {
    use super::{Case, Method, Roots, SolveMode};

    /// Keeps the roots inside the case interval, sorted; `First` keeps one.
    fn keep(
        c: &Case,
        mode: SolveMode,
        roots: impl IntoIterator<Item = f64>,
        out: &mut Roots,
    ) -> usize {
        // Straight into `out` and sorted in place by the sorting network
        // our solvers use (branch-free up to four roots): the harness must
        // not charge the baselines more than our own epilogue costs (a copy
        // through a local buffer and `sort_by` would).
        out.clear();
        for r in roots {
            if r >= c.t0 && r <= c.t1 && r.is_finite() {
                out.push(r);
            }
        }
        crate::poly::roots::sort_small(out);
        if mode == SolveMode::First {
            out.truncate(1);
        }
        out.len()
    }

    /// polycool's compile-time-degree `Poly<N>` (no allocation), for the
    /// `N - 1 = deg` at hand.
    fn polycool_fixed(c: &Case, err: f64, mode: SolveMode, out: &mut Roots) -> usize {
        let k = c.poly.coeffs();
        macro_rules! fixed {
            ($n:literal) => {{
                let mut a = [0.0; $n];
                a.copy_from_slice(k);
                let r = polycool::Poly::<$n>::new(a).roots_between(c.t0, c.t1, err);
                keep(c, mode, r, out)
            }};
        }
        match k.len() {
            4 => fixed!(4),
            5 => fixed!(5),
            6 => fixed!(6),
            7 => fixed!(7),
            8 => fixed!(8),
            9 => fixed!(9),
            10 => fixed!(10),
            _ => {
                // Degree 10+ only exists as the heap-allocating `PolyDyn`.
                let r = polycool::PolyDyn::new(k.iter().copied()).roots_between(c.t0, c.t1, err);
                keep(c, mode, r, out)
            }
        }
    }

    pub(super) fn solve(m: Method, c: &Case, mode: SolveMode, out: &mut Roots) -> usize {
        let k = c.poly.coeffs();
        let deg = c.poly.degree();
        match m {
            Method::Kurbo => {
                use kurbo::common::{solve_cubic, solve_quadratic, solve_quartic};
                match deg {
                    1 => keep(c, mode, [-k[0] / k[1]], out),
                    2 => keep(c, mode, solve_quadratic(k[0], k[1], k[2]), out),
                    3 => keep(c, mode, solve_cubic(k[0], k[1], k[2], k[3]), out),
                    4 => keep(c, mode, solve_quartic(k[0], k[1], k[2], k[3], k[4]), out),
                    _ => 0,
                }
            }
            Method::Polycool => {
                // Absolute x tolerance: polycool's API has no relative one.
                let err = 2.0 * f64::EPSILON * c.t0.abs().max(c.t1.abs());
                match deg {
                    1 => keep(c, mode, [-k[0] / k[1]], out),
                    2 => keep(
                        c,
                        mode,
                        polycool::Quadratic::new([k[0], k[1], k[2]]).roots(),
                        out,
                    ),
                    _ => polycool_fixed(c, err, mode, out),
                }
            }
            Method::RootsCrate => {
                use roots::{
                    find_roots_cubic, find_roots_quadratic, find_roots_quartic, find_roots_sturm,
                };
                match deg {
                    1 => keep(c, mode, [-k[0] / k[1]], out),
                    2 => keep(
                        c,
                        mode,
                        find_roots_quadratic(k[2], k[1], k[0])
                            .as_ref()
                            .iter()
                            .copied(),
                        out,
                    ),
                    3 => keep(
                        c,
                        mode,
                        find_roots_cubic(k[3], k[2], k[1], k[0])
                            .as_ref()
                            .iter()
                            .copied(),
                        out,
                    ),
                    4 => keep(
                        c,
                        mode,
                        find_roots_quartic(k[4], k[3], k[2], k[1], k[0])
                            .as_ref()
                            .iter()
                            .copied(),
                        out,
                    ),
                    _ => {
                        // Monic, highest power first, leading 1 omitted.
                        let mut monic = [0.0; 16];
                        for (m, v) in monic.iter_mut().zip(k[..deg].iter().rev()) {
                            *m = v / k[deg];
                        }
                        let r = find_roots_sturm(&monic[..deg], &mut 1e-14f64);
                        keep(c, mode, r.into_iter().filter_map(Result::ok), out)
                    }
                }
            }
            Method::Ours(_) => unreachable!(),
        }
    }
}

/// One measured (method, degree, suite, mode) combination.
#[derive(Clone, Debug)]
pub struct BenchRow {
    pub method: String,
    pub degree: usize,
    pub suite: String,
    pub mode: SolveMode,
    pub ns_per_solve: f64,
    pub median_err: f64,
    pub max_err: f64,
    /// Missed reference roots per million reference roots.
    pub missed_per_million: f64,
    /// Spurious roots per million solves.
    pub spurious_per_million: f64,
    pub cases: usize,
    /// See [`SuiteKind::well_conditioned`].
    pub well_conditioned: bool,
    pub reference_roots: usize,
    /// All matched relative errors (for aggregate percentiles).
    pub errors: Vec<f64>,
    pub missed: usize,
    pub spurious: usize,
}

/// Aggregate of one method over all suites of a degree (All mode).
#[derive(Clone, Debug)]
pub struct ParetoPoint {
    pub method: String,
    pub degree: usize,
    pub mean_ns: f64,
    /// Median and 99th percentile of the relative errors on the
    /// well-conditioned suites.
    pub median_err: f64,
    pub p99_err: f64,
    pub missed_per_million: f64,
    pub spurious_per_million: f64,
    pub pareto: bool,
}

#[derive(Clone, Debug)]
pub struct BenchReport {
    pub quick: bool,
    pub rows: Vec<BenchRow>,
}

fn median(v: &mut [f64]) -> f64 {
    quantile(v, 0.5)
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Errors, missed and spurious roots of one method on one suite:
/// `(errors, missed, spurious, reference roots)`.
pub fn score(m: Method, cases: &[Case], mode: SolveMode) -> (Vec<f64>, usize, usize, usize) {
    let mut roots = Roots::new();
    let mut errors = Vec::new();
    let (mut missed, mut spurious, mut reference) = (0, 0, 0);
    for c in cases {
        m.solve(c, mode, &mut roots);
        let s = c.score(&roots, mode);
        errors.extend(s.errors);
        missed += s.missed;
        spurious += s.spurious;
        reference += s.reference;
    }
    (errors, missed, spurious, reference)
}

/// ns per solve of each method on one suite, measured side by side: the
/// repetition count is calibrated per method so that one pass lasts
/// `min_secs`, then `rounds` rounds time every method in turn and each
/// keeps its best. Interleaving matters on a shared machine: a slow spell
/// then slows one round of every method instead of all rounds of one.
pub fn time_side_by_side(
    methods: &[Method],
    cases: &[Case],
    mode: SolveMode,
    min_secs: f64,
    rounds: usize,
) -> Vec<f64> {
    let mut buf = Roots::new();
    let mut pass = |m: Method, reps: usize| {
        let start = Instant::now();
        let mut acc = 0usize;
        for _ in 0..reps {
            for c in cases {
                acc += m.solve(black_box(c), mode, &mut buf);
            }
        }
        black_box(acc);
        start.elapsed().as_secs_f64()
    };
    let reps: Vec<usize> = methods
        .iter()
        .map(|&m| {
            let mut reps = 1;
            let mut t = pass(m, reps);
            while t < min_secs && reps < 1 << 20 {
                reps =
                    ((reps as f64 * (min_secs / t.max(1e-7)) * 1.2).ceil() as usize).max(reps * 2);
                t = pass(m, reps);
            }
            reps
        })
        .collect();
    let mut best = vec![f64::INFINITY; methods.len()];
    for _ in 0..rounds.max(1) {
        for (i, &m) in methods.iter().enumerate() {
            best[i] = best[i].min(pass(m, reps[i]));
        }
    }
    best.iter()
        .zip(&reps)
        .map(|(t, &r)| t * 1e9 / (r * cases.len()) as f64)
        .collect()
}

/// Runs the whole benchmark. `quick` uses fewer cases and shorter timing
/// (a few seconds in release); the full run takes about a minute.
pub fn run_roots_bench(quick: bool) -> BenchReport {
    let (count, min_secs, rounds) = if quick {
        (60, 0.002, 2)
    } else {
        (400, 0.01, 5)
    };
    let mut rows = Vec::new();
    let mut plan: Vec<(SuiteKind, usize)> = Vec::new();
    for &d in &DEGREES {
        for k in SuiteKind::FROM_ROOTS.into_iter().chain(SuiteKind::EXTREMES) {
            if d >= k.min_degree() {
                plan.push((k, d));
            }
        }
    }
    for shifted in [false, true] {
        for k in SuiteKind::torus(shifted) {
            plan.push((k, 4));
        }
    }
    for (seed, &(kind, d)) in plan.iter().enumerate() {
        let cases = generate(kind, d, count, 1000 + seed as u64);
        let modes: &[SolveMode] = if kind == SuiteKind::Random || kind.is_torus() {
            &[SolveMode::All, SolveMode::First]
        } else {
            &[SolveMode::All]
        };
        for &mode in modes {
            let methods: Vec<Method> = Method::all()
                .into_iter()
                .filter(|m| m.supports(d))
                .collect();
            let times = time_side_by_side(&methods, &cases, mode, min_secs, rounds);
            for (&m, ns) in methods.iter().zip(times) {
                let (mut errors, missed, spurious, reference) = score(m, &cases, mode);
                let max_err = errors.iter().fold(0.0f64, |a, &b| a.max(b));
                let median_err = median(&mut errors);
                rows.push(BenchRow {
                    method: m.name(),
                    degree: d,
                    suite: kind.name(),
                    mode,
                    ns_per_solve: ns,
                    median_err,
                    max_err,
                    missed_per_million: 1e6 * missed as f64 / reference.max(1) as f64,
                    spurious_per_million: 1e6 * spurious as f64 / cases.len() as f64,
                    cases: cases.len(),
                    well_conditioned: kind.well_conditioned(),
                    reference_roots: reference,
                    errors,
                    missed,
                    spurious,
                });
            }
        }
    }
    BenchReport { quick, rows }
}

impl BenchReport {
    /// Rows for one method/degree/suite/mode, if measured.
    pub fn row(
        &self,
        method: &str,
        degree: usize,
        suite: &str,
        mode: SolveMode,
    ) -> Option<&BenchRow> {
        self.rows.iter().find(|r| {
            r.method == method && r.degree == degree && r.suite == suite && r.mode == mode
        })
    }

    /// Per degree and method, aggregated over all suites in `All` mode
    /// (torus suites included at degree 4): mean time over the suites,
    /// error percentiles over the well-conditioned suites, missed and
    /// spurious rates over all. The Pareto front of time against p99 error
    /// and missed rate is marked: a point is dominated if another is no
    /// slower, no less accurate and misses no more roots.
    pub fn pareto(&self) -> Vec<ParetoPoint> {
        let mut pts = Vec::new();
        for &d in &DEGREES {
            let mut methods: Vec<String> = Vec::new();
            for r in self
                .rows
                .iter()
                .filter(|r| r.degree == d && r.mode == SolveMode::All)
            {
                if !methods.contains(&r.method) {
                    methods.push(r.method.clone());
                }
            }
            let start = pts.len();
            for m in methods {
                let rs: Vec<&BenchRow> = self
                    .rows
                    .iter()
                    .filter(|r| r.degree == d && r.mode == SolveMode::All && r.method == m)
                    .collect();
                let mean_ns = rs.iter().map(|r| r.ns_per_solve).sum::<f64>() / rs.len() as f64;
                let mut errs: Vec<f64> = rs
                    .iter()
                    .filter(|r| r.well_conditioned)
                    .flat_map(|r| r.errors.iter().copied())
                    .collect();
                let refs: usize = rs.iter().map(|r| r.reference_roots).sum();
                let solves: usize = rs.iter().map(|r| r.cases).sum();
                pts.push(ParetoPoint {
                    method: m,
                    degree: d,
                    mean_ns,
                    median_err: median(&mut errs),
                    p99_err: quantile(&mut errs, 0.99),
                    missed_per_million: 1e6 * rs.iter().map(|r| r.missed).sum::<usize>() as f64
                        / refs.max(1) as f64,
                    spurious_per_million: 1e6 * rs.iter().map(|r| r.spurious).sum::<usize>() as f64
                        / solves.max(1) as f64,
                    pareto: true,
                });
            }
            let objectives: Vec<Vec<f64>> = pts[start..]
                .iter()
                .map(|p| vec![p.mean_ns, p.p99_err, p.missed_per_million])
                .collect();
            for (p, on) in pts[start..].iter_mut().zip(pareto::front(&objectives)) {
                p.pareto = on;
            }
        }
        pts
    }

    /// The Pareto table (markdown), one block per degree, fastest first.
    pub fn pareto_markdown(&self) -> String {
        let mut s = String::from(
            "| degree | method | mean ns/solve | median rel. err | p99 rel. err | missed /M roots | spurious /M solves | Pareto |\n\
             | ---: | --- | ---: | ---: | ---: | ---: | ---: | :---: |\n",
        );
        let mut pts = self.pareto();
        pts.sort_by(|a, b| {
            a.degree
                .cmp(&b.degree)
                .then(a.mean_ns.total_cmp(&b.mean_ns))
        });
        for p in pts {
            s += &format!(
                "| {} | {} | {:.0} | {} | {} | {:.0} | {:.0} | {} |\n",
                p.degree,
                p.method,
                p.mean_ns,
                fmt_e(p.median_err),
                fmt_e(p.p99_err),
                p.missed_per_million,
                p.spurious_per_million,
                if p.pareto { "★" } else { "" }
            );
        }
        s
    }

    /// `Auto` against each baseline per degree (markdown): mean ns per
    /// solve, then missed roots per million and p99 error on the
    /// well-conditioned suites, from [`BenchReport::pareto`].
    pub fn comparison_markdown(&self) -> String {
        let pts = self.pareto();
        let methods: Vec<String> = Method::all()
            .iter()
            .map(Method::name)
            .filter(|m| *m == "auto" || !Solver::ALL.iter().any(|s| s.name() == m))
            .collect();
        let mut s = String::from("| degree |");
        for m in &methods {
            s += &format!(" {m} ns | {m} missed/M | {m} p99 err |");
        }
        s += "\n| ---: |";
        s += &" ---: | ---: | ---: |".repeat(methods.len());
        s += "\n";
        for &d in &DEGREES {
            s += &format!("| {d} |");
            for m in &methods {
                match pts.iter().find(|p| p.degree == d && &p.method == m) {
                    Some(p) => {
                        s += &format!(
                            " {:.0} | {:.0} | {} |",
                            p.mean_ns,
                            p.missed_per_million,
                            fmt_e(p.p99_err)
                        )
                    }
                    None => s += " – | – | – |",
                }
            }
            s += "\n";
        }
        s
    }

    /// Every measured row (markdown).
    pub fn table_markdown(&self) -> String {
        let mut s = String::from(
            "| degree | suite | mode | method | ns/solve | median err | max err | missed /M | spurious /M |\n\
             | ---: | --- | --- | --- | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for r in &self.rows {
            s += &format!(
                "| {} | {} | {} | {} | {:.0} | {} | {} | {:.0} | {:.0} |\n",
                r.degree,
                r.suite,
                if r.mode == SolveMode::All {
                    "all"
                } else {
                    "first"
                },
                r.method,
                r.ns_per_solve,
                fmt_e(r.median_err),
                fmt_e(r.max_err),
                r.missed_per_million,
                r.spurious_per_million
            );
        }
        s
    }
}
