//! Closed-form solvers for degree 1 to 4.
//!
//! * Quadratic: the discriminant is computed with an fma-corrected product
//!   (Kahan), and the two roots as `q/a` and `c/q` with
//!   `q = -(b + sign(b) sqrt(disc))/2`, which never subtracts nearly equal
//!   numbers.
//! * Cubic: trigonometric form when there are three real roots, Cardano with
//!   the branch `A = -sign(R) cbrt(|R| + sqrt(R^2 - Q^3))` otherwise (no
//!   cancellation inside the cube root).
//! * Quartic: the factorisation into two real quadratics of Orellana & De
//!   Michele (ACM TOMS Alg. 1010). The quartic is written as a quadratic form
//!   in `(x^2, x, 1)` whose matrix has a free parameter `s`; choosing `s` as
//!   the largest root of the resolvent cubic makes the matrix singular with a
//!   non-positive middle pivot `d2` of its LDLᵀ decomposition, so
//!   `p = (x^2 + l1 x + s)^2 - (-d2)(x + l3)^2` factors over the reals. As in
//!   the paper, `d2` and `l3` are formed by several algebraically equal
//!   expressions and the candidate factorisation that best reproduces the
//!   coefficients wins; it is then refined by Newton's method on the four
//!   equations `(α1, β1, α2, β2) -> (a, b, c, d)`, which restores backward
//!   stability where the resolvent root lost digits. This is not textbook
//!   Ferrari: no square root of a cancelling difference is ever used as-is.
//!
//! Every real root in the interval gets one compensated Newton polish.

use super::compensated::{polish_root, UNIT_ROUNDOFF};
use super::{yuksel, Poly, Roots, SolveMode};

pub fn solve(p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
    let c = p.coeffs();
    let mut r = Roots::new();
    match p.degree() {
        0 => return r,
        1 => r.push(-c[0] / c[1]),
        2 => quadratic(c[2], c[1], c[0], Some(p), 1.0, &mut r),
        3 => cubic(c[3], c[2], c[1], c[0], p, &mut r),
        4 => quartic(c, &mut r),
        _ => return yuksel::solve(p, t0, t1, mode),
    }
    let slack = Roots::interval_slack(t0, t1);
    let mut out = Roots::new();
    for &x in r.iter() {
        if x >= t0 - slack && x <= t1 + slack {
            out.push(polish_root(p, x));
        }
    }
    out
}

/// `a^2 - b c` accurate to a few ulps even under cancellation (Kahan's
/// fma trick: the rounding error of `b c` is recovered exactly).
#[inline]
fn diff_of_products(a: f64, b: f64, c: f64) -> f64 {
    let w = b * c;
    let e = (-b).mul_add(c, w);
    a.mul_add(a, -w) + e
}

/// Real roots of `a x^2 + b x + c`, multiplied by `unit` (the caller's
/// variable scaling) and pushed to `out`. `tangent_ref` is the polynomial
/// (in the scaled variable) against which a vertex is tested as a tangent
/// root when the discriminant is negative (`None`: no tangent test).
pub(crate) fn quadratic(
    a: f64,
    b: f64,
    c: f64,
    tangent_ref: Option<&Poly>,
    unit: f64,
    out: &mut Roots,
) {
    if a == 0.0 {
        if b != 0.0 {
            out.push(unit * (-c / b));
        }
        return;
    }
    let hb = 0.5 * b;
    let disc = diff_of_products(hb, a, c);
    if disc >= 0.0 {
        let q = -(hb + hb.signum() * disc.sqrt());
        if q == 0.0 {
            out.push(0.0);
            return;
        }
        out.push(unit * (q / a));
        out.push(unit * (c / q));
    } else {
        let v = -hb / a;
        if tangent_ref.is_some_and(|p| p.touches_zero(v)) {
            out.push(unit * v);
        }
    }
}

