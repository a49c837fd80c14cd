//! Sturm-sequence isolation with bisection and regula falsi, the approach
//! of POV-Ray's `polysolve`.
//!
//! The sequence `p, p', -rem(p, p'), ...` is built once, the remainders in
//! double-double (POV-Ray uses plain doubles, whose errors compound along
//! the sequence), each member rounded to f64 and normalised by a power of
//! two for evaluation (signs are all that matter). The number of
//! sign changes `V(a) - V(b)` counts the distinct real roots in `(a, b]`;
//! intervals are bisected until they hold one root, which is then found by
//! the Illinois variant of regula falsi and polished with compensated
//! Newton. The count is exact in exact arithmetic, which also makes this the
//! root counter of the test-suite (see [`count_roots`]).
//!
//! The count is thus that of the distinct real roots of the f64 polynomial
//! itself; a remainder below `1e-28` of its dividend is taken as zero, so
//! the sequence ends at the gcd of `p` and `p'` when `p` has a multiple
//! root (to ~1e-14), and the count stays that of distinct roots.
//!
//! Tangent roots: an isolated interval holding one root but no sign change
//! of `p` contains a multiple root; it is located as the root of `p'` inside
//! (Illinois again) and reported if [`Poly::touches_zero`] holds. A double
//! root that the rounding of the coefficients turned into a complex pair
//! (imaginary part ~1e-8) has count 0 and is *not* reported by `Sturm`;
//! use `Yuksel`/`Auto` where grazing hits matter.
//! The search over the derivative chain (the tangent pass, see
//! [`solve_level`]) is skipped where [`touch_free`] proves that it would
//! add nothing, as on a miss or a clean crossing.
//! Clusters that bisection cannot separate within 60 halvings (or down to a
//! few ulps) are reported once, at the interval midpoint.
//!
//! Cost: a solve allocates nothing and copies no polynomial. Its arrays
//! ([`workspace`]) are sized to the degree once per solve and shared by
//! the levels of the tangent pass; the sequence is built in them in place
//! ([`sequence`]), the only arithmetic-heavy part of the solver, compiled
//! with FMA when the CPU has it. The results are those of the by-value
//! construction (full `Poly`s per member, whole double-double copies per
//! remainder) to the bit, which the tests check against it (`reference`).

#[cfg(test)]
mod reference;
mod sequence;
mod touch_free;
mod workspace;

use super::compensated::polish_root_coeffs;
use super::polynomial::{
    derivative_into, eval_with_bound, horner, normalize_coeffs, touches_zero_plain,
    trim_and_normalize,
};
use super::touch::{push_extremum, resolve_extremum, Extremum};
use super::{Accepted, DoubleDouble, Poly, Roots, SolveMode};
use crate::math::cost;
use crate::math::float::{pow2, round_log2, UNIT_ROUNDOFF};
use workspace::{with_workspace, SequenceStore};

/// Number of distinct real roots of `p` in `(t0, t1]` by Sturm's theorem.
pub fn count_roots(p: &Poly, t0: f64, t1: f64) -> usize {
    if p.degree() == 0 {
        return 0;
    }
    with_workspace(p.degree(), |w| {
        let s = w.sequence.build(p.coeffs());
        s.sign_changes(t0).saturating_sub(s.sign_changes(t1))
    })
}

/// The distinct real roots of `p` in `[t0, t1]` into `out` (as
/// [`Solver::solve_into`](super::Solver::solve_into) calls it, on the
/// conditioned polynomial; the shared end-root test and
/// [`Roots::finalize`] follow there).
pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    with_workspace(p.degree(), |w| {
        let (sequence, scaled) = (&mut w.sequence, &mut *w.scaled);
        solve_level(
            sequence,
            scaled,
            w.chain,
            p.coeffs(),
            t0,
            t1,
            mode,
            true,
            out,
        );
    });
}

