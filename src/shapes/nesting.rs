//! The nesting limit of the equation languages (`algebraic` and `implicit`
//! strings). Both parsers descend by recursion, one level per parenthesis,
//! sign, exponent or function argument; a stack overflow aborts the process
//! and cannot be reported, so they refuse deeper input at the offending
//! character. Long flat sums and products are loops, not nesting, and do
//! not count.
//!
//! 256 levels are far beyond a written equation and take well under a
//! megabyte of stack at every recursive pass (parse, emit, drop), so a
//! default 2 MiB thread stack is enough.

/// Deepest nesting an equation may have.
pub const MAX_NESTING: usize = 256;

/// The nesting depth of a parser: [`Nesting::enter`] on each recursive
/// descent, [`Nesting::leave`] on its return.
#[derive(Clone, Copy, Debug, Default)]
pub struct Nesting(usize);

impl Nesting {
    /// One level deeper, or the error message if that passes the limit.
    pub fn enter(&mut self) -> Result<(), String> {
        if self.0 >= MAX_NESTING {
            return Err(format!(
                "nested deeper than {MAX_NESTING} levels (parentheses, signs, exponents and function arguments)"
            ));
        }
        self.0 += 1;
        Ok(())
    }

    pub fn leave(&mut self) {
        self.0 -= 1;
    }
}
