//! General implicit surfaces `F(x, y, z) = 0` from expression strings.
//!
//! - [`parse`]: text to an expression tree (errors name the position);
//! - [`tape`]: the tree compiled once to a flat SSA instruction list,
//!   evaluated over any [`dual::Num`] (`lower` turns the builder's ops into
//!   it: constant operands inside the instruction, sin/cos pairs fused);
//! - [`interval`]: outward-rounded interval arithmetic, domain-aware;
//!   `trig` its sine and cosine (both from one evaluation at the midpoint);
//! - [`noise`]: gradient noise, fBm and turbulence with certified
//!   interval and derivative bounds;
//! - [`dual`]: forward-mode AD over f64 and over intervals (`centred` both
//!   at once: a ray segment's enclosure and its midpoint's values);
//! - [`solve`]: root isolation along a ray (interval bisection + safeguarded
//!   Newton; optional Lipschitz sphere tracing with derived bounds);
//! - [`surface`]: the [`surface::ImplicitSurface`] shape (`F < 0` inside);
//! - [`extrude`]: 2D implicit curves extruded to solids (the Batman logo);
//! - [`superquadric`]: the lecture's superquadrics as tapes;
//! - [`superellipsoid`]: the superellipsoid's dedicated intersector (convex
//!   or concave along the ray), the tape only for mixed exponents.

// `!(a <= b)` is deliberate throughout: it is true for NaN, which must count
// as "not ordered" (an undefined value), and `Interval::add` etc. are named
// like the operators on purpose (the `Num` trait mirrors them).
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::should_implement_trait)]

mod centred;
pub mod dual;
pub mod extrude;
pub mod interval;
mod lower;
pub mod noise;
pub mod parse;
pub mod power;
pub mod solve;
pub mod superellipsoid;
pub mod superquadric;
pub mod surface;
pub mod tape;
mod trig;

pub use interval::Interval;
pub use parse::{compile, ParseError};
pub use surface::{ImplicitSurface, NormalMode};
pub use tape::{Tape, TapeBuilder};
