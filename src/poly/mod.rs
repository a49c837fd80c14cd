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
//!   clamped onto it ([`Roots::interval_slack`]), and an interval end where
//!   `p` is indistinguishable from zero ([`Poly::touches_zero`]) is a root.
//! * The renderer should also condition the *ray*: move its origin to the
//!   bounding-box entry and rescale `t` so the interval is about `[0, 1]`
//!   before forming coefficients ([`RayConditioning`]). That removes the
//!   huge, cancelling coefficients a far eye produces.
//!
//! # Solvers
//!
//! | solver | method | file |
//! | --- | --- | --- |
//! | `Analytic` | linear, cancellation-free quadratic, trigonometric/Cardano cubic, quartic by LDLᵀ factorisation à la Orellana & De Michele (ACM TOMS 1010) with Newton refinement of the factors; degree ≥ 5 falls back to `Yuksel` | `analytic.rs` |
//! | `Laguerre` | complex Laguerre with real-preserving deflation, restarts, polish on the undeflated polynomial | `laguerre.rs` |
//! | `Sturm` | Sturm sequence isolation + bisection, Illinois regula falsi (POV-Ray's approach) | `sturm.rs` |
//! | `Yuksel` | derivative-interval bracketing + safeguarded Newton (Yuksel, HPG 2022) | `yuksel.rs` |
//! | `Auto` | the measured best per degree and mode (`docs/benchmarks.md`) | `auto.rs` |
//!
//! Roots that come from a sign-changing bracket get a final Newton step whose
//! residual is computed with compensated Horner ([`compensated`]), so
//! well-conditioned roots are accurate to a few ulps.
//!
//! # Tangent (double) roots
//!
//! A grazing ray gives a double root: `p` touches zero without a sign
//! change, and after rounding it may even miss zero by a hair. All solvers
//! share one criterion, [`Poly::touches_zero`]: at a candidate point `x`, the
//! root is reported if `|p(x)|` is at most twice the running error bound of
//! Horner's rule (`gamma(2n) Σ|c_i||x|^i`), i.e. when the computed minimum
//! cannot be distinguished from zero. A tangent root is reported **once**
//! (roots are distinct). How each solver finds the candidate `x`:
//!
//! * `Analytic`: the quadratic (and each quadratic factor of the quartic,
//!   and the deflated quadratic of the cubic) with a negative discriminant
//!   tests its vertex `-b/2a`.
//! * `Yuksel`: the roots of `p'` are already computed as bracket ends; an
//!   interior critical point whose two neighbouring brackets show no sign
//!   change is tested.
//! * `Sturm`: the Sturm count is of *distinct* roots, so an isolated interval
//!   without a sign change of `p` holds a tangent root; it is located as the
//!   root of `p'` there (Illinois) and tested.
//! * `Laguerre`: a double root comes out as a conjugate pair with an
//!   imaginary part of order `sqrt(u)|z|`; the real part is polished and
//!   tested. Pairs with larger imaginary parts are rejected unless the test
//!   passes.
//!
//! Clusters closer than the polynomial can resolve (e.g. 1e-8 apart at unit
//! scale) may likewise be reported as one root.

pub mod analytic;
pub mod auto;
pub mod bench;
pub mod cli;
pub mod compensated;
pub mod conditioning;
pub mod laguerre;
mod polynomial;
mod roots;
pub mod sturm;
pub mod suites;
pub mod yuksel;

pub use cli::{run_roots_cli, RootsInputError};
pub use compensated::DoubleDouble;
pub use conditioning::RayConditioning;
pub use polynomial::{Poly, MAX_DEGREE};
pub use roots::Roots;

use std::fmt;
use std::str::FromStr;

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
    pub fn solve(&self, p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
        let Some(q) = prepare(p, t0, t1) else {
            return Roots::new();
        };
        let mut r = match self {
            Solver::Auto => auto::solve(&q, t0, t1, mode),
            Solver::Analytic => analytic::solve(&q, t0, t1, mode),
            Solver::Laguerre => laguerre::solve(&q, t0, t1, mode),
            Solver::Sturm => sturm::solve(&q, t0, t1, mode),
            Solver::Yuksel => yuksel::solve(&q, t0, t1, mode),
        };
        // A root at an interval end rarely survives the rounding of the
        // coefficients exactly; an end where `p` is indistinguishable from
        // zero is a root (same criterion as tangent roots).
        let near = |r: &Roots, t: f64| r.iter().any(|&x| (x - t).abs() <= 1e-9 * (1.0 + t.abs()));
        if !near(&r, t0) && q.touches_zero(t0) {
            r.push(t0);
        }
        if (mode == SolveMode::All || r.is_empty()) && !near(&r, t1) && q.touches_zero(t1) {
            r.push(t1);
        }
        r.finalize(t0, t1, mode);
        r
    }
}

/// The common input conditioning described in the module docs; `None`
/// means "no roots".
fn prepare(p: &Poly, t0: f64, t1: f64) -> Option<Poly> {
    if !(t0.is_finite() && t1.is_finite() && t0 <= t1 && p.is_finite()) {
        return None;
    }
    let mut q = *p;
    q.trim_for(t0.abs().max(t1.abs()));
    q.normalize();
    (q.degree() > 0).then_some(q)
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
