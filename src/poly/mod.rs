//! Univariate polynomials and real root finders for ray/implicit-surface
//! intersection.
//!
//! # Design
//!
//! * [`Poly`] stores up to [`MAX_DEGREE`]` + 1 = 17` coefficients inline with
//!   its degree; [`Roots`] is likewise a fixed array. A solve never allocates.
//! * Every solver sits behind [`Solver::solve`], which returns the distinct
//!   real roots in `[t0, t1]` in increasing order. [`SolveMode::First`] lets a
//!   solver stop at the first root (shadow rays, nearest hit); `All` is needed
//!   by CSG and blobs.
//! * `solve` first conditions its input, identically for all solvers:
//!   non-finite coefficients, an empty or non-finite interval, the zero
//!   polynomial and nonzero constants give no roots; leading coefficients
//!   that are negligible on the interval are dropped
//!   ([`Poly::trimmed_for`]); the coefficients are scaled by a power of two
//!   ([`Poly::normalized`]). Roots within a few ulps outside the interval are
//!   clamped onto it ([`Accepted`]), and an interval end where
//!   `p` is zero within the rounding of its coefficients
//!   ([`Poly::touches_zero`]) is a root.
//! * Where the interval is so wide that `|x|^n` overflows, or several roots
//!   may sit more than fifteen decades below its scale, the interval is
//!   cut into pieces of twenty octaves, each solved in its own power-of-two
//!   scaled variable (`magnitude_bands`).
//! * `Auto` and `Analytic` then ask [`quartic::certainly_rootless`]: a
//!   quartic whose discriminant and sign invariants prove, beyond their
//!   rounding error, that it has no real root (a ray missing a torus) is
//!   done without solving — the closed form would spend its whole cost to
//!   find two complex pairs.
//! * The renderer should also condition the *ray*: move its origin to the
//!   bounding-box entry and rescale `t` so the interval is about `[0, 1]`
//!   before forming coefficients ([`RayConditioning`]). That removes the
//!   huge, cancelling coefficients a far eye produces.
//!
//! # Solvers
//!
//! | solver | method | file |
//! | --- | --- | --- |
//! | `Analytic` | linear, cancellation-free quadratic, trigonometric/Cardano cubic with stable deflation, quartic by the LDLᵀ factorisation of Orellana & De Michele (ACM TOMS 1010) with Newton refinement of the factors, its resolvent root from the invariants `I`, `J` (polynomial trisection, one Halley step); roots clustered far from the origin are solved after a compensated shift to their centroid; a (near-)triple root, on which the factorisation cannot be made backward stable, is taken as the simple root of `p''` when the model `(x-r)^3 (x-s)` fits the coefficients; any other failed factorisation, and degree ≥ 5, fall back to `Yuksel`. Degree 2–4 input takes a fast path through all of `solve` on fixed-size arrays | `analytic.rs`, `quartic.rs`, `fast_path.rs` |
//! | `Laguerre` | complex Laguerre with real-preserving deflation, restarts, polish on the undeflated polynomial | `laguerre.rs` |
//! | `Sturm` | Sturm sequence (remainders in double-double, built in place in arrays sized to the degree) isolation + bisection, Illinois regula falsi with a bisection safeguard (POV-Ray's approach) | `sturm.rs`, `sturm/` |
//! | `Yuksel` | derivative-interval bracketing (Yuksel, HPG 2022) with safeguarded Laguerre steps, the brackets of a level iterated four at a time in one AVX register (FMA when the CPU has it); compensated Horner once plain Horner is in its noise | `yuksel.rs` |
//! | `Auto` | the measured best per degree and mode: `Analytic` up to quartics, `Yuksel` above (`docs/benchmarks.md`) | `auto.rs` |
//!
//! Every reported root gets its last digits from Newton steps whose residual
//! is computed with compensated Horner ([`compensated`]), so roots are
//! accurate to a few ulps times their condition number — what the rounding
//! of the coefficients allows, and what the tests assert. (Two exceptions
//! are exact already: the roots of a linear or quadratic polynomial by
//! `Analytic`/`Auto`, whose formulas give them to a few ulps of the exact
//! roots of the f64 coefficients, and a quartic's triple root from `p''`.)
//!
//! # Tangent (double) roots
//!
//! A grazing ray gives a double root: `p` touches zero without a sign
//! change, and after rounding it may even miss zero by a hair. All solvers
//! share one rule (`touch`): at a candidate point `x`, moved onto the
//! extremum by Newton steps on `p'`, the root is reported if
//! `|p(x)| <= 2 u Σ|c_i||x|^i`, `p` evaluated by compensated Horner with
//! its rigorous bound added, i.e. where `x` is a double root of a
//! polynomial within two roundings of each coefficient; where compensated
//! Horner shows the extremum past zero, the two roots of the pair are
//! reported instead. Plain Horner's test (`|p| <= 2 gamma(2n) Σ`) is the
//! cheap filter in front. A tangent root is reported **once** (roots are
//! distinct). How each solver finds the candidate `x`:
//!
//! * `Analytic`: the quadratic (and each quadratic factor of the quartic,
//!   and the deflated quadratic of the cubic) with a negative discriminant
//!   tests its vertex `-b/2a`. A quartic factor whose discriminant is tiny
//!   (relative `1e-12`, either sign: a near-double pair, whose sign can be
//!   within the factorisation's backward error) gives two roots only if,
//!   after the polish, compensated Horner shows `p` changing sign across
//!   the pair (candidates from the factor, or from `p`'s local quadratic
//!   model when the factor says complex); otherwise its vertex is tested
//!   like a tangent. Two real roots of *different* factors that close (a
//!   double root the factorisation split across the factors, which happens
//!   when the resolvent's largest root is itself double) are decided the
//!   same way.
//! * `Yuksel`: the roots of `p'` are already computed as bracket ends; an
//!   interior critical point whose two neighbouring brackets show no sign
//!   change is tested.
//! * `Sturm`: the Sturm count is of *distinct* roots, so an isolated interval
//!   without a sign change of `p` holds a multiple root; it is located as the
//!   root of `p'` there (Illinois) and tested. The count is that of the f64
//!   polynomial, so a double root that rounding turned into a complex pair
//!   (about half of them) counts 0; a final pass tests every critical point
//!   (the roots of `p'`, by Sturm one degree lower) and reports those touches
//!   too (`tests/roots_accuracy.rs::sturm_reports_double_roots`).
//! * `Laguerre`: a double root comes out as a conjugate pair with an
//!   imaginary part of order `sqrt(u)|z|`; for pairs with `|Im z| <= 1e-4|z|`
//!   the real part is polished and tested. A real root that is none of `p`
//!   (no verified sign change, fails the rule) or a Laguerre run that does
//!   not converge sends the solve to `Yuksel`.
//!
//! Clusters closer than the polynomial can resolve (e.g. 1e-8 apart at unit
//! scale) may likewise be reported as one root.

