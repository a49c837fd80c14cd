//! Closed-form solvers for degree 1 to 4.
//!
//! * Quadratic: the discriminant is computed with an fma-corrected product
//!   (Kahan), and the two roots as `q/a` and `c/q` with
//!   `q = -(b + sign(b) sqrt(disc))/2`, which never subtracts nearly equal
//!   numbers.
//! * Cubic: trigonometric form when there are three real roots, Cardano with
//!   the branch `A = -sign(R) cbrt(|R| + sqrt(R^2 - Q^3))` otherwise (no
//!   cancellation inside the cube root).
//! * Quartic: the LDLᵀ factorisation of Orellana & De Michele, in
//!   [`quartic`].
//!
//! Every real root in the interval gets one compensated Newton polish,
//! except those of a linear or quadratic polynomial solved whole, which
//! the formulas above already give to a few ulps.

use super::compensated::{compensated_body, polish_root_inline, polish_roots_inline};
use super::dispatch::cpu_dispatch;
use super::ordered::{clamp_unit, max_sel, sign_of};
use super::polynomial::{leading_term_significant, taylor_shifted_into, touches_zero_plain, BINOM};
use super::roots::sort_small;
use super::touch::push_extremum;
use super::{quartic, yuksel, Accepted, Poly, Roots, SolveMode};

/// A leading term below this fraction of the others on the interval (a
/// root far outside it) is dropped for the closed forms, which would
/// otherwise scale everything by that far root and lose the near ones; the
/// polish on the full polynomial restores the last digits.
pub(crate) const CLOSED_FORM_NEGLIGIBLE: f64 = 1e-6;

cpu_dispatch! {
    /// The closed forms use `mul_add` (Kahan's discriminant, the compensated
    /// Taylor shift) and the polish compensated Horner: with FMA each is one
    /// instruction instead of a library call. There is no explicit vector
    /// code: a four-lane AVX polish, an out-of-line call with lane packing,
    /// was measured no faster than the unrolled scalar lanes
    /// (`docs/benchmarks.md`), so the simpler code stays.
    pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) = solve_body["fma"];
}

#[inline(always)]
fn solve_body<const FMA: bool>(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    if p.degree() > 4 {
        return yuksel::solve_into(p, t0, t1, mode, out);
    }
    solve_coeffs(p.coeffs(), t0, t1, mode, out)
}

/// The closed-form solve of the conditioned `p` (degree 1 to 4,
/// coefficients constant term first) into `out`, before the interval-end
/// tests and `finalize`: [`solve_into`]'s body, and the
/// [fast path](super::fast_path)'s, which passes a fixed-size array (so
/// the loops here unroll).
#[inline(always)]
pub(crate) fn solve_coeffs(p: &[f64], t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    let n = p.len() - 1;
    let accepted = Accepted::new(t0, t1);
    // An exact root at 0 (a ray starting on the surface) is divided out
    // exactly; the formulas (and the centroid shift below) would return it
    // as ±1e-17.
    // (Plain loops here and below: the iterator adaptors were left as
    // out-of-line calls in this hot path.)
    let mut zeros = 0;
    while zeros < n && p[zeros] == 0.0 {
        zeros += 1;
    }
    if zeros > 0 && accepted.contains(0.0) {
        out.push(0.0);
    }
    // The closed forms solve q = p / x^zeros without the leading terms
    // that are negligible on the interval; the polish uses all of `p`.
    // A quadratic needs no trimming: its far root is `q/a` and its near
    // one `c/q`, neither scaled by the other.
    let x_max = max_sel(t0.abs(), t1.abs());
    let mut top = n;
    while top > zeros + 2
        && !leading_term_significant(&p[zeros..=top], x_max, CLOSED_FORM_NEGLIGIBLE)
    {
        top -= 1;
    }
    let q = &p[zeros..=top];
    if q.len() < 2 {
        return;
    }
    let mut r = Found::default();
    let h = if q.len() >= 4 { cluster_shift(q) } else { None };
    let ok = match h {
        // Solve q(h + s), formed by a compensated shift; x = h + s below.
        Some(h) => {
            let mut shifted = [0.0; 5];
            taylor_shifted_into(q, h, &mut shifted[..q.len()]);
            closed_form(&shifted[..q.len()], &mut r)
        }
        None => closed_form(q, &mut r),
    };
    if !ok {
        return yuksel::solve_into(&Poly::new(p), t0, t1, mode, out);
    }
    // A linear or quadratic `p` (never trimmed, see above) is solved to a
    // few ulps of the roots of its f64 coefficients (one rounded division;
    // Kahan's discriminant, an fma-exact product, then no cancellation),
    // which is all the polish could give: its roots are reported as
    // settled, unpolished (test
    // `unpolished_quadratic_is_within_ulps_of_the_exact_roots`). Decided on
    // the degree, which the fast path knows at compile time.
    if n <= 2 {
        r.settled = std::mem::take(&mut r.roots);
    }
    finish(p, h.unwrap_or(0.0), &r, t0, t1, mode, out);
}

