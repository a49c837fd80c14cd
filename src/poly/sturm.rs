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
//! Clusters that bisection cannot separate within 60 halvings (or down to a
//! few ulps) are reported once, at the interval midpoint.

use super::compensated::polish_root;
use super::{Accepted, DoubleDouble, Poly, Roots, SolveMode, MAX_DEGREE};
use crate::math::float::UNIT_ROUNDOFF;

/// Remainders smaller than this, relative to the dividend, are zero: well
/// above the double-double noise, far below anything the f64 input can
/// produce except an exact (or exact-to-~1e-14) multiple root. (It was
/// 1e-24: roots spread over 12 decades — the `magnitudes` suite, roots
/// 1e-6..1e6 on `[0, 2e6]` — have genuine remainders that small, and
/// ending the sequence there lost the close small roots: 4382 missed per
/// million at degree 16, 127 with 1e-28, the rest in `ends`.)
const REMAINDER_ZERO: f64 = 1e-28;

/// A Sturm sequence of a polynomial.
pub struct SturmSequence {
    seq: [Poly; MAX_DEGREE + 1],
    len: usize,
}

/// A sequence member in double-double, constant term first, with degree.
#[derive(Clone, Copy)]
struct DdPoly {
    c: [DoubleDouble; MAX_DEGREE + 1],
    deg: usize,
}

impl DdPoly {
    fn from_poly(p: &Poly) -> Self {
        let mut c = [DoubleDouble::ZERO; MAX_DEGREE + 1];
        for (d, &v) in c.iter_mut().zip(p.coeffs()) {
            *d = DoubleDouble::new(v);
        }
        DdPoly { c, deg: p.degree() }
    }

    fn to_poly(self) -> Poly {
        Poly::from_dd(&self.c[..=self.deg]).normalized()
    }
}

impl SturmSequence {
    pub fn new(p: &Poly) -> Self {
        let mut seq = [Poly::zero(); MAX_DEGREE + 1];
        seq[0] = p.normalized();
        let mut len = 1;
        let d = p.derivative();
        if d.is_zero() {
            return SturmSequence { seq, len };
        }
        seq[1] = d.normalized();
        len = 2;
        // The remainders are formed in double-double: in f64 their errors
        // compound along the sequence (each remainder is a difference of
        // large terms), which merges close roots and loses simple ones.
        let (mut prev, mut cur) = (DdPoly::from_poly(&seq[0]), DdPoly::from_poly(&seq[1]));
        while cur.deg > 0 {
            let Some(r) = neg_remainder(&prev, &cur) else {
                break;
            };
            seq[len] = r.to_poly();
            len += 1;
            (prev, cur) = (cur, r);
        }
        SturmSequence { seq, len }
    }

    /// Sign changes of the sequence at `x` (zeros skipped).
    pub fn sign_changes(&self, x: f64) -> usize {
        let mut changes = 0;
        let mut last = 0.0f64;
        for s in &self.seq[..self.len] {
            let v = s.eval(x);
            if v != 0.0 {
                if last != 0.0 && (v < 0.0) != (last < 0.0) {
                    changes += 1;
                }
                last = v;
            }
        }
        changes
    }
}

/// `-(a mod b)`, or `None` when it is zero to within `REMAINDER_ZERO` of
/// the dividend's scale (the sequence then ends at the numerical gcd). The result is rescaled by a power of two (exact) so its
/// largest coefficient is about one.
fn neg_remainder(a: &DdPoly, b: &DdPoly) -> Option<DdPoly> {
    let (n, m) = (a.deg, b.deg);
    let mut r = a.c;
    let lead = b.c[m];
    // Relative to the dividend (members are normalised to max |c| ~ 1):
    // the double-double arithmetic itself is far more accurate than this.
    let size = a.c[..=n].iter().fold(0.0f64, |s, c| s.max(c.hi.abs()));
    for k in (m..=n).rev() {
        let q = r[k] / lead;
        for j in 0..=m {
            r[k - m + j] = r[k - m + j] - q * b.c[j];
        }
        r[k] = DoubleDouble::ZERO;
    }
    let mut out = DdPoly {
        c: [DoubleDouble::ZERO; MAX_DEGREE + 1],
        deg: m.saturating_sub(1),
    };
    for (o, v) in out.c[..m].iter_mut().zip(&r[..m]) {
        *o = -*v;
    }
    let rmax = out.c[..m].iter().fold(0.0f64, |s, c| s.max(c.hi.abs()));
    if rmax <= REMAINDER_ZERO * size {
        return None;
    }
    // Leading coefficients at that noise level are not part of the
    // remainder; left in, they would act as spurious huge roots.
    while out.deg > 0 && out.c[out.deg].hi.abs() <= REMAINDER_ZERO * size {
        out.c[out.deg] = DoubleDouble::ZERO;
        out.deg -= 1;
    }
    let e = rmax.log2().floor() as i32;
    let k = DoubleDouble::new(2f64.powi(-e));
    for v in &mut out.c[..=out.deg] {
        *v = *v * k;
    }
    Some(out)
}

