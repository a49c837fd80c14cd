//! Quartics: the closed form of Orellana & De Michele (ACM TOMS Alg. 1010)
//! and the no-root certificate.
//!
//! * Factorisation: the quartic is written as a quadratic form in
//!   `(x^2, x, 1)` whose matrix has a free parameter `s`; choosing `s` as
//!   the largest root of the resolvent cubic makes the matrix singular with
//!   a non-positive middle pivot `d2` of its LDLᵀ decomposition, so
//!   `p = (x^2 + l1 x + s)^2 - (-d2)(x + l3)^2` factors over the reals. As
//!   in the paper, `d2` and `l3` are formed by several algebraically equal
//!   expressions and the candidate factorisation that best reproduces the
//!   coefficients wins; it is then refined by Newton's method on the four
//!   equations `(α1, β1, α2, β2) -> (a, b, c, d)`, which restores backward
//!   stability where the resolvent root lost digits. This is not textbook
//!   Ferrari: no square root of a cancelling difference is ever used as-is.
//! * Resolvent: in `z = 6s - b` the resolvent is `z^3 - 3 I z + J` with the
//!   quartic's invariants, so its largest root needs one square root and
//!   the trisection `cos(acos(v)/3)` by a polynomial
//!   ([`analytic::trisection_cos`]) instead of libm's `acos` and `cos`,
//!   then one Halley step.
//! * No-root certificate: a ray that misses a torus gives a quartic without
//!   real roots; [`quartic_has_no_real_root`] proves that from the
//!   discriminant and two sign invariants, with rigorous rounding bounds,
//!   for a fraction of the closed form's cost.

use super::analytic::{self, cbrt_approx, diff_of_products, quadratic, Found};
use super::ordered::{clamp_unit, max_sel, sign_of};
use crate::math::float::gamma;
use crate::math::float::UNIT_ROUNDOFF;

