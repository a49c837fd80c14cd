//! Expression parser: text to an [`Expr`] tree (compiled once to a
//! [`Tape`]). Grammar, loosest first:
//!
//! ```text
//! equation := expr ('=' expr)?          // `a = b` means a - b
//! expr     := term (('+' | '-') term)*
//! term     := unary (('*' | '/') unary)*
//! unary    := ('-' | '+') unary | power
//! power    := atom ('^' unary)?          // right-associative; -x^2 = -(x^2)
//! atom     := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
//! ```
//!
//! Names: `x`, `y`, `z`, `pi`, `e`, the caller's parameters, and the
//! functions abs sqrt cbrt exp ln sin cos tan atan2 min max clamp hypot pow
//! floor sign, and the gradient noises `noise(x, y, z)`, `fbm(x, y, z,
//! octaves)`, `turbulence(x, y, z, octaves)` ([`super::noise`]). Errors
//! carry the byte offset of the offending token.
//!
//! [`parse_value`] reads the same grammar as a constant (a scene value such
//! as `r*2` or `sin(clock*pi)`): there `x`, `y`, `z` are ordinary names, every
//! name is resolved by the caller, and `rand(n)` / `rand(n, seed)` is a
//! uniform number in `[0, 1)` hashed from its arguments
//! ([`crate::math::hash::unit_hash`]); `keys(t, t0, v0, t1, v1, ...)` is
//! linear keyframe interpolation.
//!
//! The tree is only as deep as the nesting, which the parser bounds
//! ([`MAX_NESTING`](crate::shapes::nesting::MAX_NESTING)): a sum or product of any length is one flat
//! [`Expr::Chain`], so emitting, comparing and dropping a tree recurse at
//! most that deep.

use std::collections::HashMap;
use std::fmt;

use super::noise::{Noise, NoiseKind, MAX_OCTAVES};
use super::tape::{Node, Op, Tape, TapeBuilder};
use crate::shapes::nesting::Nesting;

#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Num(f64),
    Var(usize),
    Neg(Box<Expr>),
    /// `a - b` of an equation `a = b`, or `a ^ b`.
    Bin(char, Box<Expr>, Box<Expr>),
    /// `first op e1 op e2 ...` of one precedence level (`+ -` or `* /`),
    /// evaluated left to right.
    Chain(Box<Expr>, Vec<(char, Expr)>),
    Call(&'static str, Vec<Expr>),
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// Byte offset into the expression.
    pub pos: usize,
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at character {}: {}", self.pos + 1, self.message)
    }
}

impl std::error::Error for ParseError {}

/// (name, arity); arity 0 marks a variadic min/max (at least 2).
const FUNCTIONS: &[(&str, usize)] = &[
    ("abs", 1),
    ("sqrt", 1),
    ("cbrt", 1),
    ("exp", 1),
    ("ln", 1),
    ("sin", 1),
    ("cos", 1),
    ("tan", 1),
    ("floor", 1),
    ("sign", 1),
    ("atan2", 2),
    ("hypot", 2),
    ("pow", 2),
    ("min", 0),
    ("max", 0),
    ("clamp", 3),
    ("noise", 3),
    ("fbm", 4),
    ("turbulence", 4),
];

/// The noise function a call names, its octave count checked: `noise` is
/// one octave of fBm; `fbm` and `turbulence` take the octaves as a constant
/// fourth argument.
fn noise_of(f: &str, args: &[Expr]) -> Result<Option<Noise>, String> {
    let kind = match f {
        "noise" => {
            return Ok(Some(Noise {
                kind: NoiseKind::Fbm,
                octaves: 1,
            }))
        }
        "fbm" => NoiseKind::Fbm,
        "turbulence" => NoiseKind::Turbulence,
        _ => return Ok(None),
    };
    match args.get(3).and_then(constant_value) {
        Some(o) if o >= 1.0 && o <= MAX_OCTAVES as f64 && o.fract() == 0.0 => Ok(Some(Noise {
            kind,
            octaves: o as u8,
        })),
        _ => Err(format!(
            "the octaves of `{f}` (its fourth argument) must be a whole number in 1..={MAX_OCTAVES}, without x, y or z"
        )),
    }
}