/// Real roots of `c3 x^3 + c2 x^2 + c1 x + c0`.
///
/// Only the largest-magnitude root comes from the closed form: the others
/// would be `big - a/3` differences that lose all digits when the roots
/// differ in scale (a leading coefficient near zero puts one root far away).
/// They come from the deflated quadratic `x^2 + p x + q`, with `q = -c/x1`
/// and `p` from whichever of `a + x1` and `(q - b)/x1` does not cancel.
fn cubic(c3: f64, c2: f64, c1: f64, c0: f64, poly: &Poly, out: &mut Roots) {
    let (a, b, c) = (c2 / c3, c1 / c3, c0 / c3);
    let mut buf = [0.0; 3];
    let n = monic_cubic(a, b, c, &mut buf);
    let x1 = buf[..n]
        .iter()
        .fold(0.0f64, |m, &x| if x.abs() > m.abs() { x } else { m });
    if x1 == 0.0 {
        // c == 0 and the other roots are those of x^2 + a x + b.
        out.push(0.0);
        quadratic(1.0, a, b, Some(poly), 1.0, out);
        return;
    }
    let x1 = newton_monic_cubic(a, b, c, x1);
    out.push(x1);
    let q = -c / x1;
    let p1 = a + x1;
    let p = if p1.abs() >= 0.5 * x1.abs() {
        p1
    } else {
        (q - b) / x1
    };
    quadratic(1.0, p, q, Some(poly), 1.0, out);
}

/// Two Newton steps on `x^3 + a x^2 + b x + c` from `s`.
fn newton_monic_cubic(a: f64, b: f64, c: f64, mut s: f64) -> f64 {
    for _ in 0..2 {
        let f = ((s + a) * s + b) * s + c;
        let d = (3.0 * s + 2.0 * a) * s + b;
        if d == 0.0 || f == 0.0 {
            break;
        }
        let sn = s - f / d;
        if !sn.is_finite() {
            break;
        }
        s = sn;
    }
    s
}

/// Real roots of `x^3 + a x^2 + b x + c` into `buf`; returns their count.
fn monic_cubic(a: f64, b: f64, c: f64, buf: &mut [f64; 3]) -> usize {
    let a3 = a / 3.0;
    let q = (a * a - 3.0 * b) / 9.0;
    let r = (a * (2.0 * a * a - 9.0 * b) + 27.0 * c) / 54.0;
    let q3 = q * q * q;
    let r2 = r * r;
    if r2 < q3 {
        // Three real roots: trigonometric form, no complex intermediates.
        let sq = q.sqrt();
        let theta = (r / (sq * q)).clamp(-1.0, 1.0).acos();
        let m = -2.0 * sq;
        let tau = std::f64::consts::TAU;
        buf[0] = m * (theta / 3.0).cos() - a3;
        buf[1] = m * ((theta + tau) / 3.0).cos() - a3;
        buf[2] = m * ((theta - tau) / 3.0).cos() - a3;
        3
    } else {
        let big = -r.signum() * (r.abs() + (r2 - q3).sqrt()).cbrt();
        let small = if big == 0.0 { 0.0 } else { q / big };
        buf[0] = (big + small) - a3;
        1
    }
}

/// Largest real root of the monic cubic, Newton-polished (the quartic
/// factorisation is only as good as this root).
fn largest_cubic_root(a: f64, b: f64, c: f64) -> f64 {
    let mut buf = [0.0; 3];
    let n = monic_cubic(a, b, c, &mut buf);
    let s = buf[..n].iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x));
    newton_monic_cubic(a, b, c, s)
}

/// Factor coefficients `(α1, β1, α2, β2)` of
/// `(x^2 + α1 x + β1)(x^2 + α2 x + β2)`.
type Factors = [f64; 4];