/// The roots of `p`: those Sturm's count finds, then the tangent roots.
///
/// Sturm's count is of sign-changing, distinct roots: a double root that
/// rounding lifted off the axis (a complex pair) is neither counted nor
/// bracketed. Such a touch sits where `p'` vanishes and `p` cannot be told
/// from zero, so the critical points (the roots of `p'`, found by this same
/// solver one degree lower: the next level) are tested with the shared
/// criterion ([`Poly::touches_zero`]). Each level takes its derivative's
/// place from `chain` and hands the rest down; the sequence and scaled
/// arrays are free again once a level's count is done, so all levels
/// share them.
///
/// The top level, if it found few roots, first tries to prove that its
/// pass would add nothing ([`touch_free`]) and skips it then. The levels
/// below never try: they run only where that proof failed or was not
/// attempted, their polynomials (derivatives of this one) have as many
/// critical points, and failed attempts at every level cost more than the
/// successes saved (degree 10, `All` mode: a third more instructions).
#[allow(clippy::too_many_arguments)]
fn solve_level(
    sequence: &mut SequenceStore<'_>,
    scaled: &mut [f64],
    chain: &mut [f64],
    p: &[f64],
    t0: f64,
    t1: f64,
    mode: SolveMode,
    try_skip: bool,
    out: &mut Roots,
) {
    solve_counted(sequence, scaled, p, t0, t1, mode, out);
    let n = p.len() - 1;
    let Some(end) = tangent_range_end(n, t0, t1, mode, out) else {
        return;
    };
    if try_skip && out.len() <= touch_free::MAX_ROOTS && touch_free::no_touch_possible(p, t0, end) {
        return;
    }
    let (d, chain) = chain.split_at_mut(n);
    derivative_into(p, d);
    normalize_coeffs(d);
    let mut critical = Roots::new();
    solve_level(
        sequence,
        scaled,
        chain,
        d,
        t0,
        end,
        SolveMode::All,
        false,
        &mut critical,
    );
    add_touches(p, &critical, t0, t1, out);
}

/// Where the critical points of a degree-`n` polynomial need to be
/// searched, `[t0, end]`, given the roots `found` so far: in `First` mode
/// only those before the first root can matter. `None` when there is
/// nothing to search (no critical point below degree 2, an empty or NaN
/// range).
fn tangent_range_end(n: usize, t0: f64, t1: f64, mode: SolveMode, found: &Roots) -> Option<f64> {
    if n < 2 {
        return None;
    }
    let first = found.iter().copied().fold(f64::INFINITY, f64::min);
    let end = if mode == SolveMode::First {
        t1.min(first)
    } else {
        t1
    };
    t0.partial_cmp(&end)
        .is_some_and(|o| o.is_le())
        .then_some(end)
}

/// Adds to `out` each critical point of `p` in `[t0, t1]` where `p`
/// touches zero, unless a root already found is there.
fn add_touches(p: &[f64], critical: &[f64], t0: f64, t1: f64, out: &mut Roots) {
    for &c in critical {
        let known = out.iter().any(|&x| (x - c).abs() <= 1e-9 * (1.0 + c.abs()));
        if !known && c >= t0 && c <= t1 && touches_zero_plain(p, c) {
            push_extremum(p, c, Accepted::new(t0, t1), out);
        }
    }
}

/// The power of two nearest the scale of `[t0, t1]`, by which the variable
/// is divided before counting: the "numerically zero remainder" test is
/// relative to the coefficient sizes, so it needs roots of order one.
fn interval_scale(t0: f64, t1: f64) -> f64 {
    let m = t0.abs().max(t1.abs());
    if m > 0.0 && m.is_finite() {
        pow2(round_log2(m))
    } else {
        1.0
    }
}

fn solve_counted(
    sequence: &mut SequenceStore<'_>,
    scaled: &mut [f64],
    p: &[f64],
    t0: f64,
    t1: f64,
    mode: SolveMode,
    out: &mut Roots,
) {
    // x = k y with k a power of two (exact); solved in y.
    let k = interval_scale(t0, t1);
    if k != 1.0 {
        let q = scale_variable(p, k, scaled);
        let mut r = Roots::new();
        solve_unit(sequence, q, t0 / k, t1 / k, mode, &mut r);
        for &y in r.iter() {
            out.push(polish_root_coeffs(p, y * k));
        }
        return;
    }
    solve_unit(sequence, p, t0, t1, mode, out)
}

