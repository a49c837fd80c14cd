//! Solving piece by piece where the roots' magnitudes, or the interval's,
//! exceed what one scale of the variable can hold.
//!
//! The solvers place roots to a tolerance relative to the interval (its
//! end slack, bracket widths, bisection depth, the sequence's zero test of
//! `Sturm`), so roots `1e-70` of the interval's size (`q(x) + 1e-80 x^5`
//! on `[-1e81, 1e81]`, roots near 0.3) merge into one another or into 0;
//! and where the terms `c_i x^i` overflow at the interval's ends, nothing
//! is evaluated at all. The remedy is to cut `[t0, t1]` at `±2^(K - 20 j)`
//! (`2^K` just above the larger end), down to Cauchy's lower bound of the
//! root magnitudes, and to solve each piece in `y = x / 2^k`, `2^k` just
//! above its outer end: its roots are then of order 1 down to `2^-20`
//! (six decades; at `2^-40` the solvers' tolerances, relative to the
//! piece, merge roots 0.2 apart at the bottom of a piece
//! `[2^-10, 2^30]`), the scalings by powers of two are exact, and the terms that
//! decide a root in a piece are at least `2^-320` of the largest there
//! (degree 16), far from underflow ([`super::wide_range::WideTerms`]).
//!
//! Whether to cut at all is decided cheaply: an overflowing interval
//! ([`variable_scale_exponent`]) always is; otherwise only if the interval
//! reaches into `|x| < s = 2^(K - 50)` (`2^(K - 20)` beside a root at 0
//! exactly) and Pellet's test at `s` does not show at most one root there (a term `|c_k| s^k` larger than all others
//! together means exactly `k` roots in `|x| < s`). A ray leaving a
//! surface, `c_0` near 0 and `c_1` not, has one small root and is not cut.

use super::wide_range::variable_scale_exponent;
use super::MAX_DEGREE;
use crate::math::float::pow2;

/// Octaves per piece.
const OCTAVES: i32 = 20;

/// How far below the interval's scale (in octaves) small roots must be
/// possible before the interval is cut: fifteen decades, beyond the
/// twelve over which the `magnitudes` suite shows every solver exact in
/// one piece (that suite is not cut).
const TRIGGER_OCTAVES: i32 = 50;

/// The exponent `K` of the power of two `2^K > x` (`x > 0` finite).
fn exponent_above(x: f64) -> i32 {
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32;
    if e == 0 {
        // Subnormal: below 2^-1022.
        -1022
    } else {
        e - 1022
    }
}

/// Whether `c` (as given, any scale) on `[t0, t1]` is solved by pieces
/// (see the module docs); `degree` is that of its conditioned form, whose
/// normalised coefficients the overflow test assumes.
#[inline]
pub(crate) fn needs_bands(c: &[f64], degree: usize, t0: f64, t1: f64) -> bool {
    let n = c.len() - 1;
    let x_max = t0.abs().max(t1.abs());
    if variable_scale_exponent(degree, x_max).is_some() {
        return true;
    }
    if x_max.is_nan() || x_max <= 0.0 {
        return false;
    }
    // Cauchy: every nonzero root has |x| >= |c_z| / (|c_z| + max |c_i|),
    // c_z the lowest nonzero coefficient.
    let z = c.iter().take_while(|&&v| v == 0.0).count();
    if z >= n {
        return false;
    }
    // Beside a root at 0 exactly, a piece's worth of octaves already
    // merges (`x^8 - 4e38 x` on `[0, 2e12]`: 0 and 3.3e5 look like one
    // double root to `Sturm`'s sequence).
    let octaves = if z > 0 { OCTAVES } else { TRIGGER_OCTAVES };
    let s = pow2(exponent_above(x_max) - octaves);
    if t0 >= s || t1 <= -s {
        return false;
    }
    let top = c[z + 1..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if c[z].abs() >= s * (c[z].abs() + top) {
        return false;
    }
    small_roots_uncertain(c, s)
}

/// Pellet's test at `s` fails to show at most one root in `|x| < s`.
#[cold]
#[inline(never)]
fn small_roots_uncertain(c: &[f64], s: f64) -> bool {
    let mut terms = [0.0; MAX_DEGREE + 1];
    let mut pw = 1.0;
    for (t, v) in terms.iter_mut().zip(c) {
        *t = v.abs() * pw;
        pw *= s;
    }
    let n = c.len();
    let total: f64 = terms[..n].iter().sum();
    let dominant = (0..n).find(|&k| terms[k] > total - terms[k]);
    !matches!(dominant, Some(0 | 1))
}

/// Calls `solve(a, b, scale)` on the pieces of `[t0, t1]` in increasing
/// order, until it returns `true` (`First` mode's early stop); `scale` is
/// the power of two a piece's variable is divided by. `c` is the
/// conditioned polynomial (for the lower bound of its root magnitudes).
pub(crate) fn for_each_band(
    c: &[f64],
    t0: f64,
    t1: f64,
    mut solve: impl FnMut(f64, f64, f64) -> bool,
) {
    let x_max = t0.abs().max(t1.abs());
    let top_exp = exponent_above(x_max);
    // Cuts down to below Cauchy's lower bound (see `needs_bands`), and
    // not into the subnormals.
    let z = c.iter().take_while(|&&v| v == 0.0).count().min(c.len() - 1);
    let top = c[z..].iter().skip(1).fold(0.0f64, |m, v| m.max(v.abs()));
    let lower = c[z].abs() / (c[z].abs() + top);
    let mut cuts = [0.0; 2200 / OCTAVES as usize];
    let mut j = 0;
    let mut e = top_exp - OCTAVES;
    while j < cuts.len() && e > -1020 && pow2(e) > 0.5 * lower {
        cuts[j] = pow2(e);
        j += 1;
        e -= OCTAVES;
    }
    // Piece ends in increasing order: t0, the cuts inside, t1.
    let mut ends = [0.0; 2 * (2200 / OCTAVES as usize) + 2];
    let mut m = 0;
    ends[m] = t0;
    m += 1;
    let negative = cuts[..j].iter().map(|c| -c);
    let positive = cuts[..j].iter().rev().copied();
    for x in negative.chain(positive) {
        if x > t0 && x < t1 {
            ends[m] = x;
            m += 1;
        }
    }
    ends[m] = t1;
    m += 1;
    for w in ends[..m].windows(2) {
        let (a, b) = (w[0], w[1]);
        let outer = a.abs().max(b.abs());
        let scale = if outer > 0.0 {
            pow2(exponent_above(outer))
        } else {
            1.0
        };
        if solve(a, b, scale) {
            return;
        }
    }
}
