//! Interval sine and cosine together, from one libm `sin`/`cos` pair at the
//! midpoint instead of libm at both ends plus a search for the extrema by
//! range reduction (`floor`/`ceil` of `x / pi`): the tape's enclosures of a
//! ray segment are mostly trigonometric in the functions people write
//! (gyroids, waves), and every `sin` there also needs the `cos` of the same
//! argument for its derivative.
//!
//! # The enclosure
//!
//! Let `m` be an f64 in `[lo, hi]` and `r >= max(m - lo, hi - m)` (rounded
//! up), so `[lo, hi] ⊆ [m - r, m + r]`, and `r < pi` (the interval is
//! narrower than `2 pi`; wider ones get `[-1, 1]`). With `s = sin m`,
//! `c = cos m` the angle-addition formulas give the values at both ends
//! exactly:
//!
//! ```text
//! sin(m ∓ r) = s cos r ∓ c sin r        cos(m ∓ r) = c cos r ± s sin r
//! ```
//!
//! Each half `[m - r, m]`, `[m, m + r]` is narrower than `pi`, so it holds at
//! most one zero of `cos` (the extrema of `sin` are `pi` apart), and `sin`
//! is monotone on it unless `cos` changes sign between the half's ends: from
//! `+` to `-` means a maximum (`sin = 1`) inside, from `-` to `+` a minimum
//! (`-1`). The same holds for `cos` with the derivative `-sin`. So the range
//! of each function over `[m - r, m + r]` is the hull of its three values at
//! `m - r, m, m + r`, extended to `±1` where a half shows the sign change.
//!
//! # Rounding
//!
//! Assumed of libm (glibc on x86-64 documents at most 1 ulp for `sin` and
//! `cos`; we allow [`LIBM_ULPS`] ulps as everywhere in [`super::interval`]):
//! `|ŝ - s|, |ĉ - c| <= e_l = LIBM_ULPS 2^-53`, an absolute bound because the
//! results lie in `[-1, 1]`, where an ulp is at most `2^-53` below 1 in
//! magnitude. `sin r`, `cos r` come from their Taylor polynomials for
//! `r <= 1/8` (truncation below `r^12 / 12! < 1e-19`, Horner rounding below
//! 2 ulps of 1) or from libm otherwise, so within `e_l` either way. One end
//! value `ŝ cos r - ĉ sin r` then errs by at most `2 e_l` (the inputs) `+ 2
//! e_l` (the factors `cos r`, `sin r`, each multiplied by a value of
//! magnitude <= 1) `+ 2^-51` (two products of magnitude <= 1 and their sum,
//! rounded to nearest), which is below `14 · 2^-53`; the code widens by
//! [`END_ERR`] `= 16 · 2^-53 = 8 eps` and then one more ulp outward. The
//! sign tests that detect extrema use the same bounds: a half is taken to
//! hold an extremum unless the computed signs prove otherwise, so an
//! uncertain sign only makes the result wider (up to the exact `±1`).
//!
//! A point interval keeps libm's value widened by `LIBM_ULPS` ulps (the
//! rounding enclosure of a point evaluation stays as tight as before).

use super::interval::{down, max2, min2, up, Interval, LIBM_ULPS};

/// Absolute error bound of libm `sin`/`cos` results (in `[-1, 1]`).
const LIBM_ERR: f64 = LIBM_ULPS as f64 * (f64::EPSILON / 2.0);

/// Absolute error bound of a computed end value `s cos r ∓ c sin r`.
const END_ERR: f64 = 8.0 * f64::EPSILON;

/// Radius up to which `sin r`, `cos r` come from the Taylor polynomials.
const POLY_MAX_R: f64 = 0.125;

/// `(sin r, cos r)` for `0 <= r < pi`, each within [`LIBM_ERR`].
#[inline]
fn sin_cos_radius(r: f64) -> (f64, f64) {
    if r <= POLY_MAX_R {
        // Through r^11 and r^10; the first omitted terms (r^13/13!, r^12/12!)
        // are below 1e-19 at r = 1/8, and the alternating series is bounded by
        // its first omitted term.
        let q = r * r;
        let k = |n: f64| q * (1.0 / n);
        let s = r
            * (1.0
                - k(6.0) * (1.0 - k(20.0) * (1.0 - k(42.0) * (1.0 - k(72.0) * (1.0 - k(110.0))))));
        let c =
            1.0 - k(2.0) * (1.0 - k(12.0) * (1.0 - k(30.0) * (1.0 - k(56.0) * (1.0 - k(90.0)))));
        (s, c)
    } else {
        (r.sin(), r.cos())
    }
}

