//! The fixed-capacity univariate polynomial [`Poly`].
//!
//! Hot loops use `a * x + b`, not `f64::mul_add`: without `+fma` in the
//! target features (the default x86-64 baseline) `mul_add` is a libm call,
//! several times slower than the two instructions. The error bounds below
//! assume unfused operations. Only the error-free transformations in
//! `compensated.rs` require a true fma.

use super::compensated::{
    dd_mul_conjugate_pair, dd_mul_linear, horner_compensated, two_prod, two_sum, DoubleDouble,
};
use super::ordered::max_sel;
use super::touch::zero_within_rounding;
use super::wide_range::WideTerms;
use crate::math::float::{gamma, UNIT_ROUNDOFF};

/// Highest degree a [`Poly`] can hold.
pub const MAX_DEGREE: usize = 16;

/// How many plain-Horner error bounds `|p(x)|` may be for `x` to be a
/// candidate of the tangent and end rule ([`super::touch`]): with 2 the
/// plain test admits every point the rule accepts (`2 u Σ` plus the
/// evaluation errors), so it can stand in front of the rule as a cheap
/// filter.
const TANGENT_SLACK: f64 = 2.0;

/// Binomial coefficients `BINOM[i][k] = C(i, k)` for `i <= MAX_DEGREE`
/// (exact in f64).
pub(crate) const BINOM: [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1] = {
    let mut t = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
    let mut i = 0;
    while i <= MAX_DEGREE {
        t[i][0] = 1.0;
        let mut k = 1;
        while k <= i {
            t[i][k] = t[i - 1][k - 1] + if k < i { t[i - 1][k] } else { 0.0 };
            k += 1;
        }
        i += 1;
    }
    t
};

/// A real polynomial of degree at most [`MAX_DEGREE`], stored inline
/// (`[f64; 17]` plus the degree), so solving never touches the heap.
///
/// Invariant: `c[degree] != 0` unless the polynomial is zero (degree 0,
/// `c[0] == 0`); coefficients above `degree` are zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Poly {
    c: [f64; MAX_DEGREE + 1],
    degree: usize,
}

impl Default for Poly {
    fn default() -> Self {
        Poly::zero()
    }
}

impl Poly {
    pub const fn zero() -> Self {
        Poly {
            c: [0.0; MAX_DEGREE + 1],
            degree: 0,
        }
    }

    /// Builds a polynomial from coefficients, constant term first; exactly
    /// zero leading coefficients are dropped.
    ///
    /// # Panics
    /// If more than `MAX_DEGREE + 1` coefficients are given; see
    /// [`Poly::try_new`].
    #[inline]
    pub fn new(coeffs: &[f64]) -> Self {
        // Filled in place, not unwrapped from `try_new`: moving the 144-byte
        // value out of the `Option` compiles to a `memcpy` call per ray
        // polynomial.
        let mut p = Poly::zero();
        assert!(p.set_coeffs(coeffs), "polynomial degree exceeds MAX_DEGREE");
        p
    }

    /// Like [`Poly::new`] but returns `None` when the degree is too high
    /// (after dropping exactly zero leading coefficients).
    #[inline]
    pub fn try_new(coeffs: &[f64]) -> Option<Self> {
        let mut p = Poly::zero();
        p.set_coeffs(coeffs).then_some(p)
    }

    /// Sets the zero polynomial `self` to `coeffs`; `false` (and `self`
    /// unchanged) if the degree is too high.
    #[inline(always)]
    fn set_coeffs(&mut self, coeffs: &[f64]) -> bool {
        let mut n = coeffs.len();
        while n > 0 && coeffs[n - 1] == 0.0 {
            n -= 1;
        }
        if n > MAX_DEGREE + 1 {
            return false;
        }
        // All of `coeffs` by selects: its length is known where this
        // inlines, so the copy is a few moves, where copying `..n` or
        // resetting the dropped leading zeros (possibly -0) with `fill`
        // compiles to a `memcpy` or `memset` call per ray polynomial.
        // Trailing zeros beyond the 17 slots are allowed.
        let m = coeffs.len().min(MAX_DEGREE + 1);
        for (i, (c, &v)) in self.c.iter_mut().zip(&coeffs[..m]).enumerate() {
            *c = if i < n { v } else { 0.0 };
        }
        self.degree = n.saturating_sub(1);
        true
    }