/// A name's value for [`parse_value`], or why it has none.
pub type Resolve<'a> = &'a dyn Fn(&str) -> Result<f64, String>;

/// How the parser reads names that are not functions.
#[derive(Clone, Copy)]
enum Names<'a> {
    /// An equation: `x`, `y`, `z` are its variables, parameters constants.
    Equation(&'a HashMap<String, f64>),
    /// A constant value: every name is resolved by the caller.
    Value(Resolve<'a>),
}

struct Parser<'a> {
    s: &'a [u8],
    pos: usize,
    names: Names<'a>,
    nesting: Nesting,
}

type Res<T> = Result<T, ParseError>;

impl Parser<'_> {
    fn err<T>(&self, pos: usize, message: impl Into<String>) -> Res<T> {
        Err(ParseError {
            pos,
            message: message.into(),
        })
    }

    fn skip(&mut self) {
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip();
        self.s.get(self.pos).copied()
    }

    fn eat(&mut self, c: u8) -> bool {
        if self.peek() == Some(c) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn equation(&mut self) -> Res<Expr> {
        let lhs = self.expr()?;
        let e = if self.eat(b'=') {
            let rhs = self.expr()?;
            if rhs == Expr::Num(0.0) {
                lhs
            } else {
                Expr::Bin('-', Box::new(lhs), Box::new(rhs))
            }
        } else {
            lhs
        };
        if let Some(c) = self.peek() {
            return self.err(self.pos, format!("unexpected `{}`", c as char));
        }
        Ok(e)
    }

    /// `operand (op operand)*` with `ops` one precedence level, as a
    /// chain (or the operand alone).
    fn chain(&mut self, ops: [u8; 2], operand: fn(&mut Self) -> Res<Expr>) -> Res<Expr> {
        let first = operand(self)?;
        let mut rest = Vec::new();
        while let Some(c) = self.peek().filter(|c| ops.contains(c)) {
            let at = self.pos;
            self.pos += 1;
            let e = operand(self)?;
            if c == b'/' && constant_value(&e) == Some(0.0) {
                // The algebraic parser's rule: a quotient by zero is no
                // function, and its infinities leave the solver nothing to
                // prune (it spends the whole budget on every ray).
                return self.err(at, "division by zero");
            }
            rest.push((c as char, e));
        }
        Ok(if rest.is_empty() {
            first
        } else {
            Expr::Chain(Box::new(first), rest)
        })
    }

    fn expr(&mut self) -> Res<Expr> {
        self.chain([b'+', b'-'], Self::term)
    }

    fn term(&mut self) -> Res<Expr> {
        self.chain([b'*', b'/'], Self::unary)
    }

    /// Every recursion of the grammar passes here, so the nesting is
    /// counted here.
    fn unary(&mut self) -> Res<Expr> {
        self.skip();
        let at = self.pos;
        if let Err(m) = self.nesting.enter() {
            return self.err(at, m);
        }
        let e = self.unary_inner();
        self.nesting.leave();
        e
    }

    fn unary_inner(&mut self) -> Res<Expr> {
        if self.eat(b'-') {
            return Ok(Expr::Neg(Box::new(self.unary()?)));
        }
        if self.eat(b'+') {
            return self.unary();
        }
        self.power()
    }

    fn power(&mut self) -> Res<Expr> {
        let base = self.atom()?;
        if self.eat(b'^') {
            return Ok(Expr::Bin('^', Box::new(base), Box::new(self.unary()?)));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Res<Expr> {
        let start = match self.peek() {
            None => return self.err(self.s.len(), "unexpected end of expression"),
            Some(_) => self.pos,
        };
        let c = self.s[start];
        if c == b'(' {
            self.pos += 1;
            let e = self.expr()?;
            if !self.eat(b')') {
                return self.err(self.pos, "expected `)`");
            }
            return Ok(e);
        }
        if c.is_ascii_digit() || c == b'.' {
            return self.number(start);
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            while self.pos < self.s.len()
                && (self.s[self.pos].is_ascii_alphanumeric() || self.s[self.pos] == b'_')
            {
                self.pos += 1;
            }
            let name = std::str::from_utf8(&self.s[start..self.pos]).unwrap_or("");
            return self.name(name, start);
        }
        self.err(start, format!("unexpected `{}`", c as char))
    }

    fn number(&mut self, start: usize) -> Res<Expr> {
        let s = self.s;
        let mut i = start;
        while i < s.len() && (s[i].is_ascii_digit() || s[i] == b'.') {
            i += 1;
        }
        if i < s.len() && (s[i] == b'e' || s[i] == b'E') {
            let mut j = i + 1;
            if j < s.len() && (s[j] == b'+' || s[j] == b'-') {
                j += 1;
            }
            if j < s.len() && s[j].is_ascii_digit() {
                while j < s.len() && s[j].is_ascii_digit() {
                    j += 1;
                }
                i = j;
            }
        }
        let text = std::str::from_utf8(&s[start..i]).unwrap_or("");
        self.pos = i;
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Expr::Num(v)),
            _ => self.err(start, format!("bad number `{text}`")),
        }
    }

    /// `(expr, expr, ...)` after a function's name.
    fn arguments(&mut self, f: &str) -> Res<Vec<Expr>> {
        if !self.eat(b'(') {
            return self.err(self.pos, format!("expected `(` after `{f}`"));
        }
        let mut args = vec![self.expr()?];
        while self.eat(b',') {
            args.push(self.expr()?);
        }
        if !self.eat(b')') {
            return self.err(self.pos, "expected `,` or `)`");
        }
        Ok(args)
    }

    /// A call of the function `f` taking `arity` arguments (0: at least 2).
    fn call(&mut self, f: &'static str, arity: usize, start: usize) -> Res<Expr> {
        let args = self.arguments(f)?;
        let ok = if arity == 0 {
            args.len() >= 2
        } else {
            args.len() == arity
        };
        if !ok {
            let want = if arity == 0 {
                "at least 2".to_string()
            } else {
                arity.to_string()
            };
            return self.err(
                start,
                format!("`{f}` takes {want} arguments, got {}", args.len()),
            );
        }
        if let Err(m) = noise_of(f, &args) {
            return self.err(start, m);
        }
        Ok(Expr::Call(f, args))
    }

    fn name(&mut self, name: &str, start: usize) -> Res<Expr> {
        let params = match self.names {
            Names::Equation(params) => params,
            Names::Value(resolve) => return self.value_name(name, start, resolve),
        };
        match name {
            "x" => return Ok(Expr::Var(0)),
            "y" => return Ok(Expr::Var(1)),
            "z" => return Ok(Expr::Var(2)),
            _ => {}
        }
        if let Some(&(f, arity)) = FUNCTIONS.iter().find(|(f, _)| *f == name) {
            return self.call(f, arity, start);
        }
        if let Some(&v) = params.get(name) {
            return Ok(Expr::Num(v));
        }
        match name {
            "pi" => Ok(Expr::Num(std::f64::consts::PI)),
            "e" => Ok(Expr::Num(std::f64::consts::E)),
            _ => {
                let mut known: Vec<&str> = params.keys().map(String::as_str).collect();
                known.sort_unstable();
                self.err(
                    start,
                    format!(
                        "unknown name `{name}` (variables x, y, z; constants pi, e; parameters: {})",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                )
            }
        }
    }
}

impl Parser<'_> {
    /// A name in a constant value: a function (folded to its value, so the
    /// whole tree is a constant), `pi`, `e`, or what `resolve` says.
    fn value_name(&mut self, name: &str, start: usize, resolve: Resolve) -> Res<Expr> {
        if name == "rand" {
            let args = self.arguments(name)?;
            if args.len() > 2 {
                return self.err(
                    start,
                    format!("`rand` takes 1 or 2 arguments, got {}", args.len()),
                );
            }
            let v: Vec<f64> = args.iter().filter_map(constant_value).collect();
            return match v[..] {
                [n] => Ok(Expr::Num(crate::math::hash::unit_hash(n, 0.0))),
                [n, seed] => Ok(Expr::Num(crate::math::hash::unit_hash(n, seed))),
                _ => self.err(start, "an argument of `rand` is undefined"),
            };
        }
        if name == "keys" {
            let args = self.arguments(name)?;
            let v: Vec<f64> = args.iter().filter_map(constant_value).collect();
            return match keys(&v, args.len()) {
                Ok(v) => Ok(Expr::Num(v)),
                Err(m) => self.err(start, m),
            };
        }
        if let Some(&(f, arity)) = FUNCTIONS.iter().find(|(f, _)| *f == name) {
            return self.call(f, arity, start);
        }
        match name {
            "pi" => Ok(Expr::Num(std::f64::consts::PI)),
            "e" => Ok(Expr::Num(std::f64::consts::E)),
            _ => match resolve(name) {
                Ok(v) => Ok(Expr::Num(v)),
                Err(m) => self.err(start, m),
            },
        }
    }
}