/// The hull of `a, m, b` widened by their error bounds (`ea` for the ends,
/// `em` for the midpoint), extended to the extrema the sign changes of the
/// derivative (`da, dm, db` at the same points, same bounds) allow, clamped
/// to `[-1, 1]`.
#[inline]
fn range(v: [f64; 3], dv: [f64; 3], ea: f64, em: f64) -> Interval {
    let [a, m, b] = v;
    let [da, dm, db] = dv;
    let mut lo = down(min2(min2(a - ea, b - ea), m - em));
    let mut hi = up(max2(max2(a + ea, b + ea), m + em));
    // A maximum where the derivative may go from >= 0 to <= 0 on a half, a
    // minimum where it may go from <= 0 to >= 0.
    let may_pos = |d: f64, e: f64| d >= -e;
    let may_neg = |d: f64, e: f64| d <= e;
    if (may_pos(da, ea) && may_neg(dm, em)) || (may_pos(dm, em) && may_neg(db, ea)) {
        hi = 1.0;
    }
    if (may_neg(da, ea) && may_pos(dm, em)) || (may_neg(dm, em) && may_pos(db, ea)) {
        lo = -1.0;
    }
    Interval::new(max2(lo, -1.0), min2(hi, 1.0))
}

impl Interval {
    /// Enclosures of `sin` and `cos` over the interval (module docs).
    #[inline]
    pub fn sin_cos(self) -> (Self, Self) {
        // In the interval even where rounding puts the midpoint outside (an
        // empty or infinite one is caught before the values are used).
        let m = max2(min2(self.mid(), self.hi), self.lo);
        self.sin_cos_around(m, m.sin(), m.cos())
    }

    /// [`Interval::sin_cos`] around the midpoint, for a centre outside the
    /// interval. Out of line, so that the compiler does not compute its libm
    /// call ahead of the test on every call (it is free of side effects).
    #[cold]
    #[inline(never)]
    fn sin_cos_off_centre(self) -> (Self, Self) {
        self.sin_cos()
    }

    /// [`Interval::sin_cos`] around a given point `m` of the interval whose
    /// libm `sin` and `cos` are `sm`, `cm` (a point evaluation done anyway);
    /// the interval's midpoint if `m` is not in it.
    pub fn sin_cos_around(self, m: f64, sm: f64, cm: f64) -> (Self, Self) {
        if self.is_empty() {
            return (Self::EMPTY, Self::EMPTY);
        }
        let full = Self::new(-1.0, 1.0);
        if !(self.width() < std::f64::consts::TAU) || !self.lo.is_finite() || !self.hi.is_finite() {
            return (full, full);
        }
        if !(m >= self.lo && m <= self.hi) {
            return self.sin_cos_off_centre();
        }
        if self.lo == self.hi {
            let clamp = |v: Self| Self::new(v.lo.max(-1.0), v.hi.min(1.0));
            return (clamp(Self::out_libm(sm, sm)), clamp(Self::out_libm(cm, cm)));
        }
        let r = up(max2(m - self.lo, self.hi - m));
        if !(r < std::f64::consts::PI) {
            // Only an interval within rounding of 2 pi wide: each half must
            // be narrower than pi (the f64 PI is below the true pi).
            return (full, full);
        }
        let (s, c) = (sm, cm);
        let (sr, cr) = sin_cos_radius(r);
        let (s_cr, c_cr, s_sr, c_sr) = (s * cr, c * cr, s * sr, c * sr);
        let sin = [s_cr - c_sr, s, s_cr + c_sr];
        let cos = [c_cr + s_sr, c, c_cr - s_sr];
        let neg_sin = sin.map(|v| -v);
        (
            range(sin, cos, END_ERR, LIBM_ERR),
            range(cos, neg_sin, END_ERR, LIBM_ERR),
        )
    }
}