    /// The monic polynomial with the given real roots (repeated entries give
    /// multiple roots). The product is formed in double-double and rounded
    /// once, so each coefficient is correctly rounded up to ~1e-32 and the
    /// roots are "known by construction" to the accuracy the f64 coefficients
    /// allow.
    pub fn from_roots(roots: &[f64]) -> Self {
        Self::from_roots_and_pairs(roots, &[])
    }

    /// Like [`Poly::from_roots`] with additional complex-conjugate root pairs
    /// `re ± i im`, given as `(re, im)`.
    ///
    /// # Panics
    /// If the resulting degree exceeds [`MAX_DEGREE`].
    pub fn from_roots_and_pairs(roots: &[f64], pairs: &[(f64, f64)]) -> Self {
        let n = roots.len() + 2 * pairs.len();
        assert!(n <= MAX_DEGREE, "too many roots for a Poly");
        let mut c = [DoubleDouble::ZERO; MAX_DEGREE + 1];
        c[0] = DoubleDouble::ONE;
        let mut deg = 0;
        for &r in roots {
            dd_mul_linear(&mut c, deg, DoubleDouble::new(r));
            deg += 1;
        }
        for &(re, im) in pairs {
            dd_mul_conjugate_pair(&mut c, deg, re, im);
            deg += 2;
        }
        Self::from_dd(&c[..=deg])
    }

    /// Rounds double-double coefficients to a `Poly`.
    pub(crate) fn from_dd(c: &[DoubleDouble]) -> Self {
        let mut out = [0.0; MAX_DEGREE + 1];
        for (o, v) in out.iter_mut().zip(c) {
            *o = v.to_f64();
        }
        Poly::new(&out[..c.len()])
    }

    /// The coefficients `c[0..=degree]`, constant term first.
    #[inline(always)]
    pub fn coeffs(&self) -> &[f64] {
        &self.c[..=self.degree]
    }

    #[inline(always)]
    pub fn degree(&self) -> usize {
        self.degree
    }

    #[inline(always)]
    pub fn leading(&self) -> f64 {
        self.c[self.degree]
    }

    pub fn is_zero(&self) -> bool {
        self.degree == 0 && self.c[0] == 0.0
    }

    pub fn is_finite(&self) -> bool {
        self.coeffs().iter().all(|c| c.is_finite())
    }

    /// Horner evaluation.
    #[inline(always)]
    pub fn eval(&self, x: f64) -> f64 {
        horner(self.coeffs(), x)
    }

    /// `(p(x), p'(x))` in one Horner pass.
    #[inline(always)]
    pub fn eval_with_derivative(&self, x: f64) -> (f64, f64) {
        let c = self.coeffs();
        let mut s = c[self.degree];
        let mut d = 0.0f64;
        for &a in c[..self.degree].iter().rev() {
            d = d * x + s;
            s = s * x + a;
        }
        (s, d)
    }

    /// `(p(x), p'(x), bound)` where `bound` is the Horner error bound of
    /// `p(x)` (see [`Poly::eval_with_bound`]): iterations stop once `|p|`
    /// is below it, since the computed sign is noise from there on.
    #[inline(always)]
    pub fn eval_with_derivative_and_bound(&self, x: f64) -> (f64, f64, f64) {
        let c = self.coeffs();
        let ax = x.abs();
        let mut s = c[self.degree];
        let mut d = 0.0f64;
        let mut m = s.abs();
        for &a in c[..self.degree].iter().rev() {
            d = d * x + s;
            s = s * x + a;
            m = m * ax + a.abs();
        }
        (s, d, gamma(2 * self.degree.max(1)) * m)
    }

    /// Plain Horner value together with its a-priori error bound
    /// `gamma(2n) * sum |c_i| |x|^i` (Higham, eq. 5.3).
    #[inline]
    pub fn eval_with_bound(&self, x: f64) -> (f64, f64) {
        eval_with_bound(self.coeffs(), x)
    }

    /// Compensated Horner: `(value, error_bound)`, as accurate as Horner in
    /// double-double. See [`horner_compensated`].
    pub fn eval_compensated(&self, x: f64) -> (f64, f64) {
        horner_compensated(self.coeffs(), x)
    }