/// `keys(t, t0, v0, t1, v1, ...)`: the piecewise-linear function through
/// the keys `(t_k, v_k)` (times strictly increasing) at `t`, the end values
/// held before the first key and after the last. `v` holds the arguments'
/// values, `n` how many were written (an undefined one is missing from `v`).
fn keys(v: &[f64], n: usize) -> Result<f64, String> {
    if v.len() != n {
        return Err("an argument of `keys` is undefined".to_string());
    }
    let Some((&t, pairs)) = v
        .split_first()
        .filter(|(_, p)| p.len() >= 2 && p.len() % 2 == 0)
    else {
        return Err(format!(
            "`keys` takes a time and pairs `time, value`: `keys(clock, 0, 1, 2, 3)`, got {n} arguments"
        ));
    };
    let k: Vec<(f64, f64)> = pairs.chunks(2).map(|p| (p[0], p[1])).collect();
    if k.windows(2).any(|w| !(w[0].0 < w[1].0)) {
        return Err("the key times of `keys` must increase".to_string());
    }
    let last = k.len() - 1;
    if t <= k[0].0 {
        return Ok(k[0].1);
    }
    if t >= k[last].0 {
        return Ok(k[last].1);
    }
    let i = k.partition_point(|(kt, _)| *kt <= t) - 1;
    let ((t0, v0), (t1, v1)) = (k[i], k[i + 1]);
    let u = (t - t0) / (t1 - t0);
    Ok(v0 + u * (v1 - v0))
}