/// Everything after a successful closed form on `p` (coefficients, constant
/// term first) or on `p(h + s)`: the candidates `h + s` inside the interval
/// are polished on `p` itself and pushed to `out` (`r.settled` unpolished),
/// tangent candidates and near-double pairs decided on `p` (shared by
/// [`solve_into`] and the fast path).
#[inline(always)]
pub(crate) fn finish(
    p: &[f64],
    h: f64,
    r: &Found,
    t0: f64,
    t1: f64,
    mode: SolveMode,
    out: &mut Roots,
) {
    let accepted = Accepted::new(t0, t1);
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
            if accepted.contains(h + s) {
                let x = polish_root_inline(p, h + s);
                if accepted.contains(x) {
                    out.push(x);
                    found = Some(found.map_or(h + s, |f: f64| f.max(h + s)));
                }
            }
        }
    } else {
        let mut xs = [0.0; 4];
        let mut n = 0;
        for &s in r.roots.iter() {
            xs[n] = h + s;
            n += accepted.contains(h + s) as usize;
        }
        polish_roots_inline(p, &mut xs, n);
        for &x in &xs[..n] {
            out.push(x);
        }
    }
    for &s in r.settled.iter() {
        if accepted.contains(h + s) {
            out.push(h + s);
        }
    }
    // Tangent candidates are judged on `p` itself: its rounding error, not
    // that of the better-conditioned shifted/scaled forms, is what decides
    // whether the minimum can be told apart from zero.
    for &s in r.tangents.iter() {
        if touches_zero_plain(p, h + s) {
            push_extremum(p, h + s, accepted, out);
        }
    }
    // Near-double pairs: two roots where `p` verifiably changes sign,
    // otherwise one tangent root by the same criterion as above.
    for pair in r.pairs.chunks_exact(2) {
        near_pair(p, h + pair[0], pair[1], accepted, out);
    }
}