pub mod analytic;
pub mod auto;
pub mod bernstein;
pub mod compensated;
pub mod conditioning;
mod dispatch;
mod fast_path;
pub mod laguerre;
mod magnitude_bands;
mod ordered;
mod polynomial;
pub mod quartic;
pub(crate) mod roots;
pub mod sturm;
mod touch;
pub(crate) mod wide_range;
pub mod yuksel;

pub use compensated::DoubleDouble;
pub use conditioning::RayConditioning;
pub use polynomial::{Poly, MAX_DEGREE};
pub(crate) use roots::Accepted;
pub use roots::Roots;

use magnitude_bands::{for_each_band, needs_bands};
use std::fmt;
use std::str::FromStr;
use wide_range::WideTerms;

/// Whether all roots in the interval are wanted or only the smallest.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SolveMode {
    All,
    First,
}

/// The available root finders; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Solver {
    Auto,
    Analytic,
    Laguerre,
    Sturm,
    Yuksel,
}

impl Solver {
    pub const ALL: [Solver; 5] = [
        Solver::Auto,
        Solver::Analytic,
        Solver::Laguerre,
        Solver::Sturm,
        Solver::Yuksel,
    ];

    pub fn name(&self) -> &'static str {
        match self {
            Solver::Auto => "auto",
            Solver::Analytic => "analytic",
            Solver::Laguerre => "laguerre",
            Solver::Sturm => "sturm",
            Solver::Yuksel => "yuksel",
        }
    }

    /// The distinct real roots of `p` in `[t0, t1]`, increasing; in `First`
    /// mode at most the smallest one. Never panics.
    ///
    /// ```
    /// use rootray::poly::{Poly, SolveMode, Solver};
    ///
    /// // (t - 1)(t - 2)(t - 3), coefficients constant term first.
    /// let p = Poly::new(&[-6.0, 11.0, -6.0, 1.0]);
    /// let roots = Solver::Auto.solve(&p, -10.0, 10.0, SolveMode::All);
    /// assert_eq!(roots.len(), 3);
    /// assert!((roots[1] - 2.0).abs() < 1e-12);
    /// let first = Solver::Sturm.solve(&p, 1.5, 10.0, SolveMode::First);
    /// assert!((first[0] - 2.0).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn solve(&self, p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
        let mut r = Roots::new();
        self.solve_into(p, t0, t1, mode, &mut r);
        r
    }

    /// [`Solver::solve`] into a caller's `Roots` (cleared first): a hot loop
    /// that reuses one buffer saves the copy of the 136-byte result.
    pub fn solve_into(&self, p: &Poly, t0: f64, t1: f64, mode: SolveMode, r: &mut Roots) {
        // A solve is a unit of the ray's work ([`crate::math::cost`]); the
        // iterative solvers add their steps.
        crate::math::cost::add(1);
        r.clear();
        if matches!(self, Solver::Auto | Solver::Analytic)
            && fast_path::solve_into(p.coeffs(), t0, t1, mode, r)
        {
            return;
        }
        self.solve_general(p, t0, t1, mode, r);
    }

    /// Everything but the [fast path](fast_path) of degrees 2 to 4. Out
    /// of line, so its 400-byte frame for the conditioned copy does not
    /// make every fast-path call pay a prologue.
    #[inline(never)]
    fn solve_general(&self, p: &Poly, t0: f64, t1: f64, mode: SolveMode, r: &mut Roots) {
        let mut q = Poly::zero();
        if !prepare(p, t0, t1, &mut q) {
            return;
        }
        if needs_bands(p.coeffs(), q.degree(), t0, t1) {
            return self.solve_banded(p, t0, t1, mode, r);
        }
        self.solve_conditioned(&q, t0, t1, mode, r);
    }

    /// The solve proper of the conditioned `q` (as from [`prepare`]).
    #[inline(always)]
    fn solve_conditioned(&self, q: &Poly, t0: f64, t1: f64, mode: SolveMode, r: &mut Roots) {
        if matches!(self, Solver::Auto | Solver::Analytic)
            && quartic::certainly_rootless(q.coeffs())
        {
            return;
        }
        // Solvers write into `r` in place: returning the 136-byte `Roots`
        // by value through each layer cost measurable time (copies, and
        // store-forwarding stalls on reading them back).
        match self {
            Solver::Auto => auto::solve_into(q, t0, t1, mode, r),
            Solver::Analytic => analytic::solve_into(q, t0, t1, mode, r),
            Solver::Laguerre => laguerre::solve_into(q, t0, t1, mode, r),
            Solver::Sturm => sturm::solve_into(q, t0, t1, mode, r),
            Solver::Yuksel => yuksel::solve_into(q, t0, t1, mode, r),
        }
        add_end_roots_and_finalize(q.coeffs(), t0, t1, mode, r);
    }

    /// `p` (as given: the normalisation of the whole may have flushed the
    /// coefficients of its smallest roots to zero) piece by piece where the magnitudes of its roots
    /// or of the interval need more than one scale ([`magnitude_bands`]),
    /// each piece in `y = x / 2^k`, whose coefficients `q_i 2^(k i)` (over
    /// a common power of two) are exact scalings, its roots mapped back by
    /// the exact `x = 2^k y`. Cold: ray polynomials come here only with
    /// several roots crowded near 0.
    #[cold]
    #[inline(never)]
    fn solve_banded(&self, p: &Poly, t0: f64, t1: f64, mode: SolveMode, r: &mut Roots) {
        let mut all = Roots::new();
        for_each_band(p.coeffs(), t0, t1, |a, b, scale| {
            let scaled = Poly::new(WideTerms::new(p.coeffs(), scale).coefficients());
            let (ya, yb) = (a / scale, b / scale);
            let mut piece = Roots::new();
            let mut c = Poly::zero();
            if prepare(&scaled, ya, yb, &mut c) {
                self.solve_conditioned(&c, ya, yb, mode, &mut piece);
            }
            // A root on a cut between pieces is one only by the end rule:
            // `finalize` clamps onto the piece whatever lies within its
            // slack, which for a piece `[2^-20, 1]` reaches down to 0.
            for &y in piece.iter() {
                let on_cut = (y == ya && a != t0) || (y == yb && b != t1);
                if !on_cut || c.touches_zero(y) {
                    all.push(y * scale);
                }
            }
            mode == SolveMode::First && !piece.is_empty()
        });
        *r = all;
        r.finalize(t0, t1, mode);
    }
}