/// Parses a constant value (no variables: every name is resolved by
/// `resolve`, `x`, `y`, `z` included) and computes it as the tape's constant
/// folding would. An undefined result (`sqrt(-1)`) is NaN; the caller
/// decides what a non-finite value means.
pub fn parse_value(text: &str, resolve: Resolve) -> Result<f64, ParseError> {
    let mut p = Parser {
        s: text.as_bytes(),
        pos: 0,
        names: Names::Value(resolve),
        nesting: Nesting::default(),
    };
    let e = p.equation()?;
    if text.contains('=') {
        return Err(ParseError {
            pos: text.find('=').unwrap_or(0),
            message: "a value is an expression, not an equation".to_string(),
        });
    }
    Ok(constant_value(&e).unwrap_or(f64::NAN))
}

/// Parses an expression or equation; parameters are substituted as
/// constants.
pub fn parse(text: &str, params: &HashMap<String, f64>) -> Result<Expr, ParseError> {
    for (name, _) in params.iter() {
        if ["x", "y", "z"].contains(&name.as_str()) || FUNCTIONS.iter().any(|(f, _)| f == name) {
            return Err(ParseError {
                pos: 0,
                message: format!("parameter `{name}` shadows a variable or function"),
            });
        }
    }
    let mut p = Parser {
        s: text.as_bytes(),
        pos: 0,
        names: Names::Equation(params),
        nesting: Nesting::default(),
    };
    p.equation()
}