/// `p(k y)`, normalised, into `out`: the coefficients
/// `Poly::compose_affine(0, k).normalized()` gives, without its Taylor
/// shift by zero. (That shift leaves finite coefficients unchanged but for
/// turning a `-0` below the leading term into `+0`, done here; with a
/// non-finite coefficient the full composition runs.)
fn scale_variable<'a>(p: &[f64], k: f64, out: &'a mut [f64]) -> &'a [f64] {
    let n = p.len() - 1;
    if !p.iter().all(|c| c.is_finite()) {
        let q = Poly::new(p).compose_affine(0.0, k).normalized();
        let c = q.coeffs();
        out[..c.len()].copy_from_slice(c);
        return &out[..c.len()];
    }
    let k = DoubleDouble::new(k);
    let mut pow = DoubleDouble::ONE;
    for (i, (o, &c)) in out.iter_mut().zip(p).enumerate() {
        let c = if i < n && c == 0.0 { 0.0 } else { c };
        *o = (DoubleDouble::new(c) * pow).to_f64();
        pow = pow * k;
    }
    let len = trim_and_normalize(&mut out[..=n]);
    &out[..len]
}

fn solve_unit(
    sequence: &mut SequenceStore<'_>,
    p: &[f64],
    t0: f64,
    t1: f64,
    mode: SolveMode,
    out: &mut Roots,
) {
    let s = sequence.build(p);
    // The ray's work ([`cost`]): a unit per member built and per
    // evaluation of the whole sequence, added once.
    let evaluations = std::cell::Cell::new(0u64);
    let count = |x| {
        evaluations.set(evaluations.get() + 1);
        s.sign_changes(x)
    };
    let Accepted { lo: a, hi: b } = Accepted::new(t0, t1);
    let (na, nb) = (count(a), count(b));
    isolate(&count, p, s.derivative, a, b, na, nb, 0, mode, out);
    cost::add(s.len() as u64 + evaluations.get());
}

/// Bisects `(a, b]`, holding `na - nb` roots of `p` (derivative `d`) by
/// the sign-change counts `count` of its Sturm sequence at the ends, down
/// to intervals of one root, and finds those ([`single_root`]).
#[allow(clippy::too_many_arguments)]
fn isolate(
    count: &impl Fn(f64) -> usize,
    p: &[f64],
    d: &[f64],
    a: f64,
    b: f64,
    na: usize,
    nb: usize,
    depth: u32,
    mode: SolveMode,
    out: &mut Roots,
) {
    // A non-monotone count (rounding in the sequence) is read as "none".
    let n = na.saturating_sub(nb);
    if n == 0 {
        return;
    }
    let m = 0.5 * (a + b);
    let exhausted = depth >= 60 || b - a <= 4.0 * UNIT_ROUNDOFF * a.abs().max(b.abs());
    if n == 1 {
        match single_root(p, d, a, b) {
            Some(x) => {
                out.push(x);
                return;
            }
            // No usable sign change (an end in the noise, or a tangent not
            // yet located): bisect on; the counts stay reliable. Once the
            // interval cannot shrink, the count alone places the root.
            None if !exhausted => {}
            None => {
                push_if_near_zero(p, a, b, m, out);
                return;
            }
        }
    } else if exhausted {
        push_if_near_zero(p, a, b, m, out);
        return;
    }
    let nm = count(m).clamp(nb, na);
    isolate(count, p, d, a, m, na, nm, depth + 1, mode, out);
    if mode == SolveMode::First && !out.is_empty() {
        return;
    }
    isolate(count, p, d, m, b, nm, nb, depth + 1, mode, out);
}