    /// True if `x` is a root of `p` within the rounding of its coefficients
    /// (`|p(x)| <= 2 u Σ|c_i||x|^i`, `p` in compensated arithmetic: the rule
    /// of [`super::touch`]). The single criterion all solvers use at interval
    /// ends and at extrema that show no sign change.
    pub fn touches_zero(&self, x: f64) -> bool {
        touches_zero(self.coeffs(), x)
    }

    /// [`Poly::touches_zero`] at two points, in one interleaved Horner
    /// pass (the solvers' interval-end test: half the latency of two).
    #[inline]
    pub fn touches_zero_at(&self, x0: f64, x1: f64) -> (bool, bool) {
        touches_zero_at(self.coeffs(), x0, x1)
    }

    pub fn derivative(&self) -> Poly {
        let mut d = Poly::zero();
        if self.degree == 0 {
            return d;
        }
        derivative_into(self.coeffs(), &mut d.c);
        d.degree = self.degree - 1;
        d
    }

    /// Sum of two polynomials (the degree drops if leading terms cancel).
    pub fn add(&self, other: &Poly) -> Poly {
        let mut c = [0.0; MAX_DEGREE + 1];
        for (i, v) in c.iter_mut().enumerate() {
            *v = self.c[i] + other.c[i];
        }
        Poly::new(&c)
    }

    /// Product, or `None` if the degree would exceed [`MAX_DEGREE`].
    pub fn mul(&self, other: &Poly) -> Option<Poly> {
        if self.is_zero() || other.is_zero() {
            return Some(Poly::zero());
        }
        let deg = self.degree + other.degree;
        if deg > MAX_DEGREE {
            return None;
        }
        let mut c = [0.0; MAX_DEGREE + 1];
        for i in 0..=self.degree {
            for j in 0..=other.degree {
                c[i + j] = self.c[i].mul_add(other.c[j], c[i + j]);
            }
        }
        Some(Poly::new(&c[..=deg]))
    }

    /// Multiplies every coefficient by `k` (same roots).
    pub fn scale(&self, k: f64) -> Poly {
        let mut c = self.c;
        for v in &mut c[..=self.degree] {
            *v *= k;
        }
        Poly::new(&c[..=self.degree])
    }

    /// Scales the coefficients by a power of two so the largest magnitude is
    /// in `[1, 2)`. Exact (no rounding), keeps the roots, and keeps later
    /// arithmetic far from overflow and underflow.
    pub fn normalized(&self) -> Poly {
        let mut p = *self;
        p.normalize();
        p
    }

    /// In-place [`Poly::normalized`].
    pub fn normalize(&mut self) {
        normalize_coeffs(&mut self.c[..=self.degree]);
    }

    /// Drops leading coefficients that are negligible on `|x| <= x_max`:
    /// `|c_k| x_max^k <= u * sum_{i<k} |c_i| x_max^i`. Such a term changes
    /// `p` by less than its own rounding error there, but left in place it
    /// would create a spurious huge root and, worse, make the monic
    /// normalisation of the analytic solvers overflow.
    pub fn trimmed_for(&self, x_max: f64) -> Poly {
        let mut p = *self;
        p.trim_for(x_max);
        p
    }

    /// In-place [`Poly::trimmed_for`] (the solvers' hot path avoids copies).
    pub fn trim_for(&mut self, x_max: f64) {
        self.trim_relative(x_max, UNIT_ROUNDOFF);
    }

    /// Drops leading terms with `|c_k| x_max^k <= tol * sum_{i<k} |c_i| x_max^i`.
    /// With `tol` above `u` this is an approximation (the analytic solver
    /// uses it to obtain a starting point that Newton on the full polynomial
    /// then corrects).
    pub fn trim_relative(&mut self, x_max: f64, tol: f64) {
        let deg = self.trimmed_degree(x_max, tol);
        for v in &mut self.c[deg + 1..=self.degree] {
            *v = 0.0;
        }
        self.degree = deg;
    }

    /// The degree [`Poly::trim_relative`] would leave, without modifying
    /// (or copying) the polynomial.
    #[inline]
    pub fn trimmed_degree(&self, x_max: f64, tol: f64) -> usize {
        trimmed_degree(self.coeffs(), x_max, tol)
    }