/// Emits `e` into `b`.
pub fn emit(b: &mut TapeBuilder, e: &Expr) -> Node {
    match e {
        Expr::Num(v) => b.konst(*v),
        Expr::Var(0) => b.x(),
        Expr::Var(1) => b.y(),
        Expr::Var(_) => b.z(),
        Expr::Neg(a) => {
            let a = emit(b, a);
            b.neg(a)
        }
        Expr::Bin(op, l, r) => {
            let (l, r) = (emit(b, l), emit(b, r));
            binary(b, *op, l, r)
        }
        Expr::Chain(first, rest) => rest.iter().fold(emit(b, first), |acc, (op, e)| {
            let r = emit(b, e);
            binary(b, *op, acc, r)
        }),
        Expr::Call(f, args) => {
            let a: Vec<Node> = args.iter().map(|x| emit(b, x)).collect();
            if let Ok(Some(n)) = noise_of(f, args) {
                return b.noise(a[0], a[1], a[2], n);
            }
            match *f {
                "abs" => b.abs(a[0]),
                "sqrt" => b.sqrt(a[0]),
                "cbrt" => b.push(Op::Cbrt(a[0].0)),
                "exp" => b.push(Op::Exp(a[0].0)),
                "ln" => b.push(Op::Ln(a[0].0)),
                "sin" => b.push(Op::Sin(a[0].0)),
                "cos" => b.push(Op::Cos(a[0].0)),
                "tan" => b.push(Op::Tan(a[0].0)),
                "floor" => b.push(Op::Floor(a[0].0)),
                "sign" => b.push(Op::Sign(a[0].0)),
                "atan2" => b.push(Op::Atan2(a[0].0, a[1].0)),
                "hypot" => {
                    let (x2, y2) = (b.powc(a[0], 2.0), b.powc(a[1], 2.0));
                    let s = b.add(x2, y2);
                    b.sqrt(s)
                }
                "pow" => b.pow(a[0], a[1]),
                "min" => a[1..].iter().fold(a[0], |m, &n| b.min(m, n)),
                "max" => a[1..].iter().fold(a[0], |m, &n| b.max(m, n)),
                // clamp(v, lo, hi) = min(max(v, lo), hi)
                _ => {
                    let m = b.max(a[0], a[1]);
                    b.min(m, a[2])
                }
            }
        }
    }
}

/// Whether `e` names x, y or z.
fn has_variable(e: &Expr) -> bool {
    match e {
        Expr::Num(_) => false,
        Expr::Var(_) => true,
        Expr::Neg(a) => has_variable(a),
        Expr::Bin(_, l, r) => has_variable(l) || has_variable(r),
        Expr::Chain(first, rest) => {
            has_variable(first) || rest.iter().any(|(_, e)| has_variable(e))
        }
        Expr::Call(_, args) => args.iter().any(has_variable),
    }
}

/// The value of an expression without variables (folded as the tape
/// would fold it), else `None`.
fn constant_value(e: &Expr) -> Option<f64> {
    if has_variable(e) {
        return None;
    }
    fold(e)
}

/// [`emit`] and the builder's constant folding in one walk, without a
/// tape: each node is the same `Num for f64` operation the folded op
/// would be, and, as in the builder, a NaN anywhere leaves the whole
/// expression unfolded (`None`). Scene values are computed this way, tens
/// of thousands per loop (`tests::folding_matches_the_tape`).
fn fold(e: &Expr) -> Option<f64> {
    use crate::implicit::dual::Num;
    let defined = |v: f64| (!v.is_nan()).then_some(v);
    // `a ^ p` as `TapeBuilder::pow`: 1 and 2 are exact special cases.
    let pow = |a: f64, p: f64| {
        defined(if p == 1.0 {
            a
        } else if p == 2.0 {
            a.sqr()
        } else {
            Num::powf(a, p)
        })
    };
    let binary = |op: char, l: f64, r: f64| match op {
        '+' => defined(l + r),
        '-' => defined(l - r),
        '*' => defined(l * r),
        '/' => defined(l / r),
        _ => pow(l, r),
    };
    match e {
        Expr::Num(v) => defined(*v),
        Expr::Var(_) => None,
        Expr::Neg(a) => defined(-fold(a)?),
        Expr::Bin(op, l, r) => binary(*op, fold(l)?, fold(r)?),
        Expr::Chain(first, rest) => rest
            .iter()
            .try_fold(fold(first)?, |acc, (op, e)| binary(*op, acc, fold(e)?)),
        Expr::Call(f, args) => {
            let a: Vec<f64> = args.iter().map(fold).collect::<Option<_>>()?;
            if let Ok(Some(n)) = noise_of(f, args) {
                return defined(Num::noise(a[0], a[1], a[2], &n));
            }
            defined(match *f {
                "abs" => Num::abs(a[0]),
                "sqrt" => Num::sqrt(a[0]),
                "cbrt" => Num::cbrt(a[0]),
                "exp" => Num::exp(a[0]),
                "ln" => Num::ln(a[0]),
                "sin" => Num::sin(a[0]),
                "cos" => Num::cos(a[0]),
                "tan" => Num::tan(a[0]),
                "floor" => Num::floor(a[0]),
                "sign" => Num::sign(a[0]),
                "atan2" => Num::atan2(a[0], a[1]),
                "hypot" => {
                    let s = defined(a[0].sqr())? + defined(a[1].sqr())?;
                    Num::sqrt(defined(s)?)
                }
                "pow" => pow(a[0], a[1])?,
                "min" => a[1..]
                    .iter()
                    .try_fold(a[0], |m, &n| defined(Num::min(m, n)))?,
                "max" => a[1..]
                    .iter()
                    .try_fold(a[0], |m, &n| defined(Num::max(m, n)))?,
                _ => Num::min(defined(Num::max(a[0], a[1]))?, a[2]),
            })
        }
    }
}