/// Backward error of a factorisation against `x^4 + a x^3 + b x^2 + c x + d`,
/// norm-wise: the coefficients are O(1) after scaling, and a per-coefficient
/// relative measure would let a tiny, cancelled coefficient (e.g. `c` for
/// roots `±ε`) pull the refinement away from the accurate factors.
fn factor_error(f: &Factors, k: &[f64; 4]) -> f64 {
    let [a1, b1, a2, b2] = *f;
    let got = [a1 + a2, b1 + b2 + a1 * a2, a1 * b2 + a2 * b1, b1 * b2];
    let e: f64 = (0..4).map(|i| (got[i] - k[i]).abs()).sum();
    if e.is_finite() {
        e
    } else {
        f64::INFINITY
    }
}

/// One Newton step on `F(α1, β1, α2, β2) = (a, b, c, d)`. The Jacobian is
/// the Sylvester matrix of the two quadratics: singular exactly when they
/// share a root, in which case `None` is returned.
fn refine_step(f: &Factors, k: &[f64; 4]) -> Option<Factors> {
    let [a1, b1, a2, b2] = *f;
    let mut m = [
        [1.0, 0.0, 1.0, 0.0, a1 + a2 - k[0]],
        [a2, 1.0, a1, 0.0, b1 + b2 + a1 * a2 - k[1]],
        [b2, a2, b1, a1, a1 * b2 + a2 * b1 - k[2]],
        [0.0, b2, 0.0, b1, b1 * b2 - k[3]],
    ];
    // Gaussian elimination with partial pivoting.
    for col in 0..4 {
        let piv = (col..4).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[piv][col].abs() < 1e-300 {
            return None;
        }
        m.swap(col, piv);
        for row in col + 1..4 {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (v, pv) in m[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *v -= f * pv;
            }
        }
    }
    let mut x = [0.0; 4];
    for row in (0..4).rev() {
        let mut s = m[row][4];
        for j in row + 1..4 {
            s -= m[row][j] * x[j];
        }
        x[row] = s / m[row][row];
    }
    let out = [a1 - x[0], b1 - x[1], a2 - x[2], b2 - x[3]];
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Real roots of the quartic with coefficients `c` (constant first).
fn quartic(c: &[f64], out: &mut Roots) {
    let (a, b, cc, d) = (c[3] / c[4], c[2] / c[4], c[1] / c[4], c[0] / c[4]);
    // Scale x = k y with k a power of two near the Fujiwara root bound, so
    // the monic coefficients are O(1): no overflow in the resolvent (which
    // has terms like a^2 d) and no loss in the Newton refinement.
    let bound = a
        .abs()
        .max(b.abs().sqrt())
        .max(cc.abs().cbrt())
        .max(d.abs().sqrt().sqrt());
    let kexp = if bound > 0.0 && bound.is_finite() {
        bound.log2().ceil() as i32
    } else {
        0
    };
    let k = 2f64.powi(kexp);
    let (a, b, cc, d) = (a / k, b / (k * k), cc / (k * k * k), d / (k * k * k * k));
    let kq = [a, b, cc, d];
    let scaled = Poly::new(&[d, cc, b, a, 1.0]);

    // Resolvent: det of the quadratic-form matrix as a cubic in s.
    let s = largest_cubic_root(
        -0.5 * b,
        0.25 * a * cc - d,
        0.5 * b * d - 0.125 * (a * a * d + cc * cc),
    );
    let l1 = 0.5 * a;
    let e = b - l1 * a;
    let g = cc - a * s; // = 2 d2 l3
    let h = d - s * s; // = d2 l3^2
    let mut best: Factors = [l1, s, l1, s];
    let mut best_err = f64::INFINITY;
    let mut consider = |d2: f64, l3: f64| {
        if !(d2.is_finite() && l3.is_finite()) {
            return;
        }
        let w = (-d2).max(0.0).sqrt();
        let mut f = [l1 + w, s + w * l3, l1 - w, s - w * l3];
        // β1 β2 = d: recompute the smaller β from the larger to avoid the
        // cancellation in `s ± w l3`.
        if f[1].abs() > f[3].abs() {
            if f[1] != 0.0 {
                f[3] = d / f[1];
            }
        } else if f[3] != 0.0 {
            f[1] = d / f[3];
        }
        let err = factor_error(&f, &kq);
        if err < best_err {
            best_err = err;
            best = f;
        }
    };
    let d2 = e - 2.0 * s;
    if d2 != 0.0 {
        consider(d2, 0.5 * g / d2);
        consider(d2, -g.signum() * (h / d2).max(0.0).sqrt());
    }
    if h != 0.0 && g != 0.0 {
        consider(0.25 * g * g / h, 2.0 * h / g);
    }
    // d2 == 0 (e.g. biquadratics): p = (x^2 + l1 x + s)^2 - (s^2 - d).
    {
        let w = (-h).max(0.0).sqrt();
        let f = [l1, s + w, l1, s - w];
        let err = factor_error(&f, &kq);
        if err < best_err {
            best_err = err;
            best = f;
        }
    }
    for _ in 0..6 {
        if best_err <= 4.0 * UNIT_ROUNDOFF {
            break;
        }
        let Some(next) = refine_step(&best, &kq) else {
            break;
        };
        let err = factor_error(&next, &kq);
        if err >= best_err {
            break;
        }
        best = next;
        best_err = err;
    }
    quadratic(1.0, best[0], best[1], Some(&scaled), k, out);
    quadratic(1.0, best[2], best[3], Some(&scaled), k, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn roots_of(p: &Poly) -> Vec<f64> {
        let mut r = solve(p, -1e9, 1e9, SolveMode::All);
        r.finalize(-1e9, 1e9, SolveMode::All);
        r.to_vec()
    }

    #[test]
    fn quadratic_without_cancellation() {
        // x^2 - 1e8 x + 1: the small root 1e-8 is lost by the textbook formula.
        let r = roots_of(&Poly::new(&[1.0, -1e8, 1.0]));
        assert_eq!(r.len(), 2);
        assert!((r[0] - 1e-8).abs() <= 1e-8 * 1e-15);
    }

    #[test]
    fn cubic_three_and_one_real() {
        let r = roots_of(&Poly::from_roots(&[-1.0, 0.5, 3.0]));
        assert_eq!(r.len(), 3);
        for (x, e) in r.iter().zip([-1.0, 0.5, 3.0]) {
            assert!((x - e).abs() < 1e-14);
        }
        let r = roots_of(&Poly::from_roots_and_pairs(&[2.0], &[(0.0, 1.0)]));
        assert_eq!(r.len(), 1);
        assert!((r[0] - 2.0).abs() < 1e-14);
    }

    #[test]
    fn quartic_cases() {
        let cases: [&[f64]; 4] = [
            &[1.0, 2.0, 3.0, 4.0],
            &[-1e-3, 1e-3, 7.0, 7.0001],
            &[0.1, 0.2, 1e3, 1e4],
            &[-2.0, -1.0, 1.0, 2.0],
        ];
        for want in cases {
            let r = roots_of(&Poly::from_roots(want));
            assert_eq!(r.len(), 4, "{want:?} -> {r:?}");
            for (x, e) in r.iter().zip(want) {
                assert!((x - e).abs() <= 1e-11 * e.abs(), "{want:?} -> {r:?}");
            }
        }
        // Two real roots plus a complex pair; biquadratic with no real root.
        let r = roots_of(&Poly::from_roots_and_pairs(&[-3.0, 0.25], &[(1.0, 2.0)]));
        assert_eq!(r.len(), 2);
        assert!(roots_of(&Poly::new(&[4.0, 0.0, 1.0, 0.0, 1.0])).is_empty());
    }

    #[test]
    fn tangent_quadratic_and_quartic() {
        // (x - 0.1)^2 after rounding: a double root, reported once.
        let r = roots_of(&Poly::from_roots(&[0.1, 0.1]));
        assert_eq!(r.len(), 1);
        assert!((r[0] - 0.1).abs() < 1e-7);
        let r = roots_of(&Poly::from_roots(&[0.3, 0.3, -2.0, 5.0]));
        assert_eq!(r.len(), 3, "{r:?}");
    }
}