/// Number of distinct real roots of `p` in `(t0, t1]` by Sturm's theorem.
pub fn count_roots(p: &Poly, t0: f64, t1: f64) -> usize {
    if p.degree() == 0 {
        return 0;
    }
    let s = SturmSequence::new(p);
    s.sign_changes(t0).saturating_sub(s.sign_changes(t1))
}

pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    solve_counted(p, t0, t1, mode, out);
    add_tangent_roots(p, t0, t1, mode, out);
}

/// Sturm's count is of sign-changing, distinct roots: a double root that
/// rounding lifted off the axis (a complex pair) is neither counted nor
/// bracketed. Such a touch sits where `p'` vanishes and `p` cannot be told
/// from zero, so the critical points (the roots of `p'`, found by this same
/// solver one degree lower) are tested with the shared criterion
/// ([`Poly::touches_zero`]); in `First` mode only those before the first
/// root found can matter.
fn add_tangent_roots(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    if p.degree() < 2 {
        return;
    }
    let first = out.iter().copied().fold(f64::INFINITY, f64::min);
    let end = if mode == SolveMode::First {
        t1.min(first)
    } else {
        t1
    };
    // (NaN-safe: an empty or NaN range has nothing to test.)
    if t0.partial_cmp(&end).is_none_or(|o| o.is_gt()) {
        return;
    }
    let mut critical = Roots::new();
    solve_into(
        &p.derivative().normalized(),
        t0,
        end,
        SolveMode::All,
        &mut critical,
    );
    for &c in critical.iter() {
        let known = out.iter().any(|&x| (x - c).abs() <= 1e-9 * (1.0 + c.abs()));
        if !known && c >= t0 && c <= t1 && p.touches_zero(c) {
            out.push(c);
        }
    }
}

fn solve_counted(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    // The "numerically zero remainder" test is relative to the coefficient
    // sizes, so it needs roots of order one: substitute x = k y with k the
    // power of two nearest the interval's scale (exact), solve in y.
    let m = t0.abs().max(t1.abs());
    let k = if m > 0.0 && m.is_finite() {
        2f64.powi(m.log2().round() as i32)
    } else {
        1.0
    };
    if k != 1.0 {
        let q = p.compose_affine(0.0, k).normalized();
        let mut r = Roots::new();
        solve_unit(&q, t0 / k, t1 / k, mode, &mut r);
        for &y in r.iter() {
            out.push(polish_root(p, y * k));
        }
        return;
    }
    solve_unit(p, t0, t1, mode, out)
}

fn solve_unit(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    let s = SturmSequence::new(p);
    let Accepted { lo: a, hi: b } = Accepted::new(t0, t1);
    isolate(
        &s,
        p,
        a,
        b,
        s.sign_changes(a),
        s.sign_changes(b),
        0,
        mode,
        out,
    );
}

#[allow(clippy::too_many_arguments)]
fn isolate(
    s: &SturmSequence,
    p: &Poly,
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
        match single_root(p, a, b) {
            Some(x) => {
                out.push(x);
                return;
            }
            // No usable sign change (an end in the noise, or a tangent not
            // yet located): bisect on; the counts stay reliable. Once the
            // interval cannot shrink, the count alone places the root.
            None if !exhausted => {}
            None => {
                out.push(m);
                return;
            }
        }
    } else if exhausted {
        out.push(m);
        return;
    }
    let nm = s.sign_changes(m).clamp(nb, na);
    isolate(s, p, a, m, na, nm, depth + 1, mode, out);
    if mode == SolveMode::First && !out.is_empty() {
        return;
    }
    isolate(s, p, m, b, nm, nb, depth + 1, mode, out);
}

/// The single root of `p` in `(a, b]`: by Illinois if `p` changes sign,
/// else the tangent root at the extremum (root of `p'`) if `p` touches zero
/// there. `None` if neither applies yet (the caller bisects further).
fn single_root(p: &Poly, a: f64, b: f64) -> Option<f64> {
    let ((fa, ea), (fb, eb)) = (p.eval_with_bound(a), p.eval_with_bound(b));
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
        return Some(polish_root(p, illinois(p, a, b, fa, fb)));
    }
    let d = p.derivative();
    let (da, db) = (d.eval(a), d.eval(b));
    if da != 0.0 && db != 0.0 && (da < 0.0) != (db < 0.0) {
        let x = illinois(&d, a, b, da, db);
        if p.touches_zero(x) {
            return Some(x);
        }
    }
    None
}

/// Regula falsi with the Illinois modification (halve the stale end's
/// value), which keeps superlinear convergence on convex pieces, plus a
/// bisection safeguard: when two steps have not halved the bracket (e.g. an
/// end value is tiny because another root sits just outside), bisect.
fn illinois(p: &Poly, mut a: f64, mut b: f64, mut fa: f64, mut fb: f64) -> f64 {
    let mut side = 0i8;
    let mut width = b - a;
    let mut x = 0.5 * (a + b);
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
            return xn;
        }
        x = xn;
        let fx = p.eval(x);
        if fx == 0.0 {
            return x;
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
    x
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn double_root_counted_once_and_found() {
        let p = Poly::from_roots(&[0.25, 0.5, 0.5, 0.75]);
        assert_eq!(count_roots(&p, 0.0, 1.0), 3);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 3, "{r:?}");
        assert!((r[1] - 0.5).abs() < 1e-7);
    }
}
