//! Laguerre's method with deflation, in complex arithmetic.
//!
//! Iteration: `G = p'/p`, `H = G^2 - p''/p`,
//! `a = n / (G ± sqrt((n-1)(nH - G^2)))`, the sign chosen to make the
//! denominator largest (the step `|a|` smallest). Laguerre converges
//! cubically to simple roots from almost any start; a stall (no residual
//! decrease for several iterations, or a zero denominator) restarts from a
//! rotated, perturbed point so cycles are broken.
//!
//! Roots are found smallest-first from `z = 0` and deflated out, which is
//! the numerically stable order for forward deflation. The working
//! polynomial is kept real: a root with a relative imaginary part below
//! `1e-3` whose real part (Newton-refined) zeroes the deflated polynomial to
//! within its rounding bound is deflated as a real linear factor, any other
//! root together with its conjugate as a real quadratic factor. Every root is then polished on
//! the undeflated polynomial: real ones by compensated Newton, near-real
//! complex ones by a few more Laguerre steps (kept only if they lower the
//! residual).
//!
//! Real selection and tangent roots: a root is real if `|Im z| <= 1e-3 |z|`
//! (a tolerance scaled by the root's size) and passes that residual test. A double root typically comes out
//! as a conjugate pair `x ± i O(sqrt(u)|x|)`; for pairs with
//! `|Im z| <= 1e-4 |z|` the real part is polished and reported if
//! [`Poly::touches_zero`] holds there.