    /// Writes into `out` (assumed zero, as from [`Poly::zero`]) this
    /// polynomial trimmed for `|x| <= x_max` ([`Poly::trim_for`]) and
    /// normalised ([`Poly::normalize`]), coefficient by coefficient, and
    /// returns `false` if a coefficient is not finite. (The solvers' entry
    /// point: copying the whole 144-byte struct and then reading its degree
    /// back cost a store-forwarding stall per solve.)
    #[inline]
    pub(crate) fn conditioned_into(&self, x_max: f64, out: &mut Poly) -> bool {
        let Some((deg, k)) = conditioning(self.coeffs(), x_max) else {
            return false;
        };
        for i in 0..=deg {
            out.c[i] = self.c[i] * k;
        }
        out.degree = deg;
        true
    }

    /// `p^(k)(x) / k!`, whose coefficients are `c_{j+k} C(j+k, k)`: the same
    /// roots as the k-th derivative with far smaller coefficients (no `k!`
    /// growth). The binomials come from [`BINOM`] (exact integers in f64):
    /// the recurrence `C(j+1+k, k) = C(j+k, k) (j+k+1) / (j+1)` used before
    /// divided once per coefficient, a chain of divisions that cost ~10 % of
    /// a degree-16 `Yuksel` solve, which forms one level per degree.
    #[inline]
    pub fn scaled_derivative(&self, k: usize) -> Poly {
        let mut d = Poly::zero();
        if k > self.degree {
            return d;
        }
        for j in 0..=self.degree - k {
            d.c[j] = self.c[j + k] * BINOM[j + k][k];
        }
        d.degree = self.degree - k;
        d
    }

    /// `q(s) = p(shift + scale * s)`.
    ///
    /// Done stably: the Taylor shift (repeated synthetic division, `n^2/2`
    /// multiply-adds) runs in double-double so the cancellation between the
    /// large terms it creates is exact, then `s^k` terms are scaled by
    /// `scale^k` (in double-double as well) and rounded once.
    pub fn compose_affine(&self, shift: f64, scale: f64) -> Poly {
        let n = self.degree;
        let mut c = [DoubleDouble::ZERO; MAX_DEGREE + 1];
        taylor_shift_dd(self.coeffs(), shift, &mut c[..=n]);
        let k = DoubleDouble::new(scale);
        let mut pow = DoubleDouble::ONE;
        for v in c.iter_mut().take(n + 1) {
            *v = *v * pow;
            pow = pow * k;
        }
        Poly::from_dd(&c[..=n])
    }
}

// Slice kernels behind the `Poly` methods above. They take the
// coefficients (constant term first) as a slice so that the quartic fast
// path, which holds them in a `[f64; 5]`, inlines them with a known length
// (loops unrolled) while `Poly` passes its runtime-degree slice.

/// Horner evaluation of `c` (constant term first, at least one).
#[inline(always)]
pub(crate) fn horner(c: &[f64], x: f64) -> f64 {
    let n = c.len() - 1;
    let mut s = c[n];
    for &a in c[..n].iter().rev() {
        s = s * x + a;
    }
    s
}

/// The derivative of `c` (degree `n >= 1`) into `out[..n]`.
#[inline(always)]
pub(crate) fn derivative_into(c: &[f64], out: &mut [f64]) {
    for (i, (o, &v)) in out.iter_mut().zip(&c[1..]).enumerate() {
        *o = (i + 1) as f64 * v;
    }
}

/// [`Poly::normalize`] on coefficients: the power-of-two scale that
/// brings the largest magnitude into `[1, 2)`; nothing when it is zero,
/// subnormal or not finite.
#[inline(always)]
pub(crate) fn normalize_coeffs(c: &mut [f64]) {
    if let Some(k) = normalizing_factor(c) {
        for v in c {
            *v *= k;
        }
    }
}

