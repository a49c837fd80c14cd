//! [`Roots`]: the fixed-capacity, sorted result of a solve.

use super::ordered::{max_sel, min_sel};
use super::polynomial::MAX_DEGREE;
use super::SolveMode;
use crate::math::float::UNIT_ROUNDOFF;
use std::ops::Deref;

/// `[t0, t1]` widened by the slack accepted at its ends: roots computed up
/// to a few ulps outside the interval (a root exactly at an end rarely
/// survives the rounding of the coefficients) are kept, and clamped onto
/// it by [`Roots::finalize`]. Every solver tests its candidates against
/// this one range. For finite `t0 <= t1` only (the solvers refuse other
/// intervals first): an infinite end would make the range unbounded on
/// both sides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Accepted {
    pub lo: f64,
    pub hi: f64,
}

impl Accepted {
    #[inline(always)]
    pub fn new(t0: f64, t1: f64) -> Self {
        let slack = 8.0 * UNIT_ROUNDOFF * max_sel(t0.abs(), t1.abs());
        Accepted {
            lo: t0 - slack,
            hi: t1 + slack,
        }
    }

    /// `false` for NaN (and, for a finite interval, for infinities).
    #[inline(always)]
    pub fn contains(self, x: f64) -> bool {
        x >= self.lo && x <= self.hi
    }
}

/// Up to [`MAX_DEGREE`] real roots, stored inline. Dereferences to `&[f64]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Roots {
    r: [f64; MAX_DEGREE],
    len: usize,
}

impl Default for Roots {
    fn default() -> Self {
        Roots::new()
    }
}

impl Deref for Roots {
    type Target = [f64];
    #[inline(always)]
    fn deref(&self) -> &[f64] {
        &self.r[..self.len]
    }
}

/// Mutable access to the stored roots (not to their number): the bench
/// harness sorts the baselines' roots in place.
impl std::ops::DerefMut for Roots {
    #[inline(always)]
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.r[..self.len]
    }
}

impl Roots {
    pub const fn new() -> Self {
        Roots {
            r: [0.0; MAX_DEGREE],
            len: 0,
        }
    }

    /// Appends a root; silently ignored when full (a degree-`n` polynomial
    /// has at most `n` roots, so this only happens on numerical garbage).
    #[inline]
    pub fn push(&mut self, x: f64) {
        if self.len < MAX_DEGREE {
            self.r[self.len] = x;
            self.len += 1;
        }
    }

    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Keeps the first `n` roots (no-op if there are fewer).
    pub fn truncate(&mut self, n: usize) {
        self.len = self.len.min(n);
    }

    /// Shared epilogue of every solver: drop non-finite values and roots
    /// outside the slackened interval, clamp, sort, merge duplicates (equal
    /// to a few ulps — e.g. both members of a conjugate pair collapsing onto
    /// a tangent root) and keep only the nearest root in `First` mode.
    ///
    /// Inlined: it is every solve's epilogue, and inside the callers'
    /// FMA-compiled bodies it costs about half its out-of-line
    /// instructions.
    #[inline(always)]
    pub fn finalize(&mut self, t0: f64, t1: f64, mode: SolveMode) {
        // The range test also drops NaN and infinities (whatever the clamp
        // made of them).
        let accepted = Accepted::new(t0, t1);
        // Branch-free compaction: whether a root is inside is data, and a
        // mispredicted branch per root cost more than the loop.
        let len = self.len.min(MAX_DEGREE);
        let mut n = 0;
        for i in 0..len {
            let x = self.r[i];
            self.r[n & (MAX_DEGREE - 1)] = min_sel(max_sel(x, t0), t1);
            n += accepted.contains(x) as usize;
        }
        self.len = n;
        if n <= 1 {
            return;
        }
        if mode == SolveMode::First {
            // Only the smallest is kept: no sort, no merge.
            let mut m = self.r[0];
            for i in 1..n {
                m = min_sel(m, self.r[i]);
            }
            self.r[0] = m;
            self.len = 1;
            return;
        }
        sort_small(&mut self.r[..n]);
        let mut m = 1;
        for i in 1..n {
            let x = self.r[i];
            // Branch-free merge, like the compaction.
            let fresh = x - self.r[m - 1] > 4.0 * UNIT_ROUNDOFF * x.abs();
            self.r[m] = x;
            m += fresh as usize;
        }
        self.len = m;
    }
}

// The compaction indexes with `n & (MAX_DEGREE - 1)` (no bounds check).
const _: () = assert!(MAX_DEGREE.is_power_of_two());

/// Increasing order: up to four values (the closed forms') by a sorting
/// network of compare-exchanges (no data-dependent branches), more by
/// insertion sort (at most 16 values, usually nearly sorted already: the
/// solvers' outputs). Each exchange is one comparison selecting both
/// outputs, so it permutes even with a NaN present (`Few::sort` may hold
/// one; it is no root and `finalize` drops it): no value is lost or
/// duplicated, only the order around the NaN is undefined.
#[inline(always)]
pub(crate) fn sort_small(s: &mut [f64]) {
    #[inline(always)]
    fn exchange(s: &mut [f64], i: usize, j: usize) {
        let (a, b) = (s[i], s[j]);
        let swap = b < a;
        s[i] = if swap { b } else { a };
        s[j] = if swap { a } else { b };
    }
    match s.len() {
        2 => exchange(s, 0, 1),
        3 => {
            exchange(s, 0, 1);
            exchange(s, 1, 2);
            exchange(s, 0, 1);
        }
        4 => {
            exchange(s, 0, 1);
            exchange(s, 2, 3);
            exchange(s, 0, 2);
            exchange(s, 1, 3);
            exchange(s, 1, 2);
        }
        _ => insertion_sort(s),
    }
}

#[inline]
fn insertion_sort(s: &mut [f64]) {
    for i in 1..s.len() {
        let mut j = i;
        while j > 0 && s[j - 1] > s[j] {
            s.swap(j - 1, j);
            j -= 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sort_small_sorts_every_order() {
        // Every permutation of 2, 3 and 4 values (ties included), and a
        // longer slice for the insertion sort.
        for n in 2..=4usize {
            let vals = [3.0, -1.0, 2.5, -1.0];
            let mut idx: Vec<usize> = (0..n).collect();
            let count = (1..=n).product::<usize>();
            for k in 0..count {
                // k-th permutation by the factorial number system.
                let mut pool = idx.clone();
                let mut perm = Vec::new();
                let mut r = k;
                for m in (1..=n).rev() {
                    let f: usize = (1..m).product();
                    perm.push(pool.remove(r / f));
                    r %= f;
                }
                let mut v: Vec<f64> = perm.iter().map(|&i| vals[i]).collect();
                let mut want = v.clone();
                want.sort_by(f64::total_cmp);
                sort_small(&mut v);
                assert_eq!(v, want);
            }
            idx.clear();
        }
        let mut long = [5.0, 4.0, 3.0, 2.0, 1.0, 0.0];
        sort_small(&mut long);
        assert_eq!(long, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    }
}