/// The place of roots that the count puts in `(a, b]` once bisection
/// cannot shrink it: its midpoint `m`, if `p` changes sign across it or an
/// end is in `p`'s rounding noise. Otherwise the count was wrong (the
/// sequence's own rounding: `x^5 + 4x - 0.004` on `[0.001, 1000]` counted a
/// root near 320, where `p` is 3e12) and nothing is pushed.
fn push_if_near_zero(p: &[f64], a: f64, b: f64, m: f64, out: &mut Roots) {
    let ((fa, ea), (fb, eb)) = (eval_with_bound(p, a), eval_with_bound(p, b));
    if fa.abs() <= ea || fb.abs() <= eb || (fa < 0.0) != (fb < 0.0) {
        out.push(m);
    }
}

/// The single root of `p` (derivative `d`) in `(a, b]`: by Illinois if `p`
/// changes sign, else the tangent root at the extremum (root of `p'`) if
/// `p` touches zero there. `None` if neither applies yet (the caller
/// bisects further).
fn single_root(p: &[f64], d: &[f64], a: f64, b: f64) -> Option<f64> {
    let ((fa, ea), (fb, eb)) = (eval_with_bound(p, a), eval_with_bound(p, b));
    if fb == 0.0 {
        return Some(b);
    }
    // An end inside the rounding noise of p (a neighbouring root just
    // outside, or this root right at the end): its sign means nothing, and
    // regula falsi would converge onto the neighbour. Bisect on instead.
    if fa.abs() <= ea || fb.abs() <= eb {
        return None;
    }
    if (fa < 0.0) != (fb < 0.0) {
        return Some(polish_root_coeffs(p, illinois(p, a, b, fa, fb)));
    }
    let (da, db) = (horner(d, a), horner(d, b));
    if da != 0.0 && db != 0.0 && (da < 0.0) != (db < 0.0) {
        let x = illinois(d, a, b, da, db);
        if touches_zero_plain(p, x) {
            if let Extremum::Touch(t) = resolve_extremum(p, x) {
                return Some(t);
            }
        }
    }
    None
}

/// Regula falsi with the Illinois modification (halve the stale end's
/// value), which keeps superlinear convergence on convex pieces, plus a
/// bisection safeguard: when two steps have not halved the bracket (e.g. an
/// end value is tiny because another root sits just outside), bisect.
fn illinois(p: &[f64], a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    let (x, steps) = illinois_steps(p, a, b, fa, fb);
    cost::add(steps);
    x
}