/// The coefficients `Poly::new(c).normalized()` has, in place: exactly
/// zero leading coefficients dropped (the zero polynomial kept as `[0]`),
/// then [`normalize_coeffs`]. Returns their number.
#[inline(always)]
pub(crate) fn trim_and_normalize(c: &mut [f64]) -> usize {
    let mut len = c.len();
    while len > 0 && c[len - 1] == 0.0 {
        len -= 1;
    }
    if len == 0 {
        c[0] = 0.0;
        len = 1;
    }
    normalize_coeffs(&mut c[..len]);
    len
}

/// `c` normalised ([`normalize_coeffs`]) into `out` (as long as `c`), in
/// one pass: a copy followed by the scaling compiles to a `memcpy` call.
#[inline(always)]
pub(crate) fn normalized_into(c: &[f64], out: &mut [f64]) {
    match normalizing_factor(c) {
        Some(k) => {
            for (o, &v) in out.iter_mut().zip(c) {
                *o = v * k;
            }
        }
        None => out.copy_from_slice(c),
    }
}

/// The scale of [`normalize_coeffs`], `None` when it leaves `c` as it is.
#[inline(always)]
fn normalizing_factor(c: &[f64]) -> Option<f64> {
    // `max_sel(|v|, m)` is `f64::max(m, |v|)` here (`m` is never NaN: a NaN
    // `|v|` leaves it), without the NaN test.
    let m = c.iter().fold(0.0f64, |m, v| max_sel(v.abs(), m));
    (m.is_finite() && m >= f64::MIN_POSITIVE).then(|| normalizing_scale(m))
}

/// Plain Horner value with its a-priori error bound
/// `gamma(2n) * sum |c_i| |x|^i` (Higham, eq. 5.3).
#[inline(always)]
pub(crate) fn eval_with_bound(c: &[f64], x: f64) -> (f64, f64) {
    let n = c.len() - 1;
    let ax = x.abs();
    let mut s = c[n];
    let mut m = s.abs();
    for &a in c[..n].iter().rev() {
        s = s * x + a;
        m = m * ax + a.abs();
    }
    (s, gamma(2 * n.max(1)) * m)
}

/// [`Poly::touches_zero`] on coefficients: the plain-Horner superset
/// first (the hot path's whole cost), then the rule itself.
#[inline(always)]
pub(crate) fn touches_zero(c: &[f64], x: f64) -> bool {
    touches_zero_plain(c, x) && zero_within_rounding(c, x)
}

/// `|p(x)|` within `TANGENT_SLACK` plain-Horner bounds: a superset of
/// [`zero_within_rounding`] (true, too, where the evaluation overflows).
#[inline(always)]
pub(crate) fn touches_zero_plain(c: &[f64], x: f64) -> bool {
    let (v, bound) = eval_with_bound(c, x);
    v.abs() <= TANGENT_SLACK * bound
}

/// [`Poly::touches_zero_at`] on coefficients: both Horner recurrences
/// interleaved, with the same bound as [`touches_zero`].
#[inline(always)]
pub(crate) fn touches_zero_at(c: &[f64], x0: f64, x1: f64) -> (bool, bool) {
    let n = c.len() - 1;
    let (a0, a1) = (x0.abs(), x1.abs());
    let (mut s0, mut s1) = (c[n], c[n]);
    let (mut m0, mut m1) = (s0.abs(), s0.abs());
    for &a in c[..n].iter().rev() {
        s0 = s0 * x0 + a;
        s1 = s1 * x1 + a;
        m0 = m0 * a0 + a.abs();
        m1 = m1 * a1 + a.abs();
    }
    let g = TANGENT_SLACK * gamma(2 * n.max(1));
    let (near0, near1) = (s0.abs() <= g * m0, s1.abs() <= g * m1);
    // The plain tests pass at a root, and also wherever the evaluation
    // overflowed (`inf <= inf`): the rule decides those, behind one branch
    // that the hot path (neither end near zero) does not take.
    if near0 | near1 {
        return ends_within_rounding(c, x0, x1, near0, near1);
    }
    (false, false)
}

/// The rule of [`super::touch`] at the ends the plain test let through.
#[cold]
#[inline(never)]
fn ends_within_rounding(c: &[f64], x0: f64, x1: f64, near0: bool, near1: bool) -> (bool, bool) {
    (
        near0 && zero_within_rounding(c, x0),
        near1 && zero_within_rounding(c, x1),
    )
}