/// Real roots, tangent candidates (vertices of quadratics with a slightly
/// negative discriminant) and near-double pairs found by the closed forms.
#[derive(Default)]
pub(crate) struct Found {
    pub roots: Few,
    /// Roots already accurate to what `p` defines, reported unpolished:
    /// a triple root from `p''` ([`quartic`]'s `near_triple`), on which
    /// Newton's method on `p` would only wander in the rounding noise, and
    /// the roots of a linear or quadratic `p` solved whole.
    pub settled: Few,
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

/// All real roots of `c` (degree 1 to 4, constant term first) by the
/// closed forms, unpolished; `false` if the quartic factorisation failed.
#[inline(always)]
fn closed_form(c: &[f64], r: &mut Found) -> bool {
    match c.len() - 1 {
        1 => r.roots.push(-c[0] / c[1]),
        2 => quadratic(c[2], c[1], c[0], 1.0, r),
        3 => cubic(c[3], c[2], c[1], c[0], r),
        4 => return quartic::factor(c, r),
        _ => {}
    }
    true
}

/// The centroid `h = -c_{n-1} / (n c_n)` of the roots when they cluster far
/// from the origin compared with their spread (a far eye: all four torus
/// roots near t = 200 within ±1). The closed forms would then work with
/// coefficients dominated by powers of `h` and lose `log10(h/spread)^k`
/// digits in cancellation; solving `p(h + s)`, whose coefficients come from
/// a compensated Taylor shift ([`taylor_shifted_into`]), avoids that. Detected by the
/// cancellation in the depressed polynomial's `s^{n-2}` coefficient
/// `b - (n-1) a^2 / (2n)` (monic `x^n + a x^{n-1} + b x^{n-2} + ...`).
#[inline(always)]
pub(crate) fn cluster_shift(c: &[f64]) -> Option<f64> {
    let n = c.len() - 1;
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

/// `a^2 - b c` accurate to a few ulps even under cancellation (Kahan's
/// fma trick: the rounding error of `b c` is recovered exactly).
#[inline(always)]
pub(crate) fn diff_of_products(a: f64, b: f64, c: f64) -> f64 {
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
        let q = -(hb + sign_of(hb) * disc.sqrt());
        if q == 0.0 {
            out.roots.push(0.0);
            return;
        }
        out.roots.push(unit * (q / a));
        out.roots.push(unit * (c / q));
    } else if -disc <= 1e-6 * max_sel(hb * hb, (a * c).abs()) {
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
        let mut gap = f64::INFINITY;
        for j in 0..n {
            if j != i {
                gap = gap.min((buf[i] - buf[j]).abs());
            }
        }
        gap
    };
    let mut best = 0;
    for i in 1..n {
        if isolation(i) > isolation(best) {
            best = i;
        }
    }
    let x1 = if n > 0 && buf[best].is_finite() {
        buf[best]
    } else {
        far_cubic_root(a)
    };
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

/// The root estimate of `x^3 + a x^2 + b x + c` when the invariants
/// overflowed (`a^3` or `Q^3` beyond f64: a leading coefficient below about
/// `1e-100` of the others): such a cubic is `x^2 (x + a)` plus terms that
/// matter only near 0, so its far root is `-a` to within `b / a`, which
/// the Newton steps and the deflation that follow then correct.
#[cold]
#[inline(never)]
fn far_cubic_root(a: f64) -> f64 {
    -a
}

/// Two Newton steps on `x^3 + a x^2 + b x + c` from `s`.
#[inline(always)]
fn newton_monic_cubic(a: f64, b: f64, c: f64, mut s: f64) -> f64 {
    for _ in 0..2 {
        let f = ((s + a) * s + b) * s + c;
        let d = (3.0 * s + 2.0 * a) * s + b;
        // f = 0 (an exact root, common on the `ends` suite) needs no test:
        // the step is then zero, and such a test would be a data-dependent,
        // often mispredicted branch. d = 0 makes the step non-finite.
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
        let v = r / (sq * q);
        let m = -2.0 * sq;
        // With θ = acos(v): cos(θ/3 ± 2π/3) = -cos(θ/3)/2 ∓ (√3/2)
        // sin(θ/3), with sin(θ/3) >= 0 for θ in [0, π]: one trisection
        // instead of three `cos` and an `acos`. The values only pick the
        // root that two Newton steps polish and the deflation uses
        // (`cubic`), where the trisection's 2e-8 do not matter.
        let (c, sn) = {
            let c = trisection_cos(clamp_unit(0.5 + 0.5 * v).sqrt());
            (c, max_sel(0.0, 1.0 - c * c).sqrt())
        };
        const HALF_SQRT3: f64 = 0.866_025_403_784_438_6;
        buf[0] = m * c - a3;
        buf[1] = m * (-0.5 * c - HALF_SQRT3 * sn) - a3;
        buf[2] = m * (-0.5 * c + HALF_SQRT3 * sn) - a3;
        3
    } else {
        // The seed of two Newton steps (`cubic`): the approximate cube
        // root suffices, and the exactly rounded one is a slow soft call.
        let big = -sign_of(r) * cbrt_approx(r.abs() + (r2 - q3).sqrt());
        let small = if big == 0.0 { 0.0 } else { q / big };
        buf[0] = (big + small) - a3;
        1
    }
}

/// `cos(acos(v) / 3)` for `v = 2 w^2 - 1`, `w` in `[0, 1]` (the largest
/// root of `4 t^3 - 3 t = v`, which the cubic and the quartic's resolvent
/// need), as `1/2 + w R(w)` with `R` a degree-7 Chebyshev fit: off by at
/// most `2e-8 w` (test `trisection_cos_is_close`). The form is analytic in
/// `w` on `[0, 1]` (the singularity of `acos` at `v = -1` becomes `w = 0`,
/// where the two larger roots of the cubic meet), and its error vanishes
/// with `w`, i.e. with the gap between those roots. Estrin's scheme: depth
/// four instead of Horner's eight: eight multiply-adds instead of libm's
/// `acos` and `cos`, each several times costlier, and every caller
/// polishes the root it seeds.
#[inline(always)]
pub(crate) fn trisection_cos(w: f64) -> f64 {
    const R: [f64; 8] = [
        0.577_350_248_675_943_9,
        -0.111_108_468_680_291,
        0.053_401_068_607_748_62,
        -0.032_434_059_756_689_55,
        0.020_737_759_703_571_793,
        -0.011_632_639_435_885_741,
        0.004_538_893_935_155_597_5,
        -0.000_852_814_424_028_479_1,
    ];
    let w2 = w * w;
    let lo = (R[0] + R[1] * w) + (R[2] + R[3] * w) * w2;
    let hi = (R[4] + R[5] * w) + (R[6] + R[7] * w) * w2;
    0.5 + w * (lo + hi * (w2 * w2))
}

/// Cube root of `x >= 0` to ~1e-12 relative: exponent-bit estimate plus
/// two Halley steps. Only seeds roots that two Newton steps polish next
/// (the resolvent's, the Cardano root of [`cubic`]), where libm's exactly
/// rounded (and several times slower) `cbrt` buys nothing.
#[inline(always)]
pub(crate) fn cbrt_approx(x: f64) -> f64 {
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

/// Decides a near-double pair of `p` at the vertex `m` of a factor with
/// discriminant `disc`. Candidates: the roots of the local model
/// `p(m) + p'(m) s + p''(m)/2 s²` (compensated value, slope), or, when
/// that model has no real roots, `m ± sqrt(disc)` from the factor. After
/// the polish they are kept if compensated Horner, with its error bound,
/// shows `p` with opposite signs between them and beyond them. Otherwise
/// `m` is a tangent root if [`Poly::touches_zero`] holds there, like every
/// other tangent. Inlined into the closed forms' FMA-compiled callers,
/// whose compensated evaluations it shares (compiled on its own it called
/// libm's `fma` and the feature dispatch on every evaluation).
///
/// The local model comes first because the factor's discriminant is only
/// as good as the factorisation's backward error, which [`quartic`]
/// accepts up to `1e-12` of the coefficients: for a pair `2δ` apart that
/// is an error of order `1e-12 / δ²` relative in `δ²` (a pair `7.3e-6`
/// apart came out `3.2e-6` apart). The polish cannot repair such a seed
/// from inside the pair: there Newton's step overshoots past the root to a
/// larger residual, which the polish refuses (it reads that as a point
/// outside Newton's basin). The model's value is compensated (error about
/// `u² Σ|c_i||m|^i`) and its cubic term is `δ/|m|` relative below the
/// others: a seed within a small fraction of `δ` of each root, from which
/// the polish converges.
#[inline(always)]
pub(crate) fn near_pair(p: &[f64], m: f64, disc: f64, accepted: Accepted, out: &mut Roots) {
    let (v, d, _) = compensated_body(p, m);
    // p''(m)/2 by Horner on the coefficients c_j C(j, 2).
    let half_second = (2..p.len())
        .rev()
        .fold(0.0, |acc, j| acc * m + p[j] * BINOM[j][2]);
    let mut local = Found::default();
    quadratic(half_second, d, v, 1.0, &mut local);
    let (s1, s2) = match *local.roots {
        [a, b] => (a.min(b), a.max(b)),
        _ if disc >= 0.0 => (-disc.sqrt(), disc.sqrt()),
        _ => (0.0, 0.0),
    };
    // A near-double pair lies within ~1e-6 of `m` (relative); a local model
    // that says otherwise (a triple root flattens `p''`) is not one.
    let near = 1e-5 * m.abs();
    if s1 < s2 && s1.abs() <= near && s2.abs() <= near {
        // Both candidates in one four-lane polish (same bits as two).
        let mut xs = [m + s1, m + s2, 0.0, 0.0];
        polish_roots_inline(p, &mut xs, 2);
        let [a, b, _, _] = xs;
        if a < b && (a - m).abs() <= near && (b - m).abs() <= near {
            let (vi, _, bi) = compensated_body(p, 0.5 * (a + b));
            let (vo, _, bo) = compensated_body(p, b + (b - a));
            if vi.abs() > bi && vo.abs() > bo && (vi < 0.0) != (vo < 0.0) {
                for x in [a, b] {
                    if accepted.contains(x) {
                        out.push(x);
                    }
                }
                return;
            }
        }
    }
    if touches_zero_plain(p, m) {
        push_extremum(p, m, accepted, out);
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
    fn trisection_cos_is_close() {
        for i in 0..=10_000 {
            let w = i as f64 / 10_000.0;
            let exact = ((2.0 * w * w - 1.0).clamp(-1.0, 1.0).acos() / 3.0).cos();
            let err = (trisection_cos(w) - exact).abs();
            assert!(err <= 2.1e-8 * w + 4.0 * f64::EPSILON, "{w}: {err:e}");
        }
    }

    #[test]
    fn cbrt_approx_is_close() {
        for x in [1e-300, 1e-20, 0.3, 1.0, 8.0, 12345.678, 1e200] {
            assert!((cbrt_approx(x) - x.cbrt()).abs() <= 1e-12 * x.cbrt(), "{x}");
        }
    }

    #[test]
    fn unpolished_quadratic_is_within_ulps_of_the_exact_roots() {
        // A quadratic solved whole skips the polish (`solve_coeffs`): its
        // roots must be within a few ulps of the exact roots of the f64
        // coefficients (double-double reference), close pairs and widely
        // spread roots included, for which Newton could not do better.
        use crate::bench::suites::{reference_roots_dd, Rng};
        use crate::poly::DoubleDouble;
        let mut rng = Rng::new(5);
        let mut checked = 0;
        for i in 0..4000 {
            let r1 = rng.range(0.1, 10.0) * if rng.unit() < 0.5 { -1.0 } else { 1.0 };
            let r2 = match i % 4 {
                0 => rng.range(-10.0, 10.0),
                1 => r1 * (1.0 + rng.range(1e-7, 1e-4)),
                2 => r1 * 10f64.powf(rng.range(-8.0, 8.0)),
                _ => -r1 * (1.0 + rng.range(-1e-3, 1e-3)),
            };
            let a = rng.range(0.5, 4.0);
            let c = [a * r1 * r2, -a * (r1 + r2), a];
            let exact: Vec<DoubleDouble> = c.iter().map(|&v| DoubleDouble::from(v)).collect();
            let mut reference = reference_roots_dd(&exact, -1e9, 1e9);
            reference.sort_by(f64::total_cmp);
            let got =
                crate::poly::Solver::Analytic.solve(&Poly::new(&c), -1e9, 1e9, SolveMode::All);
            if reference.len() != 2 {
                continue; // a pair the rounding made complex or double
            }
            assert_eq!(got.len(), 2, "{c:?}: {:?} vs {reference:?}", &got[..]);
            for (x, r) in got.iter().zip(&reference) {
                assert!(
                    (x - r).abs() <= 8.0 * f64::EPSILON * r.abs(),
                    "{c:?}: {:?} vs {reference:?}",
                    &got[..]
                );
            }
            checked += 1;
        }
        assert!(checked > 3500, "{checked}");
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
