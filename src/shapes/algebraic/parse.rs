//! The equation language of `algebraic` surfaces: polynomials in `x`, `y`,
//! `z` with named parameters.
//!
//! ```text
//! equation := sum ( '=' sum )?          // "lhs = rhs" means lhs - rhs = 0
//! sum      := product ( ('+' | '-') product )*
//! product  := unary ( ('*' | '/') unary )*   // '/' only by a constant
//! unary    := ('+' | '-') unary | power
//! power    := atom ( '^' INTEGER )?     // non-negative integer literal
//! atom     := NUMBER | NAME | '(' sum ')'
//! ```
//!
//! `-x^2` is `-(x^2)`; `x^2^3` is refused (write the parentheses). Anything
//! that is not a polynomial is refused with the byte offset of the culprit:
//! functions (`sqrt(x)`), fractional, negative or symbolic exponents,
//! division by an expression in x, y, z, a degree above [`MAX_DEGREE`],
//! unknown names, and coefficients that overflow.

use super::trivariate::Trivariate;

/// Most term operations (a product of two terms, or one term carried
/// through a sum) the expansion may take: about 0.7 s at the ~170 ns an
/// operation measured. Each operation is paid before it is done, so an
/// equation that would take minutes to expand (thousands of terms
/// `+0*(x+y+z+1)^16`) is refused at once.
pub const MAX_EXPANSION_WORK: u64 = 1 << 22;
use crate::poly::MAX_DEGREE;
use crate::shapes::nesting::Nesting;

/// A parse error: byte offset into the equation and message.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    pub offset: usize,
    pub message: String,
}

/// A value with the degree bookkeeping done while parsing.
struct Val {
    p: Trivariate,
    deg: usize,
}

struct Parser<'a> {
    s: &'a [u8],
    pos: usize,
    params: &'a [(String, f64)],
    nesting: Nesting,
    /// What is left of [`MAX_EXPANSION_WORK`].
    budget: u64,
}

type R<T> = Result<T, ParseError>;

/// Parses `equation` and expands it into a trivariate polynomial, with
/// `params` substituted.
pub fn parse(equation: &str, params: &[(String, f64)]) -> R<Trivariate> {
    let mut p = Parser {
        s: equation.as_bytes(),
        pos: 0,
        params,
        nesting: Nesting::default(),
        budget: MAX_EXPANSION_WORK,
    };
    let lhs = p.sum()?;
    p.skip_ws();
    let f = if p.peek() == Some(b'=') {
        p.pos += 1;
        let at = p.pos;
        let rhs = p.sum()?;
        p.pay(at, (lhs.p.term_count() + rhs.p.term_count()) as u64)?;
        lhs.p.add(&rhs.p.scale(-1.0))
    } else {
        lhs.p
    };
    p.skip_ws();
    if let Some(c) = p.peek() {
        return Err(p.unexpected(c, "an operator (+ - * / ^ =) or the end"));
    }
    if !f.is_finite() {
        return Err(p.err(0, "the expanded coefficients overflow"));
    }
    if f.as_constant().is_some() {
        return Err(p.err(0, "the equation does not depend on x, y or z"));
    }
    Ok(f)
}

