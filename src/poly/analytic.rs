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

use super::compensated::{
    horner_compensated_with_derivative, polish_root_inline, polish_roots_inline, UNIT_ROUNDOFF,
};
use super::polynomial::gamma;
use super::roots::sort_small;
use super::{yuksel, Poly, Roots, SolveMode};

pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    // The closed forms use `mul_add` (Kahan's discriminant, the
    // double-double Taylor shift) and the polish compensated Horner; without
    // the `fma` target feature each is a library call. When the CPU has FMA
    // the same code runs compiled with it (results are bit-identical: Rust
    // never contracts `a * b + c` on its own), and with AVX2, which the
    // four-lane polish uses (measured a few percent faster than plain AVX
    // on the degree-4 suites, within this machine's noise).
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("fma") && std::arch::is_x86_feature_detected!("avx2")
        {
            // SAFETY: the CPU supports FMA and AVX2, checked just above.
            return unsafe { solve_fma(p, t0, t1, mode, out) };
        }
    }
    solve_body::<false>(p, t0, t1, mode, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
unsafe fn solve_fma(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    solve_body::<true>(p, t0, t1, mode, out)
}

#[inline(always)]
fn solve_body<const SIMD: bool>(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    let n = p.degree();
    if n > 4 {
        return yuksel::solve_into(p, t0, t1, mode, out);
    }
    // A leading term negligible to 1e-6 on the interval (a root far outside
    // it) would force the closed forms to scale everything by that far root
    // and lose the near ones; drop it for the closed form and let the
    // polish on the full `p` restore the last digits.
    let slack = Roots::interval_slack(t0, t1);
    let inside = |x: f64| x >= t0 - slack && x <= t1 + slack;
    // An exact root at 0 (a ray starting on the surface) is divided out
    // exactly; the formulas (and the centroid shift below) would return it
    // as ±1e-17.
    let zeros = p.coeffs()[..n].iter().take_while(|&&c| c == 0.0).count();
    if zeros > 0 && inside(0.0) {
        out.push(0.0);
    }
    let x_max = t0.abs().max(t1.abs());
    let modified;
    let q = if zeros > 0 || p.trimmed_degree(x_max, 1e-6) < n {
        let mut t = Poly::new(&p.coeffs()[zeros..]);
        t.trim_relative(x_max, 1e-6);
        modified = t;
        &modified
    } else {
        p
    };
    if q.degree() == 0 {
        return;
    }
    let mut r = Found::default();
    let h = if q.degree() >= 3 {
        cluster_shift(q)
    } else {
        None
    };
    let ok = match h {
        // Solve q(h + s), formed in double-double; x = h + s below.
        Some(h) => closed_form(&q.taylor_shifted(h), &mut r),
        None => closed_form(q, &mut r),
    };
    if !ok {
        return yuksel::solve_into(p, t0, t1, mode, out);
    }
    let h = h.unwrap_or(0.0);
    if mode == SolveMode::First {
        // Only the nearest root is wanted (shadow rays): polish candidates
        // in increasing order and stop at the first that stays inside —
        // unless the next candidate is so close (relative 1e-4) that the
        // polish may have swapped the pair. Tangent and pair candidates
        // below still compete in `finalize`.
        let mut cand = r.roots;
        cand.sort();
        let mut found: Option<f64> = None;
        for &s in cand.iter() {
            if let Some(f) = found {
                if h + s - f > 1e-4 * f.abs().max(f64::MIN_POSITIVE) {
                    break;
                }
            }
            if inside(h + s) {
                let x = polish_root_inline(p, h + s);
                if inside(x) {
                    out.push(x);
                    found = Some(found.map_or(h + s, |f: f64| f.max(h + s)));
                }
            }
        }
    } else {
        let mut xs = [0.0; 4];
        let mut n = 0;
        for &s in r.roots.iter() {
            if inside(h + s) {
                xs[n] = h + s;
                n += 1;
            }
        }
        polish_roots_inline::<SIMD>(p, &mut xs, n);
        for &x in &xs[..n] {
            out.push(x);
        }
    }
    // Tangent candidates are judged on `p` itself: its rounding error, not
    // that of the better-conditioned shifted/scaled forms, is what decides
    // whether the minimum can be told apart from zero.
    for &s in r.tangents.iter() {
        if inside(h + s) && p.touches_zero(h + s) {
            out.push(h + s);
        }
    }
    // Near-double pairs: two roots where `p` verifiably changes sign,
    // otherwise one tangent root by the same criterion as above.
    for pair in r.pairs.chunks_exact(2) {
        near_pair(p, h + pair[0], pair[1], inside, out);
    }
}

/// Real roots, tangent candidates (vertices of quadratics with a slightly
/// negative discriminant) and near-double pairs found by the closed forms.
#[derive(Default)]
pub(crate) struct Found {
    pub roots: Few,
    pub tangents: Few,
    /// The quartic's near-double factor pairs, as (vertex, discriminant).
    pub pairs: Few,
}

/// At most four values (what the closed forms produce), inline: a solve
/// used to zero and copy two 136-byte [`Roots`] here.
#[derive(Default, Clone, Copy)]
pub(crate) struct Few {
    v: [f64; 4],
    len: usize,
}

impl Few {
    #[inline(always)]
    pub fn push(&mut self, x: f64) {
        if self.len < 4 {
            self.v[self.len] = x;
            self.len += 1;
        }
    }

    /// Increasing order.
    #[inline(always)]
    pub fn sort(&mut self) {
        sort_small(&mut self.v[..self.len]);
    }
}

impl std::ops::Deref for Few {
    type Target = [f64];
    #[inline(always)]
    fn deref(&self) -> &[f64] {
        &self.v[..self.len]
    }
}

/// All real roots of `p` (degree 1 to 4) by the closed forms, unpolished;
/// `false` if the quartic factorisation failed.
#[inline(always)]
fn closed_form(p: &Poly, r: &mut Found) -> bool {
    let c = p.coeffs();
    match p.degree() {
        1 => r.roots.push(-c[0] / c[1]),
        2 => quadratic(c[2], c[1], c[0], 1.0, r),
        3 => cubic(c[3], c[2], c[1], c[0], r),
        4 => return quartic(c, r),
        _ => {}
    }
    true
}

/// The centroid `h = -c_{n-1} / (n c_n)` of the roots when they cluster far
/// from the origin compared with their spread (a far eye: all four torus
/// roots near t = 200 within ±1). The closed forms would then work with
/// coefficients dominated by powers of `h` and lose `log10(h/spread)^k`
/// digits in cancellation; solving `p(h + s)`, whose coefficients come from
/// an exact (double-double) Taylor shift, avoids that. Detected by the
/// cancellation in the depressed polynomial's `s^{n-2}` coefficient
/// `b - (n-1) a^2 / (2n)` (monic `x^n + a x^{n-1} + b x^{n-2} + ...`).
#[inline]
fn cluster_shift(p: &Poly) -> Option<f64> {
    let n = p.degree();
    let c = p.coeffs();
    // Tested multiplied through by c_n^2 > 0 (no division on the common
    // path, where the test fails): |c_{n-2} c_n - k c_{n-1}^2| <= 1e-2 k c_{n-1}^2.
    // (n - 1) / 2n for the degrees that ask (3, 4), without a division.
    let k = match n {
        3 => 1.0 / 3.0,
        4 => 3.0 / 8.0,
        _ => (n - 1) as f64 / (2 * n) as f64,
    };
    let big = k * c[n - 1] * c[n - 1];
    ((c[n - 2] * c[n] - big).abs() <= 1e-2 * big).then(|| -c[n - 1] / (n as f64 * c[n]))
}

/// True only if `p` provably has no real root, by a test far cheaper than
/// solving: for quartics [`quartic_has_no_real_root`] (other degrees:
/// `false`). [`super::Solver::solve`] asks this first for `Analytic` and
/// `Auto`, so a certified miss also skips the interval-end tests.
#[inline(always)]
pub fn certainly_rootless(p: &Poly) -> bool {
    // c0 = 0: x = 0 is a root (and the ends test reports it).
    p.degree() == 4 && p.coeffs()[0] != 0.0 && quartic_has_no_real_root(p.coeffs())
}

/// True only if `e + d x + c x^2 + b x^3 + a x^4` provably has no real
/// root: its discriminant `Δ` is positive (four real roots or none) and
/// `P = 8ac - 3b^2` or `D = 64a^3e - 16a^2c^2 + 16ab^2c - 16a^2bd - 3b^4`
/// is positive (none), each by more than its rounding error.
///
/// `27 Δ = 4 I^3 - J^2` with the invariants `I = 12ae - 3bd + c^2` and
/// `J = 72ace + 9bcd - 27ad^2 - 27b^2e - 2c^3`. With `Ī`, `J̄` the sums of
/// the magnitudes of their terms, `I` and `J` are within `γ(4) Ī`,
/// `γ(5) J̄` of the exact values, so the computed `4 I^3 - J^2` is within
/// `γ(24) (4 Ī^3 + J̄^2)` of `27 Δ` (first-order propagation through the
/// cube and the square, doubled for safety). The forms are homogeneous in
/// the coefficients: no division (and its rounding) comes first. The caller
/// normalises the coefficients to `[1, 2)`, so nothing overflows; an
/// absolute `1e-290` covers underflow.
///
/// A ray that misses a torus gives such a quartic; the closed form would
/// spend its whole cost (resolvent, factorisation, refinement) to find two
/// complex pairs. A pair within rounding of the real axis (a tangent that
/// may have to be reported) makes `Δ` small against its bound, so the test
/// fails and the closed form decides.
#[inline(always)]
pub fn quartic_has_no_real_root(k: &[f64]) -> bool {
    const TINY: f64 = 1e-290;
    let (e, d, c, b, a) = (k[0], k[1], k[2], k[3], k[4]);
    let (ae, bd, cc) = (a * e, b * d, c * c);
    let i = 12.0 * ae - 3.0 * bd + cc;
    let im = 12.0 * ae.abs() + 3.0 * bd.abs() + cc;
    let (j1, j2, j3, j4, j5) = (
        72.0 * ae * c,
        9.0 * bd * c,
        27.0 * a * d * d,
        27.0 * b * b * e,
        2.0 * cc * c,
    );
    let j = (j1 + j2) - (j3 + j4) - j5;
    let jm = (j1.abs() + j2.abs()) + (j3.abs() + j4.abs()) + j5.abs();
    let disc = 4.0 * i * i * i - j * j;
    if disc <= gamma(24) * (4.0 * im * im * im + jm * jm) + TINY {
        return false;
    }
    let (p1, p2) = (8.0 * a * c, 3.0 * b * b);
    if p1 - p2 > gamma(3) * (p1.abs() + p2) + TINY {
        return true;
    }
    let (aa, bb) = (a * a, b * b);
    let (d1, d2, d3, d4, d5) = (
        64.0 * aa * ae,
        16.0 * aa * cc,
        16.0 * a * bb * c,
        16.0 * aa * bd,
        3.0 * bb * bb,
    );
    let dv = (d1 + d3) - (d2 + d4) - d5;
    let dm = (d1.abs() + d3.abs()) + (d2 + d4.abs()) + d5;
    dv > gamma(8) * dm + TINY
}

/// `a^2 - b c` accurate to a few ulps even under cancellation (Kahan's
/// fma trick: the rounding error of `b c` is recovered exactly).
#[inline(always)]
fn diff_of_products(a: f64, b: f64, c: f64) -> f64 {
    let w = b * c;
    let e = (-b).mul_add(c, w);
    a.mul_add(a, -w) + e
}

/// Real roots of `a x^2 + b x + c`, multiplied by `unit` (the caller's
/// variable scaling), into `out.roots`. With a negative discriminant that
/// is small against its terms (`<= 1e-6 max(b^2/4, |ac|)`: a tangent is
/// possible), the vertex goes to `out.tangents` for the caller to test.
#[inline(always)]
pub(crate) fn quadratic(a: f64, b: f64, c: f64, unit: f64, out: &mut Found) {
    if a == 0.0 {
        if b != 0.0 {
            out.roots.push(unit * (-c / b));
        }
        return;
    }
    let hb = 0.5 * b;
    let disc = diff_of_products(hb, a, c);
    if disc >= 0.0 {
        let q = -(hb + hb.signum() * disc.sqrt());
        if q == 0.0 {
            out.roots.push(0.0);
            return;
        }
        out.roots.push(unit * (q / a));
        out.roots.push(unit * (c / q));
    } else if -disc <= 1e-6 * (hb * hb).max((a * c).abs()) {
        out.tangents.push(unit * (-hb / a));
    }
}

/// Real roots of `c3 x^3 + c2 x^2 + c1 x + c0`.
///
/// Only one root `x1` comes from the closed form: the others would be
/// `big - a/3` differences that lose all digits when the roots differ in
/// scale (a leading coefficient near zero puts one root far away). They come
/// from the deflated quadratic `x^2 + p x + q` (forward or backward
/// deflation, whichever is stable for `x1`). `x1` is the
/// best isolated root (largest distance to the other two): a far root when
/// scales differ, and never one of a double pair, on which Newton would
/// converge only linearly and the deflation inherit its error.
#[inline(always)]
fn cubic(c3: f64, c2: f64, c1: f64, c0: f64, out: &mut Found) {
    let inv = 1.0 / c3;
    let (a, b, c) = (c2 * inv, c1 * inv, c0 * inv);
    let mut buf = [0.0; 3];
    let n = monic_cubic(a, b, c, &mut buf);
    let isolation = |i: usize| {
        (0..n)
            .filter(|&j| j != i)
            .map(|j| (buf[i] - buf[j]).abs())
            .fold(f64::INFINITY, f64::min)
    };
    let best = (0..n)
        .max_by(|&i, &j| isolation(i).total_cmp(&isolation(j)))
        .unwrap_or(0);
    let x1 = buf[best];
    if x1 == 0.0 {
        // c == 0 and the other roots are those of x^2 + a x + b.
        out.roots.push(0.0);
        quadratic(1.0, a, b, 1.0, out);
        return;
    }
    let x1 = newton_monic_cubic(a, b, c, x1);
    out.roots.push(x1);
    // Forward deflation (Horner: p = a + x1, q = b + x1 p) is stable when
    // x1 is the smaller root, backward deflation (q = -c/x1) when it is the
    // larger: pick by comparing x1^2 with the product q of the other two.
    let p_fwd = a + x1;
    let q_fwd = b + x1 * p_fwd;
    let (p, q) = if x1 * x1 <= q_fwd.abs() {
        (p_fwd, q_fwd)
    } else {
        let q = -c / x1;
        let p = if p_fwd.abs() >= 0.5 * x1.abs() {
            p_fwd
        } else {
            (q - b) / x1
        };
        (p, q)
    };
    quadratic(1.0, p, q, 1.0, out);
}

/// Two Newton steps on `x^3 + a x^2 + b x + c` from `s`.
#[inline(always)]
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

const THIRD: f64 = 1.0 / 3.0;

/// `(a/3, Q, R)` of the monic cubic `x^3 + a x^2 + b x + c` in the notation
/// of the trigonometric/Cardano formulas: `Q = (a^2 - 3b)/9`,
/// `R = (2a^3 - 9ab + 27c)/54`; three real roots iff `R^2 < Q^3`. (Products
/// by reciprocal constants instead of divisions: the roots are
/// Newton-polished afterwards, and divisions are slow.)
#[inline(always)]
fn cubic_invariants(a: f64, b: f64, c: f64) -> (f64, f64, f64) {
    let q = (a * a - 3.0 * b) * (1.0 / 9.0);
    let r = (a * (2.0 * a * a - 9.0 * b) + 27.0 * c) * (1.0 / 54.0);
    (a * THIRD, q, r)
}

/// Real roots of `x^3 + a x^2 + b x + c` into `buf`; returns their count.
#[inline(always)]
fn monic_cubic(a: f64, b: f64, c: f64, buf: &mut [f64; 3]) -> usize {
    let (a3, q, r) = cubic_invariants(a, b, c);
    let q3 = q * q * q;
    let r2 = r * r;
    if r2 < q3 {
        // Three real roots: trigonometric form, no complex intermediates.
        let sq = q.sqrt();
        let theta = (r / (sq * q)).clamp(-1.0, 1.0).acos();
        let m = -2.0 * sq;
        // cos(θ/3 ± 2π/3) = -cos(θ/3)/2 ∓ (√3/2) sin(θ/3), with
        // sin(θ/3) >= 0 for θ in [0, π]: one `cos` instead of three. The
        // values only pick the root to polish and deflate by (`cubic`),
        // where a few ulps do not matter.
        let (c, sn) = {
            let c = (theta * THIRD).cos();
            (c, (1.0 - c * c).max(0.0).sqrt())
        };
        const HALF_SQRT3: f64 = 0.866_025_403_784_438_6;
        buf[0] = m * c - a3;
        buf[1] = m * (-0.5 * c - HALF_SQRT3 * sn) - a3;
        buf[2] = m * (-0.5 * c + HALF_SQRT3 * sn) - a3;
        3
    } else {
        // The seed of two Newton steps (`cubic`): the approximate cube
        // root suffices, and the exactly rounded one is a slow soft call.
        let big = -r.signum() * cbrt_approx(r.abs() + (r2 - q3).sqrt());
        let small = if big == 0.0 { 0.0 } else { q / big };
        buf[0] = (big + small) - a3;
        1
    }
}

/// Largest real root of the monic cubic, Newton-polished (the quartic
/// factorisation is only as good as this root).
#[inline(always)]
fn largest_cubic_root(a: f64, b: f64, c: f64) -> f64 {
    let (a3, q, r) = cubic_invariants(a, b, c);
    let q3 = q * q * q;
    let s = if r * r < q3 {
        // Of the three trigonometric roots, k = 1 is the largest.
        let sq = q.sqrt();
        let theta = (r / (sq * q)).clamp(-1.0, 1.0).acos();
        -2.0 * sq * ((theta + std::f64::consts::TAU) * THIRD).cos() - a3
    } else {
        let big = -r.signum() * cbrt_approx(r.abs() + (r * r - q3).sqrt());
        let small = if big == 0.0 { 0.0 } else { q / big };
        (big + small) - a3
    };
    newton_monic_cubic(a, b, c, s)
}

/// Cube root of `x >= 0` to ~1e-12 relative: exponent-bit estimate plus
/// two Halley steps. Only seeds roots that two Newton steps polish next
/// (the resolvent's, the Cardano root of [`cubic`]), where libm's exactly
/// rounded (and several times slower) `cbrt` buys nothing.
#[inline(always)]
fn cbrt_approx(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() || x < f64::MIN_POSITIVE {
        return x.cbrt();
    }
    // Dividing the biased exponent (and mantissa bits) by three gives a
    // first guess within ~5%.
    let mut y = f64::from_bits(x.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..2 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
    }
    y
}

/// `e` with `2^(e-1) <= |x| < 2^e` for normal `x`; `None` for zero,
/// subnormals and non-finite values.
pub(crate) fn binary_exponent(x: f64) -> Option<i32> {
    let bits = (x.to_bits() >> 52) & 0x7ff;
    (bits != 0 && bits != 0x7ff).then(|| bits as i32 - 1022)
}

/// Factor coefficients `(α1, β1, α2, β2)` of
/// `(x^2 + α1 x + β1)(x^2 + α2 x + β2)`.
type Factors = [f64; 4];

/// Backward error of a factorisation against `x^4 + a x^3 + b x^2 + c x + d`,
/// norm-wise: the coefficients are O(1) after scaling, and a per-coefficient
/// relative measure would let a tiny, cancelled coefficient (e.g. `c` for
/// roots `±ε`) pull the refinement away from the accurate factors.
#[inline(always)]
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
/// share a root, in which case `None` is returned. Its inverse is applied
/// in closed form (adjugate over the resultant, as in Orellana & De
/// Michele's Alg. 1010): a fraction of the cost of an elimination with
/// pivoting, and the caller only keeps a step that lowers the backward
/// error.
#[inline(always)]
fn refine_step(f: &Factors, k: &[f64; 4]) -> Option<Factors> {
    let [a1, b1, a2, b2] = *f;
    let f0 = b1 * b2 - k[3];
    let f1 = b1 * a2 + a1 * b2 - k[2];
    let f2 = b1 + a1 * a2 + b2 - k[1];
    let f3 = a1 + a2 - k[0];
    let c1 = a1 - a2;
    let det = b1 * b1 - b1 * (a2 * c1 + 2.0 * b2) + b2 * (a1 * c1 + b2);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let c2 = b2 - b1;
    let c3 = b1 * a2 - a1 * b2;
    let dz0 = c1 * f0 + c2 * f1 + c3 * f2 - (b1 * c2 + a1 * c3) * f3;
    let dz1 = (a1 * c1 + c2) * f0 - b1 * c1 * f1 - b1 * c2 * f2 - b1 * c3 * f3;
    let dz2 = -c1 * f0 - c2 * f1 - c3 * f2 + (a2 * c3 + b2 * c2) * f3;
    let dz3 = -(a2 * c1 + c2) * f0 + b2 * c1 * f1 + b2 * c2 * f2 + b2 * c3 * f3;
    let out = [
        a1 - inv * dz0,
        b1 - inv * dz1,
        a2 - inv * dz2,
        b2 - inv * dz3,
    ];
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Largest backward error (norm-wise, on the scaled monic coefficients) of
/// an accepted factorisation. Above it the refinement has failed — the two
/// factors (nearly) share a root, e.g. a triple root or a tight cluster,
/// and the Jacobian is singular — and [`solve`] falls back to `Yuksel`.
const FACTOR_TOL: f64 = 1e-14;

/// Real roots of the quartic into `out`; `false` if the factorisation could
/// not be made backward stable (see [`FACTOR_TOL`]).
#[inline(always)]
fn quartic(c: &[f64], out: &mut Found) -> bool {
    let inv = 1.0 / c[4];
    let (a, b, cc, d) = (c[3] * inv, c[2] * inv, c[1] * inv, c[0] * inv);
    // Scale x = k y with k a power of two near the Fujiwara root bound, so
    // the monic coefficients are O(1): no overflow in the resolvent (which
    // has terms like a^2 d) and no loss in the Newton refinement.
    // k = 2^max(e(a), e(b)/2, e(c)/3, e(d)/4) from the exponent bits: no
    // cbrt/log2 calls, and scaling by k is exact.
    // ceil(e/n) for the constant n = 1..4 (a variable divisor would
    // compile to integer divisions); a zero or subnormal term imposes no
    // bound.
    let ceil_div = |v: f64, n: i32| binary_exponent(v).map_or(i32::MIN, |e| -((-e).div_euclid(n)));
    let kexp = ceil_div(a, 1)
        .max(ceil_div(b, 2))
        .max(ceil_div(cc, 3))
        .max(ceil_div(d, 4));
    let kexp = if kexp == i32::MIN { 0 } else { kexp };
    let k = f64::from_bits(((kexp.clamp(-1022, 1023) + 1023) as u64) << 52);
    let ik = f64::from_bits(((1023 - kexp.clamp(-1022, 1023)) as u64) << 52);
    let (ik2, ik3) = (ik * ik, ik * ik * ik);
    let (a, b, cc, d) = (a * ik, b * ik2, cc * ik3, d * ik2 * ik2);
    let kq = [a, b, cc, d];

    // Resolvent: det of the quadratic-form matrix as a cubic in s.
    let s = largest_cubic_root(
        -0.5 * b,
        0.25 * a * cc - d,
        0.5 * b * d - 0.125 * (a * a * d + cc * cc),
    );
    // Matching p = (x^2 + l1 x + s)^2 + d2 (x + l3)^2 term by term:
    // x^3: l1 = a/2; x^2: d2 = b - l1^2 - 2s; x: 2 d2 l3 = c - a s;
    // 1: d2 l3^2 = d - s^2. (Session 2 fixed `e` here, which used
    // `b - l1 a`: the first two candidates were then never backward stable
    // and every solve paid for all three plus the selection;
    // test `first_candidate_is_backward_stable` below.)
    let l1 = 0.5 * a;
    let e = b - l1 * l1;
    let g = cc - a * s; // = 2 d2 l3
    let h = d - s * s; // = d2 l3^2
    let mut best: Factors = [l1, s, l1, s];
    let mut best_err = f64::INFINITY;
    // Candidates in order of how often they win; the first that is
    // backward stable to a few ulps ends the search.
    let good = 8.0 * UNIT_ROUNDOFF;
    let mut consider = |d2: f64, l3: f64| {
        if best_err <= good || !(d2.is_finite() && l3.is_finite()) {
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
    if best_err > good {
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
    if best_err > FACTOR_TOL {
        return false;
    }
    factor_roots(best[0], best[1], k, out);
    factor_roots(best[2], best[3], k, out);
    true
}

/// Roots of the quartic's factor `x^2 + α x + β` (times `unit`). A factor
/// whose discriminant is tiny against its terms (`1e-12`, either sign: a
/// root gap below ~2e-6 relative) is a near-double pair, and the sign of
/// such a discriminant can be within the factorisation's backward error:
/// the quartic may have two close real roots there or a complex pair (a
/// tangent). Such pairs go to `out.pairs` as (vertex, signed discriminant)
/// for [`near_pair`] to decide on `p` itself.
#[inline(always)]
fn factor_roots(alpha: f64, beta: f64, unit: f64, out: &mut Found) {
    let hb = 0.5 * alpha;
    let disc = diff_of_products(hb, 1.0, beta);
    if disc.abs() <= 1e-12 * (hb * hb).max(beta.abs()) {
        out.pairs.push(unit * -hb);
        out.pairs.push(unit * unit * disc);
        return;
    }
    quadratic(1.0, alpha, beta, unit, out);
}

/// Decides a near-double pair of `p` at the vertex `m` of a factor with
/// discriminant `disc`. Candidates: `m ± sqrt(disc)` from the factor, or,
/// when the factor says complex, the roots of the local model
/// `p(m) + p'(m) s + p''(m)/2 s²` (compensated value and slope). After the
/// polish they are kept if compensated Horner, with its error bound, shows
/// `p` with opposite signs between them and beyond them. Otherwise `m` is a
/// tangent root if [`Poly::touches_zero`] holds there, like every other
/// tangent.
fn near_pair(p: &Poly, m: f64, disc: f64, inside: impl Fn(f64) -> bool, out: &mut Roots) {
    let (s1, s2) = if disc >= 0.0 {
        (-disc.sqrt(), disc.sqrt())
    } else {
        let (v, d, _) = horner_compensated_with_derivative(p.coeffs(), m);
        let mut local = Found::default();
        quadratic(p.scaled_derivative(2).eval(m), d, v, 1.0, &mut local);
        match *local.roots {
            [a, b] => (a.min(b), a.max(b)),
            _ => (0.0, 0.0),
        }
    };
    // A near-double pair lies within ~1e-6 of `m` (relative); a local model
    // that says otherwise (a triple root flattens `p''`) is not one.
    let near = 1e-5 * m.abs();
    if s1 < s2 && s1.abs() <= near && s2.abs() <= near {
        let (a, b) = (polish_root_inline(p, m + s1), polish_root_inline(p, m + s2));
        if a < b && (a - m).abs() <= near && (b - m).abs() <= near {
            let (vi, bi) = p.eval_compensated(0.5 * (a + b));
            let (vo, bo) = p.eval_compensated(b + (b - a));
            if vi.abs() > bi && vo.abs() > bo && (vi < 0.0) != (vo < 0.0) {
                for x in [a, b] {
                    if inside(x) {
                        out.push(x);
                    }
                }
                return;
            }
        }
    }
    if inside(m) && p.touches_zero(m) {
        out.push(m);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve(p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
        let mut r = Roots::new();
        super::solve_into(p, t0, t1, mode, &mut r);
        r
    }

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
    fn cbrt_approx_is_close() {
        for x in [1e-300, 1e-20, 0.3, 1.0, 8.0, 12345.678, 1e200] {
            assert!((cbrt_approx(x) - x.cbrt()).abs() <= 1e-12 * x.cbrt(), "{x}");
        }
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

    #[test]
    fn first_candidate_is_backward_stable() {
        // The primary LDLᵀ candidate (d2 = b - a^2/4 - 2s, l3 = g / 2d2)
        // alone must reproduce the coefficients to a few ulps on ordinary
        // quartics; the other candidates are for cancellation only.
        let cases: [&[f64]; 4] = [
            &[1.0, 2.0, 3.0, 4.0],
            &[-1.5, -0.25, 0.5, 1.75],
            &[0.1, 0.7, -0.3, 0.9],
            &[-2.0, -1.0, 1.0, 2.0],
        ];
        for roots in cases {
            let p = Poly::from_roots(roots);
            let c = p.coeffs();
            let inv = 1.0 / c[4];
            let (a, b, cc, d) = (c[3] * inv, c[2] * inv, c[1] * inv, c[0] * inv);
            let s = largest_cubic_root(
                -0.5 * b,
                0.25 * a * cc - d,
                0.5 * b * d - 0.125 * (a * a * d + cc * cc),
            );
            let l1 = 0.5 * a;
            let d2 = b - l1 * l1 - 2.0 * s;
            let l3 = 0.5 * (cc - a * s) / d2;
            let w = (-d2).max(0.0).sqrt();
            let f = [l1 + w, s + w * l3, l1 - w, s - w * l3];
            let norm = a.abs() + b.abs() + cc.abs() + d.abs();
            let err = factor_error(&f, &[a, b, cc, d]) / norm;
            assert!(err <= 16.0 * UNIT_ROUNDOFF, "{roots:?}: {err:e}");
        }
    }
}
