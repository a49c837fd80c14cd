//! `min`/`max` selects for the hot paths, one `minsd`/`maxsd` each.
//!
//! `f64::min` and `f64::max` return the non-NaN operand, which costs four
//! or five extra instructions per call (a `cmpunordsd` and a blend); the
//! closed forms and the solve epilogue make dozens of such calls on values
//! already known not to be NaN (checked coefficients, finite interval
//! ends, magnitudes). These selects are plain comparisons. Each documents
//! which operand it returns when the comparison fails (a NaN is involved),
//! so a caller that must let a NaN through puts it on that side.

/// `a < b ? a : b` (a NaN in either operand returns `b`).
#[inline(always)]
pub(crate) fn min_sel(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// `a > b ? a : b` (a NaN in either operand returns `b`).
#[inline(always)]
pub(crate) fn max_sel(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `v` clamped to `[0, 1]`; a NaN stays NaN (it is `b` in both selects).
#[inline(always)]
pub(crate) fn clamp_unit(v: f64) -> f64 {
    min_sel(1.0, max_sel(0.0, v))
}

/// `±1` with the sign bit of `v` (`f64::signum` without its NaN test).
#[inline(always)]
pub(crate) fn sign_of(v: f64) -> f64 {
    1.0f64.copysign(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selects_match_std_on_numbers_and_document_nan() {
        let vals = [-2.0, -0.5, 0.0, 0.25, 3.0, f64::INFINITY, f64::NEG_INFINITY];
        for &a in &vals {
            for &b in &vals {
                assert_eq!(min_sel(a, b), a.min(b));
                assert_eq!(max_sel(a, b), a.max(b));
            }
            assert_eq!(clamp_unit(a), a.clamp(0.0, 1.0));
            assert_eq!(sign_of(a), a.signum());
        }
        assert!(clamp_unit(f64::NAN).is_nan());
        assert_eq!(min_sel(f64::NAN, 1.0), 1.0);
        assert!(max_sel(1.0, f64::NAN).is_nan());
    }
}