/// The shared epilogue of [`Solver::solve_into`] on the conditioned `q`:
/// a root at an interval end rarely survives the rounding of the
/// coefficients exactly, so an end where `q` is indistinguishable from zero
/// is a root (same criterion as tangent roots); then [`Roots::finalize`].
#[inline(always)]
pub(crate) fn add_end_roots_and_finalize(
    q: &[f64],
    t0: f64,
    t1: f64,
    mode: SolveMode,
    r: &mut Roots,
) {
    // "Near" uses the acceptance slack of `finalize`: a root computed a
    // little beyond the end would be dropped there and must not hide it.
    let accepted = Accepted::new(t0, t1);
    let near = |r: &Roots, t: f64| {
        let mut near = false;
        for &x in r.iter() {
            near |= (x - t).abs() <= 1e-9 * (1.0 + t.abs()) && accepted.contains(x);
        }
        near
    };
    let (at_t0, at_t1) = polynomial::touches_zero_at(q, t0, t1);
    if at_t0 && !near(r, t0) {
        r.push(t0);
    }
    if at_t1 && (mode == SolveMode::All || r.is_empty()) && !near(r, t1) {
        r.push(t1);
    }
    r.finalize(t0, t1, mode);
}

/// The common input conditioning described in the module docs, into `q`
/// (zero on entry); `false` means "no roots".
fn prepare(p: &Poly, t0: f64, t1: f64, q: &mut Poly) -> bool {
    if !(t0.is_finite() && t1.is_finite() && t0 <= t1) {
        return false;
    }
    p.conditioned_into(t0.abs().max(t1.abs()), q) && q.degree() > 0
}

impl fmt::Display for Solver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Solver {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Solver::ALL
            .into_iter()
            .find(|v| v.name() == s)
            .ok_or_else(|| format!("unknown solver `{s}` (auto|analytic|laguerre|sturm|yuksel)"))
    }
}

impl FromStr for SolveMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "all" => Ok(SolveMode::All),
            "first" => Ok(SolveMode::First),
            _ => Err(format!("unknown mode `{s}` (all|first)")),
        }
    }
}