use super::compensated::{horner_compensated, polish_root, polish_root_coeffs};
use super::polynomial::touches_zero_plain;
use super::touch::{push_extremum, zero_within_rounding};
use super::yuksel;
use super::{Accepted, Poly, Roots, SolveMode, MAX_DEGREE};
use crate::math::cost;
use crate::math::float::gamma;
use crate::math::float::UNIT_ROUNDOFF;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
    fn add(self, o: Self) -> Self {
        Complex::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: Self) -> Self {
        Complex::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: Self) -> Self {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn scale(self, k: f64) -> Self {
        Complex::new(self.re * k, self.im * k)
    }
    fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
    /// Smith's algorithm: no overflow for large components.
    fn div(self, o: Self) -> Self {
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            Complex::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            Complex::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
    /// Principal square root, computed without cancellation.
    fn sqrt(self) -> Self {
        let m = self.abs();
        if m == 0.0 {
            return Complex::default();
        }
        let t = (0.5 * (m + self.re.abs())).sqrt();
        if self.re >= 0.0 {
            Complex::new(t, 0.5 * self.im / t)
        } else {
            Complex::new(0.5 * self.im.abs() / t, t.copysign(self.im))
        }
    }
}

const MAX_ITERS: usize = 80;
const STALL_ITERS: usize = 8;

/// `(p, p', p''/2, bound)` at complex `z`; `bound` is the Horner rounding
/// bound of `p(z)`, below which `z` counts as converged.
fn eval2(c: &[f64], z: Complex) -> (Complex, Complex, Complex, f64) {
    let n = c.len() - 1;
    let mut b = Complex::new(c[n], 0.0);
    let mut d = Complex::default();
    let mut f = Complex::default();
    let az = z.abs();
    let mut m = c[n].abs();
    for &a in c[..n].iter().rev() {
        f = f.mul(z).add(d);
        d = d.mul(z).add(b);
        b = b.mul(z).add(Complex::new(a, 0.0));
        m = m * az + a.abs();
    }
    (b, d, f, 2.0 * gamma(4 * n) * m)
}

/// Runs Laguerre on the real polynomial `c` from `z`, for at most `iters`
/// iterations (restarts enabled when `restart`).
fn laguerre(c: &[f64], z: Complex, iters: usize, restart: bool) -> Complex {
    laguerre_converged(c, z, iters, restart).0
}

/// [`laguerre`], and whether it converged (the residual within its bound,
/// or a step below an ulp) rather than ran out of iterations at its best
/// point: a root near 0 far below the others (`p'/p` near `1e274`, whose
/// square overflows) makes every step non-finite.
fn laguerre_converged(c: &[f64], mut z: Complex, iters: usize, restart: bool) -> (Complex, bool) {
    let n = (c.len() - 1) as f64;
    let mut best = (f64::INFINITY, z);
    let mut since_best = 0;
    let mut kick = 0u32;
    // Each iteration is a unit of the ray's work ([`cost`]).
    for k in 0..iters {
        let (p, d, f, bound) = eval2(c, z);
        let ap = p.abs();
        if ap <= bound {
            cost::add(k as u64 + 1);
            return (z, true);
        }
        if ap < best.0 {
            best = (ap, z);
            since_best = 0;
        } else {
            since_best += 1;
        }
        let g = d.div(p);
        let g2 = g.mul(g);
        let h = g2.sub(f.scale(2.0).div(p));
        let sq = h.scale(n).sub(g2).scale(n - 1.0).sqrt();
        let (gp, gm) = (g.add(sq), g.sub(sq));
        let den = if gp.abs() >= gm.abs() { gp } else { gm };
        let stalled = restart && since_best >= STALL_ITERS;
        if den.abs() == 0.0 || !den.abs().is_finite() || stalled {
            // Restart from the best point so far, pushed off along a
            // direction that rotates with every restart.
            kick += 1;
            let ang = 2.4 * kick as f64;
            let r = 0.1 * (1.0 + best.1.abs());
            z = best.1.add(Complex::new(r * ang.cos(), r * ang.sin()));
            since_best = 0;
            continue;
        }
        let step = Complex::new(n, 0.0).div(den);
        let zn = z.sub(step);
        if zn == z || step.abs() <= UNIT_ROUNDOFF * z.abs() {
            cost::add(k as u64 + 1);
            return (zn, true);
        }
        z = zn;
    }
    cost::add(iters as u64);
    (best.1, false)
}

/// Laguerre always finds every root; the interval and mode are applied by
/// [`Roots::finalize`].
pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    let orig = p.coeffs();
    let start = out.len();
    let mut w = [0.0; MAX_DEGREE + 1];
    let mut deg = p.degree();
    w[..=deg].copy_from_slice(orig);
    // Complex roots (one per conjugate pair), for the tangent test below.
    let mut pairs = [Complex::default(); MAX_DEGREE / 2];
    let mut npairs = 0;
    while deg > 0 {
        if deg == 1 {
            out.push(polish_root(p, -w[0] / w[1]));
            break;
        }
        let (z, converged) = laguerre_converged(&w[..=deg], Complex::default(), MAX_ITERS, true);
        if !converged {
            out.truncate(start);
            return yuksel::solve_into(p, t0, t1, mode, out);
        }
        // Real or complex? Laguerre may stop with a tiny spurious imaginary
        // part on a real root (or a tiny true one on a near-double root);
        // deflating a real root as a conjugate pair would destroy a second
        // root (in a cluster Laguerre may even settle off the axis). So a
        // root with |Im z| <= 1e-3 |z| is tried as real: accepted if the
        // deflated polynomial is zero to within its rounding bound at the
        // real part refined by Newton along the real axis.
        let mut real = None;
        let mut real_pair = None;
        if z.im.abs() <= 1e-3 * z.abs() {
            let wp = Poly::new(&w[..=deg]);
            let x = real_newton(&wp, z.re);
            let (v, bound) = wp.eval_with_bound(x);
            if v.abs() <= 2.0 * bound {
                real = Some(x);
            } else {
                real_pair = verified_real_pair(orig, z.re, 1e-3 * z.abs());
            }
        }
        if let Some((a, b)) = real_pair {
            // Two real roots where Laguerre stopped between them, off the
            // axis: deflated as the real factor (x - a)(x - b).
            deflate_quadratic(&mut w, deg, -(a + b), a * b);
            deg -= 2;
            out.push(a);
            out.push(b);
        } else if let Some(r) = real {
            // Synthetic division by (x - r).
            let mut carry = w[deg];
            for i in (0..deg).rev() {
                let t = w[i];
                w[i] = carry;
                carry = carry * r + t;
            }
            w[deg] = 0.0;
            deg -= 1;
            // Polished on the undeflated polynomial, and checked there: a
            // root of the deflated one that is none of `p` (deflation
            // error, a near-real pair taken as two real roots) sends the
            // whole solve to `Yuksel`.
            let x = polish_root(p, r);
            if !is_root(orig, x) {
                out.truncate(start);
                return yuksel::solve_into(p, t0, t1, mode, out);
            }
            out.push(x);
        } else {
            deflate_quadratic(&mut w, deg, -2.0 * z.re, z.re * z.re + z.im * z.im);
            deg -= 2;
            pairs[npairs] = z;
            npairs += 1;
        }
    }
    for &z in &pairs[..npairs] {
        if z.im.abs() > 1e-4 * z.abs() {
            continue;
        }
        // A near-real pair: polish on the undeflated polynomial (kept only
        // if it lowers the residual), then the tangent test on its real part.
        let zp = laguerre(orig, z, 4, false);
        let z = if eval2(orig, zp).0.abs() <= eval2(orig, z).0.abs() {
            zp
        } else {
            z
        };
        let x = polish_root(p, z.re);
        if touches_zero_plain(p.coeffs(), x) {
            push_extremum(p.coeffs(), x, Accepted::new(f64::MIN, f64::MAX), out);
        }
    }
    merge_unverified_pairs(orig, start, out);
}