/// `max |c_i|`, or NaN if a coefficient is NaN or two are infinities of
/// opposite sign (one infinity is the maximum): either way not finite.
#[inline(always)]
pub(crate) fn max_magnitude(c: &[f64]) -> f64 {
    // Plain selects (a NaN loses every comparison) and a sum that a NaN
    // makes NaN: a dependent chain of two instructions per coefficient
    // instead of five. (The sum overflows only to an infinity, or to NaN
    // from opposite infinities, which are the maximum anyway.)
    let mut m = 0.0f64;
    let mut sum = 0.0f64;
    for &v in c {
        m = max_sel(v.abs(), m);
        sum += v;
    }
    if sum.is_nan() {
        sum
    } else {
        m
    }
}

/// The solvers' input conditioning of `c` (constant term first) for
/// `|x| <= x_max`, shared by [`Poly::conditioned_into`] (the general path)
/// and the [fast path](super::fast_path): `None` if a coefficient is not
/// finite (no roots), else the degree left when leading terms negligible
/// to rounding on the interval are dropped ([`Poly::trim_relative`] with
/// tolerance `u`) and the exact power-of-two scale that brings the largest
/// kept coefficient into `[1, 2)` ([`Poly::normalize`]).
#[inline(always)]
pub(crate) fn conditioning(c: &[f64], x_max: f64) -> Option<(usize, f64)> {
    // One pass for finiteness and the scale (max |c_i|): NaN or an
    // infinity if a coefficient is not finite.
    let m = max_magnitude(c);
    if m.is_nan() || m > f64::MAX {
        return None;
    }
    let deg = trimmed_degree(c, x_max, UNIT_ROUNDOFF);
    // The scale of the kept coefficients only (a dropped leading term may
    // be the largest).
    let m = if deg + 1 == c.len() {
        m
    } else {
        c[..=deg].iter().fold(0.0f64, |m, c| m.max(c.abs()))
    };
    Some((deg, normalizing_scale(m)))
}

/// [`Poly::trimmed_degree`] of the coefficients `c` (constant term first).
#[inline(always)]
fn trimmed_degree(c: &[f64], x_max: f64, tol: f64) -> usize {
    let n = c.len() - 1;
    // Common case first: the leading term is not negligible.
    if n == 0 || leading_term_significant(c, x_max, tol) {
        return n;
    }
    degree_without_negligible_terms(c, x_max, tol)
}

/// The rest of [`trimmed_degree`], once the leading term of `c` (degree
/// `n >= 1`) was found negligible: drops terms from the top while each is
/// below `tol` times the sum of those under it.
#[cold]
fn degree_without_negligible_terms(c: &[f64], x_max: f64, tol: f64) -> usize {
    let n = c.len() - 1;
    let x_max = sanitized_x_max(x_max);
    // Terms c_i x_max^i, computed once (powers by repeated product).
    let mut terms = [0.0; MAX_DEGREE + 1];
    let mut pw = 1.0;
    for (t, c) in terms.iter_mut().zip(c) {
        *t = c.abs() * pw;
        pw *= x_max;
    }
    // A term that overflowed (or a nonzero one that underflowed) makes the
    // comparisons meaningless (`inf <= u inf` dropped the sextic term of
    // `x^5 + 1e-80 x^6` on `|x| <= 1e81`): the same terms over a common
    // power of two then.
    let out_of_range =
        |(t, v): (&f64, &f64)| !t.is_finite() || (*v != 0.0 && *t < f64::MIN_POSITIVE);
    if terms.iter().zip(c).any(out_of_range) {
        terms = WideTerms::new(c, x_max).magnitudes();
    }
    let mut rest: f64 = terms[..n].iter().sum();
    let mut deg = n;
    while deg > 0 && terms[deg] <= tol * rest {
        deg -= 1;
        rest -= terms[deg];
    }
    deg
}

/// `2^-floor(log2 m)` straight from the exponent bits (no libm call): the
/// exact scale that brings a largest magnitude `m` into `[1, 2)`; 1 for
/// zero or subnormal `m`.
#[inline(always)]
pub(crate) fn normalizing_scale(m: f64) -> f64 {
    if m >= f64::MIN_POSITIVE {
        // 2^-1023 is subnormal (its bits would be read as 0): a largest
        // magnitude in [2^1023, 2^1024) is brought into [2, 4) instead.
        let e = (((m.to_bits() >> 52) & 0x7ff) as i64 - 1023).min(1022);
        f64::from_bits(((1023 - e) as u64) << 52)
    } else {
        1.0
    }
}

