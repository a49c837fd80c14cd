//! The Sturm solver in its by-value form, the reference the in-place one
//! must match bit for bit (`super::tests`): each solve builds a sequence of
//! 17 full `Poly`s, forms every remainder on whole double-double copies,
//! rescales the variable with `Poly::compose_affine` and takes each
//! derivative as a new `Poly`; it reads the interval scale and the
//! remainders' exponents from libm's `log2` and `powi`. What did not
//! change with the storage (the bisection and root finding on an isolated
//! interval, the tangent-pass tests) it shares with the solver.

use super::super::compensated::polish_root;
use super::super::{Accepted, DoubleDouble, Poly, Roots, SolveMode, MAX_DEGREE};
use super::sequence::{sign_changes, REMAINDER_ZERO};
use super::{add_touches, isolate, tangent_range_end};

/// A Sturm sequence of a polynomial.
struct SturmSequence {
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
    fn new(p: &Poly) -> Self {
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

    fn sign_changes(&self, x: f64) -> usize {
        sign_changes(self.seq[..self.len].iter().map(|s| s.eval(x)))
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
pub(super) fn count_roots(p: &Poly, t0: f64, t1: f64) -> usize {
    if p.degree() == 0 {
        return 0;
    }
    let s = SturmSequence::new(p);
    s.sign_changes(t0).saturating_sub(s.sign_changes(t1))
}

pub(super) fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    solve_counted(p, t0, t1, mode, out);
    add_tangent_roots(p, t0, t1, mode, out);
}

fn add_tangent_roots(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    let Some(end) = tangent_range_end(p.degree(), t0, t1, mode, out) else {
        return;
    };
    let mut critical = Roots::new();
    let d = p.derivative().normalized();
    solve_into(&d, t0, end, SolveMode::All, &mut critical);
    add_touches(p.coeffs(), &critical, t0, t1, out);
}

fn solve_counted(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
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
    let d = p.derivative();
    let count = |x| s.sign_changes(x);
    let (na, nb) = (count(a), count(b));
    isolate(&count, p.coeffs(), d.coeffs(), a, b, na, nb, 0, mode, out);
}