/// `w[..=deg]` divided by `x^2 + b x + c`, from the top (the remainder
/// dropped): the quotient in `w[..=deg - 2]`, zeros above.
fn deflate_quadratic(w: &mut [f64; MAX_DEGREE + 1], deg: usize, b: f64, c: f64) {
    let mut q = [0.0; MAX_DEGREE + 1];
    let mut rem = *w;
    for k in (2..=deg).rev() {
        let qk = rem[k];
        q[k - 2] = qk;
        rem[k - 1] -= qk * b;
        rem[k - 2] -= qk * c;
    }
    *w = q;
}

/// The two real roots of `p` about `x` (within `near`) when `x` lies
/// between a near-double real pair, verified by sign changes of `p`, or
/// `None`.
///
/// Laguerre's convergence test (the residual within plain complex
/// Horner's bound) is met anywhere in the disc where rounding hides `p`'s
/// value, and about a pair `2δ` apart that disc holds the pair's midpoint
/// off the axis too: Laguerre may stop there, at `x + iε`. Newton on the
/// real axis from that midpoint, an extremum, goes nowhere, so the real
/// test above fails, and deflating a conjugate pair there would lose both
/// roots. The local model `p(x) + p'(x) s + p''(x)/2 s²` (compensated
/// value) gives seeds for the pair, which are polished on `p` and kept if
/// compensated Horner certifies the sign of `p` between them opposite to
/// its sign beyond both ([`sign_change_verified`]): then `p` has an odd
/// number of roots on each side of the midpoint.
fn verified_real_pair(c: &[f64], x: f64, near: f64) -> Option<(f64, f64)> {
    let (v, _) = horner_compensated(c, x);
    let n = c.len() - 1;
    let (mut d, mut dd) = (0.0, 0.0);
    let mut s = c[n];
    for &a in c[..n].iter().rev() {
        dd = dd * x + d;
        d = d * x + s;
        s = s * x + a;
    }
    // The model's roots, x + (-d ± sqrt(d² - 4 dd v)) / (2 dd) with
    // dd = p''/2, are real only when `v` and `p''` differ in sign.
    let disc = d * d - 4.0 * dd * v;
    if disc.is_nan() || disc < 0.0 || dd == 0.0 {
        return None;
    }
    let q = -0.5 * (d + disc.sqrt().copysign(d));
    if q == 0.0 {
        return None;
    }
    let (s1, s2) = (q / dd, v / q);
    let (s1, s2) = (s1.min(s2), s1.max(s2));
    if !(s1.abs() <= near && s2.abs() <= near) {
        return None;
    }
    let (a, b) = (polish_root_coeffs(c, x + s1), polish_root_coeffs(c, x + s2));
    (a < b && (a - x).abs() <= near && (b - x).abs() <= near && sign_change_verified(c, a, b))
        .then_some((a, b))
}