fn binary(b: &mut TapeBuilder, op: char, l: Node, r: Node) -> Node {
    match op {
        '+' => b.add(l, r),
        '-' => b.sub(l, r),
        '*' => b.mul(l, r),
        '/' => b.div(l, r),
        _ => b.pow(l, r),
    }
}

/// Parses and compiles in one go.
pub fn compile(text: &str, params: &HashMap<String, f64>) -> Result<Tape, ParseError> {
    let e = parse(text, params)?;
    let mut b = TapeBuilder::new();
    let out = emit(&mut b, &e);
    Ok(b.finish(out))
}

/// The factors of a top-level product (`a * b * c`), else `[e]`. A
/// quotient binds left to right, so `a * b / c * d` has the factors
/// `a * b / c` and `d`.
pub fn factors(e: &Expr) -> Vec<Expr> {
    match e {
        Expr::Chain(first, rest) if rest[0].0 == '*' || rest[0].0 == '/' => {
            let split = rest.iter().rposition(|(op, _)| *op == '/');
            let (head, tail) = match split {
                None => (factors(first), &rest[..]),
                Some(k) => (
                    vec![Expr::Chain(first.clone(), rest[..=k].to_vec())],
                    &rest[k + 1..],
                ),
            };
            let mut v = head;
            for (_, f) in tail {
                v.extend(factors(f));
            }
            v
        }
        _ => vec![e.clone()],
    }
}

/// Whether `name` is a function of the expression language (`rand` of
/// constant values included).
pub fn is_function(name: &str) -> bool {
    name == "rand" || name == "keys" || FUNCTIONS.iter().any(|(f, _)| *f == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tape builder's folding of a constant expression.
    fn tape_fold(e: &Expr) -> Option<f64> {
        let mut b = TapeBuilder::new();
        let n = emit(&mut b, e);
        b.constant(n)
    }

    #[test]
    fn folding_matches_the_tape() {
        let none = HashMap::new();
        for text in [
            "1 + 2 * 3 - 4 / 5",
            "-2^2 + 2^0.5 + 3^1 + (-8)^(1/3)",
            "sqrt(2) * sin(pi / 3) + cos(1) - tan(0.3) + exp(1.5) + ln(3)",
            "abs(-3) + cbrt(-27) + floor(-2.5) + sign(-4) + atan2(1, -2)",
            "hypot(3, 4) + pow(2, 10) + min(3, 1, 2) + max(3, 1, 2) + clamp(5, 0, 1)",
            "sqrt(-1)",
            "max(sqrt(-1), 2)",
            "ln(0)",
            "abs(-2) / -2",
            "sqrt(abs(-2) / 2)",
            "1e300 * 1e300 - 1e300 * 1e300",
            "noise(0.3, 0.2, 0.1) + fbm(1.5, -2.25, 3.1, 6) - turbulence(0.1, 0.2, 0.3, 4)",
        ] {
            let e = parse(text, &none).unwrap();
            let (a, b) = (fold(&e), tape_fold(&e));
            assert_eq!(
                a.map(f64::to_bits),
                b.map(f64::to_bits),
                "{text}: {a:?} {b:?}"
            );
        }
    }
}