/// The bound of `|x|` the trimming tests use (1 for an interval at 0).
#[inline(always)]
fn sanitized_x_max(x_max: f64) -> f64 {
    if x_max.is_finite() && x_max > 0.0 {
        x_max
    } else {
        1.0
    }
}

/// `|c_n| x_max^n > tol * sum_{i<n} |c_i| x_max^i`: the leading term
/// matters on `|x| <= x_max` (one pass with the powers of `x_max`).
#[inline(always)]
pub(crate) fn leading_term_significant(c: &[f64], x_max: f64, tol: f64) -> bool {
    let x_max = sanitized_x_max(x_max);
    let n = c.len() - 1;
    let mut pw = 1.0;
    let mut rest = 0.0;
    for &v in &c[..n] {
        rest += v.abs() * pw;
        pw *= x_max;
    }
    c[n].abs() * pw > tol * rest
}

/// The coefficients of `p(shift + s)`, rounded to f64, into `out` (same
/// length as `c`): `q_k = p^(k)(shift) / k! = Σ_j C(j, k) c_j shift^(j-k)`,
/// each by compensated Horner (Graillat, Langlois & Louvet) with the exact
/// products `C(j, k) c_j` as double-length coefficients. As accurate as the
/// double-double shift below rounded once (a few units of `u^2` times the
/// cancellation, then the final rounding), but `n + 1` independent Horner
/// chains of `n^2/2` error-free steps in all instead of a serial
/// double-double synthetic division: the closed forms' shift for far
/// clusters (a far-eye torus ray takes it on every solve).
#[inline(always)]
pub(crate) fn taylor_shifted_into(c: &[f64], shift: f64, out: &mut [f64]) {
    let n = c.len() - 1;
    for (k, o) in out.iter_mut().enumerate() {
        let (mut s, mut corr) = two_prod(BINOM[n][k], c[n]);
        for j in (k..n).rev() {
            let (a, a_lo) = two_prod(BINOM[j][k], c[j]);
            let (p, pi) = two_prod(s, shift);
            let (sn, sigma) = two_sum(p, a);
            s = sn;
            corr = corr * shift + (pi + sigma + a_lo);
        }
        *o = s + corr;
    }
}