/// Two real roots closer than `1e-4` (relative) without a verified sign
/// change of `p` between them and beyond them are the real parts of a
/// pair just off the axis that Laguerre split (each passes the tangent
/// rule on so flat a minimum): they are replaced by what the rule makes of
/// the extremum between them (a touch, a pair, or nothing).
fn merge_unverified_pairs(c: &[f64], start: usize, out: &mut Roots) {
    let mut found = [0.0; MAX_DEGREE];
    let n = out.len() - start;
    found[..n].copy_from_slice(&out[start..]);
    let found = &mut found[..n];
    found.sort_by(f64::total_cmp);
    out.truncate(start);
    let mut i = 0;
    while i < n {
        if i + 1 < n {
            let (a, b) = (found[i], found[i + 1]);
            if b - a <= 1e-4 * b.abs().max(a.abs()) && !sign_change_verified(c, a, b) {
                push_extremum(c, 0.5 * (a + b), Accepted::new(f64::MIN, f64::MAX), out);
                i += 2;
                continue;
            }
        }
        out.push(found[i]);
        i += 1;
    }
}

/// Compensated Horner shows `p` of certain sign between `a < b` opposite
/// to its certain sign beyond them (both sides).
fn sign_change_verified(c: &[f64], a: f64, b: f64) -> bool {
    let w = b - a;
    let (vi, bi) = horner_compensated(c, 0.5 * (a + b));
    let (vl, bl) = horner_compensated(c, a - w);
    let (vr, br) = horner_compensated(c, b + w);
    let certain = vi.abs() > bi && vl.abs() > bl && vr.abs() > br;
    certain && (vi < 0.0) != (vl < 0.0) && (vi < 0.0) != (vr < 0.0)
}

/// Whether `x` is a real root of `c`: compensated Horner shows `p` with
/// certain, opposite signs a few ulps either side of it, or `x` passes the
/// tangent rule ([`zero_within_rounding`]). The real parts of a conjugate
/// pair near the axis (backward error of many units of `u`) pass neither.
/// Where `|x|^n` leaves the f64 range the sign test is left to the rule,
/// which scales its terms.
fn is_root(c: &[f64], x: f64) -> bool {
    // The rule first: one compensated evaluation, and a polished simple
    // root (backward error about `u / cond`) passes it.
    if zero_within_rounding(c, x) {
        return true;
    }
    let h = 4.0 * UNIT_ROUNDOFF * x.abs() + f64::MIN_POSITIVE;
    let ((va, ba), (vb, bb)) = (horner_compensated(c, x - h), horner_compensated(c, x + h));
    let certain = va.abs() > ba && vb.abs() > bb && va.is_finite() && vb.is_finite();
    certain && (va < 0.0) != (vb < 0.0)
}

/// A few plain Newton steps on a real polynomial (refining the real part of
/// a Laguerre root before the real/complex decision).
fn real_newton(p: &Poly, mut x: f64) -> f64 {
    for _ in 0..8 {
        let (f, d) = p.eval_with_derivative(x);
        let xn = x - f / d;
        if !xn.is_finite() || (xn - x).abs() > 1e-2 * x.abs() + f64::MIN_POSITIVE {
            break;
        }
        let done = (xn - x).abs() <= 2.0 * UNIT_ROUNDOFF * xn.abs();
        x = xn;
        if done {
            break;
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
    fn real_and_complex_roots() {
        let p = Poly::from_roots_and_pairs(&[0.1, 0.6, 3.0], &[(0.5, 0.5), (-1.0, 2.0)]);
        let mut r = solve(&p, 0.0, 1.0, SolveMode::All);
        r.finalize(0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 2, "{r:?}");
        assert!((r[0] - 0.1).abs() < 1e-14 && (r[1] - 0.6).abs() < 1e-14);
    }

    #[test]
    fn double_root_via_pair() {
        // After rounding the double root may split into two reals ~1e-8
        // apart or into a conjugate pair; either way it must be reported.

        for re in [0.45, 0.3] {
            let p = Poly::from_roots(&[0.2, re, re, 0.9]);
            let mut r = solve(&p, 0.0, 1.0, SolveMode::All);
            r.finalize(0.0, 1.0, SolveMode::All);
            let want = [0.2, re, 0.9];
            for w in want {
                assert!(r.iter().any(|x| (x - w).abs() < 1e-7), "{r:?}");
            }
            assert!(
                r.iter().all(|x| want.iter().any(|w| (x - w).abs() < 1e-7)),
                "{r:?}"
            );
        }
    }
}
