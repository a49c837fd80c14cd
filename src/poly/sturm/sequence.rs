//! The Sturm sequence `p, p', -rem(p, p'), ...`, built in place.
//!
//! The remainders are formed in double-double: in f64 their errors
//! compound along the sequence (each remainder is a difference of large
//! terms), which merges close roots and loses simple ones. Each member is
//! then rounded to f64 and normalised by a power of two for evaluation
//! (signs are all that matter).
//!
//! Storage ([`SequenceStore`]): the f64 members packed one after another,
//! and two double-double rows of `n + 1` coefficients: each remainder is
//! reduced inside its dividend's row, which then holds the next divisor,
//! so no member is ever copied. The division is the one arithmetic-heavy
//! part of a Sturm solve (double-double products, whose error term is one
//! fused multiply-add), so it runs compiled with FMA when the CPU has it;
//! the fused operation rounds once, as the library call does without it.

use super::super::dispatch::cpu_dispatch;
use super::super::ordered::max_sel;
use super::super::polynomial::{derivative_into, horner, normalized_into, trim_and_normalize};
use super::super::DoubleDouble;
use super::workspace::SequenceStore;
use crate::math::float::{floor_log2, pow2};

/// Remainders smaller than this, relative to the dividend, are zero: well
/// above the double-double noise, far below anything the f64 input can
/// produce except an exact (or exact-to-~1e-14) multiple root. Not higher:
/// roots spread over 12 decades (the `magnitudes` suite, roots 1e-6..1e6
/// on `[0, 2e6]`) have genuine remainders near 1e-24, and ending the
/// sequence there loses the close small roots (at 1e-24, 4382 missed per
/// million at degree 16; 127 at 1e-28, the rest in `ends`).
pub(super) const REMAINDER_ZERO: f64 = 1e-28;

/// A built sequence: borrowed from its [`SequenceStore`].
pub(super) struct Sequence<'a> {
    members: &'a [f64],
    ends: &'a [usize],
    /// The derivative of the polynomial, unscaled (member 1 before its
    /// normalisation); `[0]` for a constant.
    pub derivative: &'a [f64],
}

impl Sequence<'_> {
    /// The number of members.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// Sign changes of the sequence at `x`.
    #[inline]
    pub fn sign_changes(&self, x: f64) -> usize {
        let mut start = 0;
        sign_changes(self.ends.iter().map(|&end| {
            let v = horner(&self.members[start..end], x);
            start = end;
            v
        }))
    }
}

/// Sign changes along `values`, zeros skipped.
#[inline(always)]
pub(super) fn sign_changes(values: impl IntoIterator<Item = f64>) -> usize {
    let mut changes = 0;
    let mut last = 0.0f64;
    for v in values {
        if v != 0.0 {
            if last != 0.0 && (v < 0.0) != (last < 0.0) {
                changes += 1;
            }
            last = v;
        }
    }
    changes
}

impl SequenceStore<'_> {
    /// The Sturm sequence of `p` (coefficients, constant term first),
    /// built in this store; the remainders end at the numerical gcd of `p`
    /// and `p'` (a remainder below [`REMAINDER_ZERO`] of its dividend).
    pub fn build(&mut self, p: &[f64]) -> Sequence<'_> {
        let len = build(self, p);
        let n = p.len() - 1;
        Sequence {
            members: &*self.members,
            ends: &self.ends[..len],
            derivative: &self.derivative[..n.max(1)],
        }
    }
}

cpu_dispatch! {
    /// Fills `store` with the sequence of `p`; returns its number of members.
    fn build(store: &mut SequenceStore<'_>, p: &[f64]) -> usize = build_body["fma"];
}

#[inline(always)]
fn build_body<const FMA: bool>(store: &mut SequenceStore<'_>, p: &[f64]) -> usize {
    let SequenceStore {
        members,
        ends,
        rows,
        derivative,
    } = store;
    let n = p.len() - 1;
    normalized_into(p, &mut members[..=n]);
    ends[0] = n + 1;
    if n == 0 {
        derivative[0] = 0.0;
        return 1;
    }
    derivative_into(p, derivative);
    let mut end = 2 * n + 1;
    normalized_into(&derivative[..n], &mut members[n + 1..end]);
    ends[1] = end;
    let [dividend, divisor] = rows;
    let (mut dividend, mut divisor) = (&mut **dividend, &mut **divisor);
    for (r, &c) in dividend.iter_mut().zip(&members[..=n]) {
        *r = DoubleDouble::new(c);
    }
    for (r, &c) in divisor.iter_mut().zip(&members[n + 1..end]) {
        *r = DoubleDouble::new(c);
    }
    let (mut a, mut b) = (n, n - 1);
    let mut len = 2;
    while b > 0 {
        let Some(r) = neg_remainder(&mut dividend[..=a], &divisor[..=b]) else {
            break;
        };
        end += round_member(&dividend[..=r], &mut members[end..]);
        ends[len] = end;
        len += 1;
        std::mem::swap(&mut dividend, &mut divisor);
        (a, b) = (b, r);
    }
    len
}

/// Replaces the dividend `a` by `-(a mod b)` in `a[..=deg]` and returns
/// `deg`, or `None` when the remainder is zero to within `REMAINDER_ZERO`
/// of the dividend's scale (the sequence then ends at the numerical gcd).
/// The result is rescaled by a power of two (exact) so its largest
/// coefficient is about one.
#[inline(always)]
fn neg_remainder(a: &mut [DoubleDouble], b: &[DoubleDouble]) -> Option<usize> {
    let (n, m) = (a.len() - 1, b.len() - 1);
    let (lead, b) = (b[m], &b[..m]);
    // Relative to the dividend (members are normalised to max |c| ~ 1):
    // the double-double arithmetic itself is far more accurate than this.
    let size = max_hi_magnitude(a);
    for k in (m..=n).rev() {
        // Term `k` is eliminated (and never read again), the `m` below it
        // reduced.
        let (low, high) = a.split_at_mut(k);
        let q = high[0] / lead;
        for (r, &c) in low[k - m..].iter_mut().zip(b) {
            *r = *r - q * c;
        }
    }
    let rem = &mut a[..m];
    let rmax = max_hi_magnitude(rem);
    if rmax <= REMAINDER_ZERO * size {
        return None;
    }
    // Leading coefficients at that noise level are not part of the
    // remainder; left in, they would act as spurious huge roots.
    let mut deg = m - 1;
    while deg > 0 && rem[deg].hi.abs() <= REMAINDER_ZERO * size {
        deg -= 1;
    }
    let e = floor_log2(rmax);
    let k = DoubleDouble::new(pow2(-e));
    for v in &mut rem[..=deg] {
        *v = (-*v) * k;
    }
    Some(deg)
}

/// The largest `|c.hi|` of `c`, 0 if there is none (NaNs skipped, as
/// `f64::max` skips them).
#[inline(always)]
fn max_hi_magnitude(c: &[DoubleDouble]) -> f64 {
    c.iter().fold(0.0f64, |s, c| max_sel(c.hi.abs(), s))
}

/// Rounds the double-double member `r` into `out` as `Poly::from_dd`
/// followed by `normalized` would; returns its length.
#[inline(always)]
fn round_member(r: &[DoubleDouble], out: &mut [f64]) -> usize {
    for (o, v) in out.iter_mut().zip(r) {
        *o = v.to_f64();
    }
    trim_and_normalize(&mut out[..r.len()])
}