/// True only if the polynomial with coefficients `c` (constant term first)
/// provably has no real root, by a test far cheaper than solving: for
/// quartics [`quartic_has_no_real_root`] (other degrees: `false`).
/// [`super::Solver::solve`] asks this first for `Analytic` and `Auto` (the
/// [fast path](super::fast_path) too), so a certified miss also skips the
/// interval-end tests.
#[inline(always)]
pub fn certainly_rootless(c: &[f64]) -> bool {
    // c0 = 0: x = 0 is a root (and the ends test reports it).
    c.len() == 5 && c[0] != 0.0 && quartic_has_no_real_root(c)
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

/// Largest root of the resolvent cubic
/// `s^3 - (b/2) s^2 + (ac/4 - d) s + (bd/2 - (a^2 d + c^2)/8)` of the monic
/// `x^4 + a x^3 + b x^2 + c x + d` (the determinant of the quadratic form's
/// matrix). In `z = 6s - b` it reads `z^3 - 3 I z + J` with the quartic's
/// invariants `I = 12d - 3ac + b^2`, `J = 72bd + 9abc - 27c^2 - 27a^2 d -
/// 2b^3`: three real roots when `4 I^3 > J^2`, the largest
/// `2 sqrt(I) cos(acos(v)/3)` with `v = -J / (2 I^(3/2))`; otherwise one,
/// `u + I/u` with `u^3 = -(J + sign(J) sqrt(J^2 - 4 I^3))/2` (Cardano,
/// without cancellation). The trigonometric seed is good to `2e-8`
/// relative (to the gap of a nearly double root), the Cardano one to the
/// cube root's `1e-12`; one Halley step on the cubic itself (cubic
/// convergence) gives the last digits — what the factorisation needs.
#[inline(always)]
fn resolvent_root(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let i = 12.0 * d - 3.0 * a * c + b * b;
    let j = (72.0 * d - 2.0 * b * b) * b + 9.0 * a * b * c - 27.0 * (c * c + a * a * d);
    let (i3, j2) = (4.0 * i * i * i, j * j);
    let disc = i3 - j2;
    // A double root of the resolvent (a quartic with a double root, or
    // symmetric pairs) has disc = 0 up to rounding, and Cardano's one root
    // would then be the simple one, which need not be the largest: within
    // 1e-12 of its terms the trigonometric form decides (v clamped).
    let z = if i > 0.0 && disc >= -1e-12 * (i3 + j2) {
        let si = i.sqrt();
        let v = -j / (2.0 * i * si);
        let w = clamp_unit(0.5 + 0.5 * v).sqrt();
        2.0 * si * analytic::trisection_cos(w)
    } else {
        let u = -sign_of(j) * cbrt_approx(0.5 * (j.abs() + (-disc).sqrt()));
        if u == 0.0 {
            0.0
        } else {
            u + i / u
        }
    };
    let s = (z + b) * (1.0 / 6.0);
    // Halley on f(s) = s^3 + e2 s^2 + e1 s + e0.
    let (e2, e1, e0) = (
        -0.5 * b,
        0.25 * a * c - d,
        0.5 * b * d - 0.125 * (a * a * d + c * c),
    );
    let f = ((s + e2) * s + e1) * s + e0;
    let f1 = (3.0 * s + 2.0 * e2) * s + e1;
    let f2 = 6.0 * s + 2.0 * e2;
    let den = 2.0 * f1 * f1 - f * f2;
    let sn = s - 2.0 * f * f1 / den;
    if sn.is_finite() {
        sn
    } else {
        s
    }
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
    let finite =
        out[0].is_finite() && out[1].is_finite() && out[2].is_finite() && out[3].is_finite();
    finite.then_some(out)
}

/// Largest backward error (norm-wise, on the scaled monic coefficients) of
/// an accepted factorisation. Above it the refinement has failed — the two
/// factors (nearly) share a root, e.g. a triple root or a tight cluster,
/// and the Jacobian is singular — and the solve falls back to `Yuksel`.
/// Every root is polished on `p` afterwards and near pairs are decided on
/// `p`, so the factors need not be exact: 1e-14 sent 5.6 % of the triple
/// and 4 % of the 1e-8-cluster quartics to the fallback (at about 2 µs
/// each); 1e-12 sends far fewer, with no miss or spurious root on any
/// suite, the stress suite passing and the p99 errors unchanged (session
/// 3 measurement, `docs/benchmarks.md`).
const FACTOR_TOL: f64 = 1e-12;

/// Real roots of the quartic `c` (constant term first) into `out`, unpolished;
/// `false` if the factorisation could not be made backward stable (see
/// [`FACTOR_TOL`]).
#[inline(always)]
pub(crate) fn factor(c: &[f64], out: &mut Found) -> bool {
    let inv = 1.0 / c[4];
    let (a, b, cc, d) = (c[3] * inv, c[2] * inv, c[1] * inv, c[0] * inv);
    // Scale x = k y with k a power of two near the Fujiwara root bound, so
    // the monic coefficients are O(1): no overflow in the resolvent (which
    // has terms like a^2 d) and no loss in the Newton refinement.
    // k = 2^max(e(a), e(b)/2, e(c)/3, e(d)/4) from the exponent bits: no
    // cbrt/log2 calls, and scaling by k is exact. ceil(e/n) by shifts and
    // a constant division; a zero or subnormal coefficient has e = -1022,
    // which bounds nothing (d != 0 here: an exact zero root is divided out
    // before the closed form).
    let ex = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i32 - 1022;
    let kexp = ex(a)
        .max((ex(b) + 1) >> 1)
        .max(-((-ex(cc)).div_euclid(3)))
        .max((ex(d) + 3) >> 2);
    let k = f64::from_bits(((kexp.clamp(-1022, 1023) + 1023) as u64) << 52);
    let ik = f64::from_bits(((1023 - kexp.clamp(-1022, 1023)) as u64) << 52);
    let (ik2, ik3) = (ik * ik, ik * ik * ik);
    let (a, b, cc, d) = (a * ik, b * ik2, cc * ik3, d * ik2 * ik2);
    let kq = [a, b, cc, d];

    let s = resolvent_root(a, b, cc, d);
    // Matching p = (x^2 + l1 x + s)^2 + d2 (x + l3)^2 term by term:
    // x^3: l1 = a/2; x^2: d2 = b - l1^2 - 2s; x: 2 d2 l3 = c - a s;
    // 1: d2 l3^2 = d - s^2. `e` is `b - l1^2`, not `b - l1 a`: with the
    // latter the first two candidates are never backward stable and every
    // solve pays for all three plus the selection (test
    // `first_candidate_is_backward_stable` below).
    let l1 = 0.5 * a;
    let e = b - l1 * l1;
    let g = cc - a * s; // = 2 d2 l3
    let h = d - s * s; // = d2 l3^2
                       // Candidates in order of how often they win; the first that is
                       // backward stable to a few ulps ends the search, and each is formed
                       // only if the previous ones were not (their divisions and square roots
                       // are most of the cost).
    let good = 8.0 * UNIT_ROUNDOFF;
    // (A nested function rather than a closure, so that it inlines into
    // the FMA-compiled caller.)
    #[inline(always)]
    fn candidate(l1: f64, s: f64, d: f64, kq: &[f64; 4], d2: f64, l3: f64) -> (Factors, f64) {
        if !(d2.is_finite() && l3.is_finite()) {
            return ([0.0; 4], f64::INFINITY);
        }
        let w = max_sel(0.0, -d2).sqrt();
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
        (f, factor_error(&f, kq))
    }
    let candidate = |d2: f64, l3: f64| candidate(l1, s, d, &kq, d2, l3);
    let mut best: Factors = [l1, s, l1, s];
    let mut best_err = f64::INFINITY;
    let mut keep = |(f, err): (Factors, f64), best_err: &mut f64| {
        if err < *best_err {
            *best_err = err;
            best = f;
        }
    };
    let d2 = e - 2.0 * s;
    if d2 != 0.0 {
        keep(candidate(d2, 0.5 * g / d2), &mut best_err);
        if best_err > good {
            keep(
                candidate(d2, -sign_of(g) * max_sel(0.0, h / d2).sqrt()),
                &mut best_err,
            );
        }
    }
    if h != 0.0 && g != 0.0 && best_err > good {
        keep(candidate(0.25 * g * g / h, 2.0 * h / g), &mut best_err);
    }
    // d2 == 0 (e.g. biquadratics): p = (x^2 + l1 x + s)^2 - (s^2 - d).
    if best_err > good {
        let w = max_sel(0.0, -h).sqrt();
        let f = [l1, s + w, l1, s - w];
        keep((f, factor_error(&f, &kq)), &mut best_err);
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
        return near_triple(&kq, k, out);
    }
    factor_roots(best[0], best[1], k, out);
    let first = out.roots.len();
    factor_roots(best[2], best[3], k, out);
    pair_across_factors(out, first);
    true
}

/// Largest backward error (norm-wise, scaled monic coefficients) of the
/// model `(x - r)^3 (x - s)` accepted by [`near_triple`]. Three roots
/// spread by `δ` (relative) perturb the model's coefficients by about
/// `δ^2`, while f64 coefficients cannot resolve a spread below about
/// `u^(1/3) ≈ 6e-6` (the cube root of their rounding); `1e-10` accepts
/// spreads up to about `1e-5`, which the f64 polynomial cannot tell from a
/// triple root, and rejects the `1e-4` clusters, whose roots it can tell
/// apart (they go to `Yuksel`).
const TRIPLE_TOL: f64 = 1e-10;

/// The real roots of a quartic whose factorisation failed because it has a
/// (near-)triple root, or `false`. Such a quartic has both invariants
/// `I`, `J` near zero, so the resolvent has a triple root known only to
/// about `u^(1/3)`, and the factors share a root (a singular refinement):
/// that is why [`factor`] fails on such quartics (a tenth of the `triple`
/// suite). A triple
/// root `r` of `p` is a simple root of `p''` (for `(x-r)^3 (x-s)`,
/// `p'' = 6 (x-r)(2x - r - s)`), so it is computed to full precision as the
/// root of `p''/2 = 6x^2 + 3ax + b` where `p'` is smaller; the fourth root
/// `s` from the sum (`-a - 3r`) or the product (`d / r^3`) of the roots,
/// whichever reproduces the coefficients better. The model is accepted only
/// if it reproduces them to [`TRIPLE_TOL`]; `r` is then reported once,
/// unpolished (a root of odd multiplicity: `p` changes sign there whichever
/// way rounding split it; Newton on `p` would wander in the noise), and `s`
/// as a simple root that the caller polishes on `p`.
/// Before, these quartics went to `Yuksel` at about 8600 instructions each.
#[inline(always)]
fn near_triple(kq: &[f64; 4], unit: f64, out: &mut Found) -> bool {
    let [a, b, c, d] = *kq;
    let mut second = Found::default();
    quadratic(6.0, 3.0 * a, b, 1.0, &mut second);
    let dp = |x: f64| ((4.0 * x + 3.0 * a) * x + 2.0 * b) * x + c;
    let r = match *second.roots {
        [x, y] => {
            if dp(x).abs() <= dp(y).abs() {
                x
            } else {
                y
            }
        }
        // p'' without two real roots: no triple root.
        _ => return false,
    };
    // (x-r)^3 (x-s) = (x^2 - 2r x + r^2)(x^2 - (r+s) x + r s), measured
    // like any factorisation (`factor_error`: infinite if not finite).
    let model_error = |s: f64| factor_error(&[-2.0 * r, r * r, -(r + s), r * s], kq);
    let by_sum = -a - 3.0 * r;
    let r3 = r * r * r;
    let by_product = if r3 != 0.0 { d / r3 } else { by_sum };
    let (e_sum, e_product) = (model_error(by_sum), model_error(by_product));
    let (s, err) = if e_sum <= e_product {
        (by_sum, e_sum)
    } else {
        (by_product, e_product)
    };
    if err > TRIPLE_TOL {
        return false;
    }
    out.settled.push(unit * r);
    out.roots.push(unit * s);
    true
}

/// Turns two real roots from different factors (`out.roots[..first]` and
/// `[first..]`) that are as close as a near-double pair (`2e-6` relative,
/// the gap of [`factor_roots`]' test) into such a pair. The largest
/// resolvent root pairs the quartic's roots as `(r1 r2 + r3 r4) / 2`; for a
/// double root `r2 = r3` two pairings give the same value, the resolvent
/// root is double and known only to about `sqrt(u)`, and the factorisation
/// may split the double root across the factors, as two real roots
/// `~1e-9` apart that the quartic need not have (the f64 coefficients
/// often make it a complex pair). [`analytic::near_pair`] decides such
/// pairs on `p` itself.
#[inline(always)]
fn pair_across_factors(out: &mut Found, first: usize) {
    let n = out.roots.len();
    if first == 0 || first == n {
        return;
    }
    let r = out.roots;
    let mut paired = [false; 4];
    for i in 0..first {
        for j in first..n {
            let (x, y) = (r[i], r[j]);
            if !paired[j] && (x - y).abs() <= 2e-6 * max_sel(x.abs(), y.abs()) {
                paired[i] = true;
                paired[j] = true;
                let half = 0.5 * (y - x);
                out.pairs.push(0.5 * (x + y));
                out.pairs.push(half * half);
                break;
            }
        }
    }
    if paired != [false; 4] {
        out.roots = Default::default();
        for i in 0..n {
            if !paired[i] {
                out.roots.push(r[i]);
            }
        }
    }
}

/// Roots of the quartic's factor `x^2 + α x + β` (times `unit`). A factor
/// whose discriminant is tiny against its terms (`1e-12`, either sign: a
/// root gap below ~2e-6 relative) is a near-double pair, and the sign of
/// such a discriminant can be within the factorisation's backward error:
/// the quartic may have two close real roots there or a complex pair (a
/// tangent). Such pairs go to `out.pairs` as (vertex, signed discriminant)
/// for [`analytic::near_pair`] to decide on `p` itself.
#[inline(always)]
fn factor_roots(alpha: f64, beta: f64, unit: f64, out: &mut Found) {
    let hb = 0.5 * alpha;
    let disc = diff_of_products(hb, 1.0, beta);
    if disc.abs() <= 1e-12 * max_sel(hb * hb, beta.abs()) {
        out.pairs.push(unit * -hb);
        out.pairs.push(unit * unit * disc);
        return;
    }
    quadratic(1.0, alpha, beta, unit, out);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::{Poly, SolveMode, Solver};

    #[test]
    fn triple_roots_take_the_second_derivative_not_the_fallback() {
        for (r, s) in [(0.3, -2.0), (-1.7, 0.4), (2.5, 2.6), (1e-3, 50.0)] {
            let p = Poly::from_roots(&[r, r, r, s]);
            // The model fits, and gives r to far better than the u^(1/3)
            // a triple root of the f64 coefficients is defined to.
            let mut found = Found::default();
            assert!(near_triple_of(&p, &mut found), "{r} {s}");
            assert!(
                (found.settled[0] - r).abs() <= 1e-12 * r.abs().max(1.0),
                "{r}: {:?}",
                &found.settled[..]
            );
            assert!(
                (found.roots[0] - s).abs() <= 1e-9 * s.abs().max(1.0),
                "{s}: {:?}",
                &found.roots[..]
            );
            // Whichever path the solve takes (the factorisation succeeds on
            // many triple roots, splitting them as rounding does), `s` is
            // found once, and one to three roots lie within the triple
            // root's u^(1/3) noise (a sign change, and extrema that touch
            // zero within the error bound are reported as tangents, as by
            // every solver here: (x-0.3)^3 (x+2) gives two with each).
            let got = Solver::Analytic.solve(&p, -100.0, 100.0, SolveMode::All);
            // (1e-4: the `triple` suite's tolerance; with `s` near `r` the noise
            // grows, 2.5 comes out as 2.50004.)
            let near = |x: f64, y: f64| (x - y).abs() <= 1e-4 * y.abs().max(1.0);
            assert!(
                got.iter().all(|&g| near(g, r) || near(g, s)),
                "{r} {s}: {:?}",
                &got[..]
            );
            assert_eq!(
                got.iter().filter(|&&g| near(g, s)).count(),
                1,
                "{r} {s}: {:?}",
                &got[..]
            );
            let at_r = got.iter().filter(|&&g| near(g, r)).count();
            assert!((1..=3).contains(&at_r), "{r} {s}: {:?}", &got[..]);
        }
        // Three roots 1e-4 apart are resolvable in f64: not a triple root,
        // all four are reported.
        let p = Poly::from_roots(&[0.3, 0.3001, 0.3002, -2.0]);
        let mut found = Found::default();
        assert!(!near_triple_of(&p, &mut found));
        let got = Solver::Analytic.solve(&p, -10.0, 10.0, SolveMode::All);
        assert_eq!(got.len(), 4, "{:?}", &got[..]);
    }

    /// `near_triple` on the scaled monic form, as `factor` calls it (no
    /// scaling needed for these O(1) roots).
    fn near_triple_of(p: &Poly, out: &mut Found) -> bool {
        let c = p.coeffs();
        let kq = [c[3] / c[4], c[2] / c[4], c[1] / c[4], c[0] / c[4]];
        near_triple(&kq, 1.0, out)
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
            let s = resolvent_root(a, b, cc, d);
            let l1 = 0.5 * a;
            let d2 = b - l1 * l1 - 2.0 * s;
            let l3 = 0.5 * (cc - a * s) / d2;
            let w = max_sel(0.0, -d2).sqrt();
            let f = [l1 + w, s + w * l3, l1 - w, s - w * l3];
            let norm = a.abs() + b.abs() + cc.abs() + d.abs();
            let err = factor_error(&f, &[a, b, cc, d]) / norm;
            assert!(err <= 16.0 * UNIT_ROUNDOFF, "{roots:?}: {err:e}");
        }
    }

    #[test]
    fn resolvent_root_is_the_largest_root() {
        // Quartics with four, two and no real roots, a double root and a
        // biquadratic: the resolvent root must be the largest root of the
        // cubic to near rounding, checked by a sign change of the cubic
        // just above and below it and no sign change further up.
        let quartics: [[f64; 4]; 6] = [
            [-10.0, 35.0, -50.0, 24.0],
            [0.3, -1.7, 0.45, 0.2],
            [0.0, 2.0, 0.0, 1.0],
            [-2.0, 1.0 + 0.25, -0.5, 0.0625],
            [0.0, -5.0, 0.0, 4.0],
            [1e-3, 7.0, -2e-3, 0.5],
        ];
        for [a, b, c, d] in quartics {
            let s = resolvent_root(a, b, c, d);
            let f = |x: f64| {
                ((x - 0.5 * b) * x + (0.25 * a * c - d)) * x
                    + (0.5 * b * d - 0.125 * (a * a * d + c * c))
            };
            let h = 1e-9 * (1.0 + s.abs());
            assert!(
                f(s + h) >= 0.0 && f(s - h) <= 0.0 || f(s).abs() < 1e-13,
                "{a} {b} {c} {d}: {s}"
            );
            for k in 1..50 {
                assert!(
                    f(s + h + k as f64 * 0.1 * (1.0 + s.abs())) > 0.0,
                    "{a} {b} {c} {d}: {s}"
                );
            }
        }
    }
}
