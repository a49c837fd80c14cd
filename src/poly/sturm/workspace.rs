//! The storage of one Sturm solve, sized to the polynomial's degree.
//!
//! A solve needs its sequence (members of degrees `n, n-1, ..., 0` at
//! most), two double-double rows for the remainders, the polynomial with
//! its variable rescaled, its derivative, and the chain of derivatives the
//! tangent-root pass descends. Every ray pays for initialising them, and
//! at [`MAX_DEGREE`] they are about 3.4 KB; so each array is as long as
//! the degree needs, chosen once per solve ([`with_workspace`]), the
//! members are packed one after another (`(n+1)(n+2)/2` coefficients in
//! all), and every level of the tangent pass reuses the same arrays.

use super::super::{DoubleDouble, MAX_DEGREE};

/// The arrays a Sturm sequence is built in (`SequenceStore::build`, in
/// `sequence.rs`).
pub(super) struct SequenceStore<'a> {
    /// The members, packed, constant term first.
    pub members: &'a mut [f64],
    /// `ends[i]`: one past the last coefficient of member `i`.
    pub ends: &'a mut [usize],
    /// The dividend and divisor of the current remainder, which swap roles
    /// at every step (the remainder overwrites its dividend).
    pub rows: [&'a mut [DoubleDouble]; 2],
    /// The derivative of the polynomial, unscaled.
    pub derivative: &'a mut [f64],
}

/// Everything a solve of degree up to `n` uses.
pub(super) struct Workspace<'a> {
    pub sequence: SequenceStore<'a>,
    /// The polynomial with its variable rescaled to the interval.
    pub scaled: &'a mut [f64],
    /// The normalised derivatives of the tangent-root pass, one level
    /// after another (`n + (n-1) + ... + 2` coefficients).
    pub chain: &'a mut [f64],
}

/// Runs `f` on a [`Workspace`] for polynomials of degree up to `degree`
/// (at most [`MAX_DEGREE`]), its arrays on the stack and sized to it.
#[inline(always)]
pub(super) fn with_workspace<R>(degree: usize, f: impl FnOnce(&mut Workspace<'_>) -> R) -> R {
    // One arm per degree: `N = n + 1` coefficients, `T = N (N + 1) / 2`
    // packed members.
    macro_rules! per_degree {
        ($($n:literal)*) => {
            match degree {
                $($n => sized::<{ $n + 1 }, { ($n + 1) * ($n + 2) / 2 }, R>(f),)*
                _ => sized::<{ MAX_DEGREE + 1 }, { (MAX_DEGREE + 1) * (MAX_DEGREE + 2) / 2 }, R>(f),
            }
        };
    }
    per_degree!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15)
}

#[inline(always)]
fn sized<const N: usize, const T: usize, R>(f: impl FnOnce(&mut Workspace<'_>) -> R) -> R {
    let mut members = [0.0; T];
    let mut ends = [0; N];
    let mut dividend = [DoubleDouble::ZERO; N];
    let mut divisor = [DoubleDouble::ZERO; N];
    let mut derivative = [0.0; N];
    let mut scaled = [0.0; N];
    let mut chain = [0.0; T];
    f(&mut Workspace {
        sequence: SequenceStore {
            members: &mut members,
            ends: &mut ends,
            rows: [&mut dividend, &mut divisor],
            derivative: &mut derivative,
        },
        scaled: &mut scaled,
        chain: &mut chain,
    })
}