/// The coefficients of `p(shift + s)` into `out` (same length as `c`), in
/// double-double: repeated synthetic division, `n^2/2` multiply-adds,
/// exact enough that the cancellation between the large terms it creates
/// costs nothing.
#[inline(always)]
pub(crate) fn taylor_shift_dd(c: &[f64], shift: f64, out: &mut [DoubleDouble]) {
    let n = c.len() - 1;
    for (d, &v) in out.iter_mut().zip(c) {
        *d = DoubleDouble::new(v);
    }
    for i in 0..n {
        for j in (i..n).rev() {
            out[j] = out[j] + out[j + 1].mul_f64(shift);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_roots_and_eval() {
        let p = Poly::from_roots(&[1.0, 2.0, 3.0]);
        assert_eq!(p.coeffs(), &[-6.0, 11.0, -6.0, 1.0]);
        assert_eq!(p.eval(2.0), 0.0);
        let (v, d) = p.eval_with_derivative(0.0);
        assert_eq!((v, d), (-6.0, 11.0));
        let q = Poly::from_roots_and_pairs(&[], &[(1.0, 2.0)]);
        assert_eq!(q.coeffs(), &[5.0, -2.0, 1.0]);
    }

    #[test]
    fn degree_drop_and_zero() {
        assert_eq!(Poly::new(&[1.0, 2.0, 0.0, 0.0]).degree(), 1);
        assert!(Poly::new(&[0.0, 0.0]).is_zero());
        let p = Poly::new(&[1.0, -1.0, 1e-30]);
        assert_eq!(p.trimmed_for(1.0).degree(), 1);
        assert_eq!(p.trimmed_for(1e20).degree(), 2);
        assert!(Poly::try_new(&[1.0; 18]).is_none());
        // Zero leading terms beyond the 17 slots are dropped, not refused,
        // and -0.0 leading terms leave +0 behind.
        let mut long = [0.0; 24];
        long[..2].copy_from_slice(&[1.0, 2.0]);
        long[2] = -0.0;
        let p = Poly::try_new(&long).unwrap();
        assert_eq!((p.degree(), p.coeffs()), (1, &[1.0, 2.0][..]));
        assert_eq!(p, Poly::new(&[1.0, 2.0]));
        assert!(p.c[2..].iter().all(|c| c.to_bits() == 0));
    }

    #[test]
    fn compose_affine_matches_direct_evaluation() {
        let p = Poly::from_roots(&[0.3, 1.7, -2.0, 5.0]);
        // The compensated shift agrees with the double-double one rounded
        // once, to an ulp, also under heavy cancellation (a far cluster).
        for (p, h) in [
            (p, -3.7),
            (Poly::from_roots(&[200.0, 200.25, 200.5, 201.0]), 200.4),
        ] {
            let mut a = [0.0; 5];
            taylor_shifted_into(p.coeffs(), h, &mut a[..=p.degree()]);
            let b = p.compose_affine(h, 1.0);
            for (x, y) in a.iter().zip(b.coeffs()) {
                assert!((x - y).abs() <= f64::EPSILON * y.abs(), "{a:?} vs {b:?}");
            }
        }
        let q = p.compose_affine(1.5, 0.25);
        for s in [-1.0, 0.0, 0.3, 2.0] {
            let direct = p.eval(1.5 + 0.25 * s);
            assert!((q.eval(s) - direct).abs() < 1e-12 * (1.0 + direct.abs()));
        }
        assert_eq!(q.degree(), 4);
    }

    #[test]
    fn mul_add_derivative() {
        let a = Poly::new(&[1.0, 1.0]);
        let b = Poly::new(&[-1.0, 1.0]);
        assert_eq!(a.mul(&b).unwrap().coeffs(), &[-1.0, 0.0, 1.0]);
        assert_eq!(a.add(&b).coeffs(), &[0.0, 2.0]);
        assert_eq!(a.mul(&b).unwrap().derivative().coeffs(), &[0.0, 2.0]);
        let big = Poly::new(&[1.0; 10]);
        assert!(big.mul(&big).is_none());
    }

    #[test]
    fn binomial_table_is_exact() {
        // C(i, k) by the multiplicative formula, exact for i <= 16.
        for (i, row) in BINOM.iter().enumerate() {
            let mut c = 1.0;
            for (k, &v) in row.iter().enumerate().take(i + 1) {
                assert_eq!(v, c, "C({i}, {k})");
                c = c * (i - k) as f64 / (k + 1) as f64;
            }
            assert!(row[i + 1..].iter().all(|&v| v == 0.0));
        }
    }

    #[test]
    fn scaled_derivatives() {
        let p = Poly::new(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(p.scaled_derivative(0), p);
        assert_eq!(p.scaled_derivative(1), p.derivative());
        assert_eq!(p.scaled_derivative(2).coeffs(), &[3.0, 12.0]);
        assert!(p.scaled_derivative(4).is_zero());
    }

    #[test]
    fn normalizing_factor_is_that_of_the_f64_max_fold() {
        // The select fold skips NaNs and ties as `f64::max` does.
        let cases: [&[f64]; 7] = [
            &[0.0, -0.0],
            &[-0.0, 3.0, -7.5],
            &[f64::NAN, 0.25],
            &[0.25, f64::NAN, -0.5],
            &[f64::NAN],
            &[1.0, f64::INFINITY],
            &[5e-324, -1e-310],
        ];
        for c in cases {
            let m = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let want = (m.is_finite() && m >= f64::MIN_POSITIVE).then(|| normalizing_scale(m));
            assert_eq!(normalizing_factor(c), want, "{c:?}");
        }
    }

    #[test]
    fn normalized_is_exact_power_of_two() {
        let p = Poly::new(&[3e10, -1e9, 7.0]).normalized();
        let m = p.coeffs().iter().fold(0.0f64, |m, c| m.max(c.abs()));
        assert!((1.0..2.0).contains(&m));
    }
}
