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
//! `64u` is deflated as a real linear factor, any other root together with
//! its conjugate as a real quadratic factor. Every root is then polished on
//! the undeflated polynomial (a few more Laguerre steps, kept only if they
//! lower the residual), real ones finally by compensated Newton.
//!
//! Real selection and tangent roots: a root is real if `|Im z| <= 64u |z|`
//! (a tolerance scaled by the root's size). A double root typically comes out
//! as a conjugate pair `x ± i O(sqrt(u)|x|)`; for pairs with
//! `|Im z| <= 1e-4 |z|` the real part is polished and reported if
//! [`Poly::touches_zero`] holds there.

use super::compensated::{polish_root, UNIT_ROUNDOFF};
use super::polynomial::gamma;
use super::{Poly, Roots, SolveMode, MAX_DEGREE};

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
fn laguerre(c: &[f64], mut z: Complex, iters: usize, restart: bool) -> Complex {
    let n = (c.len() - 1) as f64;
    let mut best = (f64::INFINITY, z);
    let mut since_best = 0;
    let mut kick = 0u32;
    for _ in 0..iters {
        let (p, d, f, bound) = eval2(c, z);
        let ap = p.abs();
        if ap <= bound {
            return z;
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
            return zn;
        }
        z = zn;
    }
    best.1
}

/// Laguerre always finds every root; the interval and mode are applied by
/// [`Roots::finalize`].
pub fn solve(p: &Poly, _t0: f64, _t1: f64, _mode: SolveMode) -> Roots {
    let orig = p.coeffs();
    let mut w = [0.0; MAX_DEGREE + 1];
    let mut deg = p.degree();
    w[..=deg].copy_from_slice(orig);
    // Roots found (one representative per conjugate pair).
    let mut found = [Complex::default(); MAX_DEGREE];
    let mut nfound = 0;
    while deg > 0 {
        if deg == 1 {
            found[nfound] = Complex::new(-w[0] / w[1], 0.0);
            nfound += 1;
            break;
        }
        let z = laguerre(&w[..=deg], Complex::default(), MAX_ITERS, true);
        if z.im.abs() <= 64.0 * UNIT_ROUNDOFF * z.abs() {
            // Synthetic division by (x - r).
            let r = z.re;
            let mut carry = w[deg];
            for i in (0..deg).rev() {
                let t = w[i];
                w[i] = carry;
                carry = carry * r + t;
            }
            w[deg] = 0.0;
            deg -= 1;
            found[nfound] = Complex::new(r, 0.0);
            nfound += 1;
        } else {
            // Division by x^2 - 2 re x + |z|^2.
            let (b, cq) = (-2.0 * z.re, z.re * z.re + z.im * z.im);
            let mut q = [0.0; MAX_DEGREE + 1];
            // Straightforward long division from the top.
            let mut rem = w;
            for k in (2..=deg).rev() {
                let qk = rem[k];
                q[k - 2] = qk;
                rem[k - 1] -= qk * b;
                rem[k - 2] -= qk * cq;
                rem[k] = 0.0;
            }
            w = [0.0; MAX_DEGREE + 1];
            w[..=deg - 2].copy_from_slice(&q[..=deg - 2]);
            deg -= 2;
            found[nfound] = z;
            nfound += 1;
        }
    }
    let mut out = Roots::new();
    for &z in &found[..nfound] {
        // Polish on the undeflated polynomial; keep only if it helps.
        let zp = laguerre(orig, z, 4, false);
        let z = if eval2(orig, zp).0.abs() <= eval2(orig, z).0.abs() {
            zp
        } else {
            z
        };
        let real = z.im.abs() <= 64.0 * UNIT_ROUNDOFF * z.abs();
        if real {
            out.push(polish_root(p, z.re));
        } else if z.im.abs() <= 1e-4 * z.abs() {
            let x = polish_root(p, z.re);
            if p.touches_zero(x) {
                out.push(x);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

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