/// [`illinois`] and the steps it took.
fn illinois_steps(p: &[f64], mut a: f64, mut b: f64, mut fa: f64, mut fb: f64) -> (f64, u64) {
    let mut side = 0i8;
    let mut width = b - a;
    // No previous iterate yet: a first step that falls back to the
    // midpoint (the secant point rounded onto an end, as when `|fa|` is
    // tiny against `|fb|`) must not count as converged.
    let mut x = f64::NAN;
    for i in 0..200 {
        let mut xn = (a * fb - b * fa) / (fb - fa);
        if i % 2 == 1 {
            if b - a > 0.5 * width {
                xn = 0.5 * (a + b);
            }
            width = b - a;
        }
        if !(xn > a && xn < b) {
            xn = 0.5 * (a + b);
        }
        if xn == x || b - a <= 2.0 * UNIT_ROUNDOFF * xn.abs() {
            return (xn, i + 1);
        }
        x = xn;
        let fx = horner(p, x);
        if fx == 0.0 {
            return (x, i + 1);
        }
        if (fx < 0.0) == (fb < 0.0) {
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            fa = fx;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    (x, 200)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::suites::{generate, Rng, SuiteKind};
    use crate::poly::MAX_DEGREE;

    fn solve(p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
        let mut r = Roots::new();
        super::solve_into(p, t0, t1, mode, &mut r);
        r
    }

    #[test]
    fn counts_and_solves() {
        let p = Poly::from_roots_and_pairs(&[0.1, 0.4, 0.8, 2.0], &[(0.5, 0.3)]);
        assert_eq!(count_roots(&p, 0.0, 1.0), 3);
        assert_eq!(count_roots(&p, -10.0, 10.0), 4);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 3);
        for (x, e) in r.iter().zip([0.1, 0.4, 0.8]) {
            assert!((x - e).abs() < 1e-14);
        }
        let r = solve(&p, 0.0, 1.0, SolveMode::First);
        assert_eq!(r.len(), 1);
    }

    /// Bit patterns, for comparisons that tell `-0` from `0` and NaNs apart.
    fn bits(r: &[f64]) -> Vec<u64> {
        r.iter().map(|x| x.to_bits()).collect()
    }

    /// `Solver::Sturm` on `(p, t0, t1)` both ways: through the public
    /// entry, and through the same conditioning and epilogue around the
    /// reference solver.
    fn solver_both(p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> (Roots, Roots) {
        let new = super::super::Solver::Sturm.solve(p, t0, t1, mode);
        // Input solved by magnitude bands takes a layer above the solver,
        // shared by all of them; compared there is the raw solver only.
        let mut q = Poly::zero();
        if super::super::prepare(p, t0, t1, &mut q)
            && super::super::magnitude_bands::needs_bands(p.coeffs(), q.degree(), t0, t1)
        {
            return (new, new);
        }
        let mut old = Roots::new();
        let mut q = Poly::zero();
        if super::super::prepare(p, t0, t1, &mut q) {
            reference::solve_into(&q, t0, t1, mode, &mut old);
            super::super::add_end_roots_and_finalize(q.coeffs(), t0, t1, mode, &mut old);
        }
        (new, old)
    }

    /// Compares the in-place solver with the reference on one input, at
    /// every layer: the public `Solver::Sturm`, the raw `solve_into` on the
    /// input as given (before any conditioning; its output unsorted, as
    /// found) and `count_roots`. Returns how many roots were compared.
    fn assert_same(p: &Poly, t0: f64, t1: f64, what: &dyn Fn() -> String) -> usize {
        let mut compared = 0;
        for mode in [SolveMode::All, SolveMode::First] {
            let (new, old) = solver_both(p, t0, t1, mode);
            assert_eq!(
                bits(&new),
                bits(&old),
                "Solver::Sturm {mode:?}: {}: {new:?} vs {old:?}",
                what()
            );
            let (mut raw, mut raw_old) = (Roots::new(), Roots::new());
            solve_into(p, t0, t1, mode, &mut raw);
            reference::solve_into(p, t0, t1, mode, &mut raw_old);
            assert_eq!(
                bits(&raw),
                bits(&raw_old),
                "solve_into {mode:?}: {}: {raw:?} vs {raw_old:?}",
                what()
            );
            compared += new.len() + raw.len();
        }
        assert_eq!(
            count_roots(p, t0, t1),
            reference::count_roots(p, t0, t1),
            "count_roots: {}",
            what()
        );
        compared
    }

    /// Every suite of `bench::suites` (the torus ones at their quartic),
    /// degrees 2 to 16, both modes: the in-place solver returns the
    /// reference's roots to the bit, in the same number and order.
    #[test]
    fn matches_the_reference_on_the_suites() {
        let kinds = SuiteKind::FROM_ROOTS
            .into_iter()
            .chain(SuiteKind::torus(false))
            .chain(SuiteKind::torus(true));
        let mut compared = 0;
        for kind in kinds {
            let degrees = if kind.is_torus() { 4..=4 } else { 2..=16 };
            for degree in degrees {
                let count = if kind.is_torus() { 400 } else { 60 };
                for (i, c) in generate(kind, degree, count, 11).iter().enumerate() {
                    let what = || {
                        format!(
                            "{} degree {degree} case {i}: {:?} on [{}, {}]",
                            kind.name(),
                            c.poly,
                            c.t0,
                            c.t1
                        )
                    };
                    compared += assert_same(&c.poly, c.t0, c.t1, &what);
                }
            }
        }
        assert!(compared > 50_000, "{compared}");
    }

    /// Inputs outside the suites: constants and lines, empty, inverted,
    /// zero-width and non-finite intervals, intervals far from the origin
    /// (the rescaled path), huge, tiny and subnormal coefficients,
    /// multiple roots, signed zeros, non-finite coefficients (the raw
    /// `solve_into` takes them), and random coefficients of random
    /// magnitudes.
    #[test]
    fn matches_the_reference_on_edge_cases() {
        let intervals = [
            (0.0, 1.0),
            (-1.0, 1.0),
            (0.5, 0.5),
            (0.0, 0.0),
            (1.0, 0.0),
            (-3.0, -1e-3),
            (1e-300, 1e-299),
            (1e6, 1e7),
            (-1e12, 1e12),
            (1e200, 1e300),
            (f64::NAN, 1.0),
            (0.0, f64::INFINITY),
            (f64::NEG_INFINITY, f64::INFINITY),
        ];
        let mut polys = vec![
            Poly::zero(),
            Poly::new(&[1.0]),
            Poly::new(&[-0.0]),
            Poly::new(&[-0.5, 1.0]),
            Poly::new(&[0.0, 1.0]),
            Poly::new(&[-0.0, 0.0, 1.0]),
            Poly::new(&[1.0, -0.0, -2.0, 0.0, 1.0]),
            Poly::new(&[0.0, 0.0, 0.0, 1.0]),
            Poly::new(&[1e300, -3e300, 2e300]),
            Poly::new(&[1e-300, -3e-300, 2e-300]),
            Poly::new(&[5e-324, -1e-323, 5e-324]),
            Poly::new(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e-300]),
            Poly::new(&[1e300, 1.0, 1e-300]),
            Poly::new(&[f64::MAX, -f64::MAX, 1.0]),
            Poly::new(&[f64::MIN_POSITIVE, 1.0, -f64::MIN_POSITIVE]),
            Poly::from_roots(&[0.5, 0.5]),
            Poly::from_roots(&[0.5, 0.5, 0.5]),
            Poly::from_roots(&[0.25, 0.25, 0.75, 0.75, 0.75, 0.75]),
            Poly::from_roots(&[0.3; 8]),
            Poly::from_roots(&[0.1, 0.1 + 1e-12, 0.9]),
            Poly::from_roots(&[1e6, 2e6, 3e6]),
            Poly::from_roots(&[-1e-6, 1e-6, 0.0]),
            Poly::from_roots_and_pairs(&[0.5], &[(0.5, 1e-9), (0.2, 1e-8)]),
            Poly::from_roots(&(1..=16).map(f64::from).collect::<Vec<_>>()),
            Poly::from_roots(&[0.5; 16]),
            Poly::new(&[f64::NAN, 1.0, 1.0]),
            Poly::new(&[1.0, f64::INFINITY, -1.0]),
            Poly::new(&[-1.0, 2.0, f64::NEG_INFINITY]),
        ];
        let mut rng = Rng::new(2024);
        for _ in 0..3000 {
            let degree = rng.below(MAX_DEGREE + 1);
            let spread = [0.0, 3.0, 30.0, 300.0][rng.below(4)];
            let c: Vec<f64> = (0..=degree)
                .map(|_| match rng.below(8) {
                    0 => 0.0,
                    1 => -0.0,
                    _ => rng.range(-1.0, 1.0) * 10f64.powf(rng.range(-spread, spread)),
                })
                .collect();
            polys.push(Poly::new(&c));
        }
        let mut compared = 0;
        for (i, p) in polys.iter().enumerate() {
            let random = [
                (rng.range(-2.0, 0.5), rng.range(0.5, 2.0)),
                (0.0, 10f64.powf(rng.range(-8.0, 8.0))),
            ];
            for &(t0, t1) in intervals.iter().chain(&random) {
                compared += assert_same(p, t0, t1, &|| format!("poly {i} {p:?} on [{t0}, {t1}]"));
            }
        }
        assert!(compared > 10_000, "{compared}");
    }

    #[test]
    fn double_root_counted_once_and_found() {
        let p = Poly::from_roots(&[0.25, 0.5, 0.5, 0.75]);
        assert_eq!(count_roots(&p, 0.0, 1.0), 3);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 3, "{r:?}");
        assert!((r[1] - 0.5).abs() < 1e-7);
    }
}