impl Parser<'_> {
    fn err(&self, offset: usize, message: impl Into<String>) -> ParseError {
        ParseError {
            offset,
            message: message.into(),
        }
    }

    /// Takes `cost` from the expansion budget, or the error at `at`.
    fn pay(&mut self, at: usize, cost: u64) -> R<()> {
        match self.budget.checked_sub(cost) {
            Some(left) => {
                self.budget = left;
                Ok(())
            }
            None => Err(self.expansion_error(at)),
        }
    }

    fn expansion_error(&self, at: usize) -> ParseError {
        self.err(
            at,
            format!(
                "expanding the equation would take more than {MAX_EXPANSION_WORK} term operations; \
                 write fewer or smaller products and powers"
            ),
        )
    }

    fn unexpected(&self, c: u8, wanted: &str) -> ParseError {
        let shown = std::str::from_utf8(&self.s[self.pos..])
            .ok()
            .and_then(|r| r.chars().next())
            .unwrap_or(c as char);
        let hint = match shown {
            '|' => " (absolute values are not polynomials)",
            _ => "",
        };
        self.err(
            self.pos,
            format!("unexpected `{shown}`, expected {wanted}{hint}"),
        )
    }

    fn skip_ws(&mut self) {
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }

    fn peek(&self) -> Option<u8> {
        self.s.get(self.pos).copied()
    }

    fn sum(&mut self) -> R<Val> {
        let mut acc = self.product()?;
        loop {
            self.skip_ws();
            let sign = match self.peek() {
                Some(b'+') => 1.0,
                Some(b'-') => -1.0,
                _ => return Ok(acc),
            };
            let at = self.pos;
            self.pos += 1;
            let r = self.product()?;
            self.pay(at, (acc.p.term_count() + r.p.term_count()) as u64)?;
            acc = Val {
                p: acc.p.add(&r.p.scale(sign)),
                deg: acc.deg.max(r.deg),
            };
        }
    }

    fn product(&mut self) -> R<Val> {
        let mut acc = self.unary()?;
        loop {
            self.skip_ws();
            let op = match self.peek() {
                Some(c @ (b'*' | b'/')) => c,
                _ => return Ok(acc),
            };
            let at = self.pos;
            self.pos += 1;
            let r = self.unary()?;
            acc = if op == b'*' {
                let deg = acc.deg + r.deg;
                if deg > MAX_DEGREE {
                    return Err(self.err(
                        at,
                        format!("the degree would be {deg}, more than {MAX_DEGREE}"),
                    ));
                }
                self.pay(at, acc.p.mul_cost(&r.p))?;
                Val {
                    p: acc.p.mul(&r.p),
                    deg,
                }
            } else {
                self.pay(at, acc.p.term_count() as u64)?;
                match r.p.as_constant() {
                    Some(k) if k != 0.0 => Val {
                        p: acc.p.scale(1.0 / k),
                        deg: acc.deg,
                    },
                    Some(_) => return Err(self.err(at, "division by zero")),
                    None => {
                        return Err(self.err(
                            at,
                            "division by an expression in x, y, z is not a polynomial",
                        ))
                    }
                }
            };
        }
    }

    /// Every recursion of the grammar passes here, so the nesting is
    /// counted here.
    fn unary(&mut self) -> R<Val> {
        self.skip_ws();
        let at = self.pos;
        self.nesting.enter().map_err(|m| self.err(at, m))?;
        let v = self.unary_inner();
        self.nesting.leave();
        v
    }

    fn unary_inner(&mut self) -> R<Val> {
        match self.peek() {
            Some(b'-') => {
                self.pos += 1;
                let v = self.unary()?;
                Ok(Val {
                    p: v.p.scale(-1.0),
                    deg: v.deg,
                })
            }
            Some(b'+') => {
                self.pos += 1;
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> R<Val> {
        let base = self.atom()?;
        self.skip_ws();
        if self.peek() != Some(b'^') {
            return Ok(base);
        }
        let at = self.pos;
        self.pos += 1;
        self.skip_ws();
        let start = self.pos;
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.pos += 1;
        }
        let digits = std::str::from_utf8(&self.s[start..self.pos]).unwrap_or("");
        let fractional = matches!(self.peek(), Some(b'.' | b'e' | b'E'));
        if digits.is_empty() || fractional {
            self.pos = start;
            return Err(self.err(
                start,
                "an exponent must be a non-negative integer literal (a polynomial)",
            ));
        }
        let n: u64 = digits.parse().unwrap_or(u64::MAX);
        let deg = (base.deg as u64).saturating_mul(n);
        if deg > MAX_DEGREE as u64 {
            return Err(self.err(
                at,
                format!("the degree would be {deg}, more than {MAX_DEGREE}"),
            ));
        }
        self.skip_ws();
        if self.peek() == Some(b'^') {
            return Err(self.err(
                self.pos,
                "`a^b^c` is ambiguous; write `(a^b)^c` or `a^(b*c)`",
            ));
        }
        let n = if base.deg == 0 { n.min(4096) } else { n } as u32;
        let p = base
            .p
            .pow_within(n, &mut self.budget)
            .ok_or_else(|| self.expansion_error(at))?;
        if !p.is_finite() {
            return Err(self.err(at, "the power overflows"));
        }
        Ok(Val {
            p,
            deg: deg as usize,
        })
    }

    fn atom(&mut self) -> R<Val> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            None => Err(self.err(start, "unexpected end, expected a number, a name or `(`")),
            Some(b'(') => {
                self.pos += 1;
                let v = self.sum()?;
                self.skip_ws();
                if self.peek() != Some(b')') {
                    return Err(match self.peek() {
                        Some(c) => self.unexpected(c, "`)`"),
                        None => self.err(start, "this `(` is not closed"),
                    });
                }
                self.pos += 1;
                Ok(v)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => self.number(),
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => self.name(),
            Some(c) => Err(self.unexpected(c, "a number, a name or `(`")),
        }
    }

    fn number(&mut self) -> R<Val> {
        let start = self.pos;
        let digits = |p: &mut Self| {
            while p.peek().is_some_and(|c| c.is_ascii_digit()) {
                p.pos += 1;
            }
        };
        digits(self);
        if self.peek() == Some(b'.') {
            self.pos += 1;
            digits(self);
        }
        if matches!(self.peek(), Some(b'e' | b'E')) {
            let save = self.pos;
            self.pos += 1;
            if matches!(self.peek(), Some(b'+' | b'-')) {
                self.pos += 1;
            }
            let before = self.pos;
            digits(self);
            if self.pos == before {
                self.pos = save;
            }
        }
        let text = std::str::from_utf8(&self.s[start..self.pos]).unwrap_or("");
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Val {
                p: Trivariate::constant(v),
                deg: 0,
            }),
            _ => Err(self.err(start, format!("`{text}` is not a finite number"))),
        }
    }

    fn name(&mut self) -> R<Val> {
        let start = self.pos;
        while self
            .peek()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_')
        {
            self.pos += 1;
        }
        let name = std::str::from_utf8(&self.s[start..self.pos]).unwrap_or("");
        let save = self.pos;
        self.skip_ws();
        if self.peek() == Some(b'(') {
            return Err(self.err(
                start,
                format!("`{name}(...)`: functions are not polynomials; only + - * / ^ are allowed"),
            ));
        }
        self.pos = save;
        let axis = match name {
            "x" => Some(0),
            "y" => Some(1),
            "z" => Some(2),
            _ => None,
        };
        if let Some(a) = axis {
            return Ok(Val {
                p: Trivariate::variable(a),
                deg: 1,
            });
        }
        match self.params.iter().find(|(n, _)| n == name) {
            Some((_, v)) => Ok(Val {
                p: Trivariate::constant(*v),
                deg: 0,
            }),
            None => {
                let known: Vec<&str> = self.params.iter().map(|(n, _)| n.as_str()).collect();
                Err(self.err(
                    start,
                    format!(
                        "unknown name `{name}`; the variables are x, y, z{}",
                        if known.is_empty() {
                            " and there are no `params`".to_string()
                        } else {
                            format!(" and the params are {}", known.join(", "))
                        }
                    ),
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::DVec3;

    #[test]
    fn slide_equations_expand_correctly() {
        let params = vec![
            ("a".to_string(), 0.5),
            ("b".to_string(), 1.0),
            ("k".to_string(), 1.2),
        ];
        let f = parse(
            "(x^2+y^2+z^2-a*k^2)^2 - b*((z-k)^2-2*x^2)*((z+k)^2-2*y^2)",
            &params,
        )
        .unwrap();
        let p = DVec3::new(0.3, -0.7, 0.4);
        let (x, y, z) = (p.x, p.y, p.z);
        let want = (x * x + y * y + z * z - 0.5 * 1.44).powi(2)
            - ((z - 1.2).powi(2) - 2.0 * x * x) * ((z + 1.2).powi(2) - 2.0 * y * y);
        assert!((f.eval(p) - want).abs() < 1e-12);
        let g = parse("(x+y+z)^3 = x^3+y^3+z^3+1", &[]).unwrap();
        let want = (x + y + z).powi(3) - x.powi(3) - y.powi(3) - z.powi(3) - 1.0;
        assert!((g.eval(p) - want).abs() < 1e-12);
        assert_eq!(g.degree(), 3);
        let h = parse("-x^2/2 + 2e-1*y", &[]).unwrap();
        assert!((h.eval(p) - (-x * x / 2.0 + 0.2 * y)).abs() < 1e-15);
    }

    #[test]
    fn non_polynomials_are_refused_at_the_culprit() {
        let at = |s: &str| parse(s, &[]).unwrap_err().offset;
        assert_eq!(at("x^2 + sqrt(y)"), 6);
        assert_eq!(at("x^0.5"), 2);
        assert_eq!(at("x^-1"), 2);
        assert_eq!(at("1 / x"), 2);
        assert_eq!(at("x + q"), 4);
        assert_eq!(at("x^17"), 1);
        assert_eq!(at("(x+1)^9 * y^8"), 8);
        assert_eq!(at("|x|"), 0);
        assert_eq!(at("2x"), 1);
        assert_eq!(at("(x + 1"), 0);
        assert_eq!(at("5 = 5"), 0);
    }
}
