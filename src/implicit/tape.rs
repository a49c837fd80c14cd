//! A compiled expression: a flat, SSA-ordered instruction list. Slot `i`
//! holds the value of instruction `i`; operands always name earlier slots,
//! so evaluation is one forward pass over a `Vec` with no tree walk and no
//! allocation (the caller keeps the slot buffer). The builder folds
//! constants and shares identical subexpressions (hash-consing), so
//! `abs(u)/u` with two spellings of `u` still evaluates `u` once.

use std::collections::HashMap;

use super::dual::Num;
use super::noise::{Noise, NoiseKind};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    Const(f64),
    X,
    Y,
    Z,
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Sqr(u32),
    Abs(u32),
    Sqrt(u32),
    Cbrt(u32),
    Exp(u32),
    Ln(u32),
    Sin(u32),
    Cos(u32),
    Tan(u32),
    Floor(u32),
    Sign(u32),
    /// `x^p` for a constant `p`.
    PowC(u32, f64),
    Pow(u32, u32),
    Atan2(u32, u32),
    Min(u32, u32),
    Max(u32, u32),
    /// `|u| / u`: the sign of `u`, undefined (NaN) at 0. The builder turns
    /// `abs(u)/u` into it so the interval knows the result is ±1.
    Unit(u32),
    /// `sqrt(|u| / u)`: 1 where `u > 0`, undefined elsewhere — the "mask"
    /// idiom of plotted equations (the Batman equation).
    Mask(u32),
    /// `u * c` for a constant `c` (only in a finished tape; see `lower.rs`).
    MulC(u32, f64),
    /// `u + c` for a constant `c` (only in a finished tape).
    AddC(u32, f64),
    /// `sin u` and `cos u` into two consecutive slots (only in a finished
    /// tape).
    SinCos(u32),
    /// Gradient noise of the three operands (`super::noise`).
    Noise(u32, u32, u32, Noise),
}

/// Hashable key of an op (f64 by bits) for hash-consing.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Key(u8, u32, u32, u64);

/// The key of a noise op: its third operand and its kind and octaves.
fn noise_key(c: u32, n: Noise) -> u64 {
    let kind = match n.kind {
        NoiseKind::Fbm => 0,
        NoiseKind::Turbulence => 1,
    };
    (c as u64) << 16 | (kind as u64) << 8 | n.octaves as u64
}

fn key(op: &Op) -> Key {
    use Op::*;
    match *op {
        Const(c) => Key(0, 0, 0, c.to_bits()),
        X => Key(1, 0, 0, 0),
        Y => Key(2, 0, 0, 0),
        Z => Key(3, 0, 0, 0),
        Add(a, b) => Key(4, a.min(b), a.max(b), 0),
        Sub(a, b) => Key(5, a, b, 0),
        Mul(a, b) => Key(6, a.min(b), a.max(b), 0),
        Div(a, b) => Key(7, a, b, 0),
        Neg(a) => Key(8, a, 0, 0),
        Sqr(a) => Key(9, a, 0, 0),
        Abs(a) => Key(10, a, 0, 0),
        Sqrt(a) => Key(11, a, 0, 0),
        Cbrt(a) => Key(12, a, 0, 0),
        Exp(a) => Key(13, a, 0, 0),
        Ln(a) => Key(14, a, 0, 0),
        Sin(a) => Key(15, a, 0, 0),
        Cos(a) => Key(16, a, 0, 0),
        Tan(a) => Key(17, a, 0, 0),
        Floor(a) => Key(18, a, 0, 0),
        Sign(a) => Key(19, a, 0, 0),
        PowC(a, p) => Key(20, a, 0, p.to_bits()),
        Pow(a, b) => Key(21, a, b, 0),
        Atan2(a, b) => Key(22, a, b, 0),
        Min(a, b) => Key(23, a.min(b), a.max(b), 0),
        Max(a, b) => Key(24, a.min(b), a.max(b), 0),
        Unit(a) => Key(25, a, 0, 0),
        Mask(a) => Key(26, a, 0, 0),
        MulC(a, c) => Key(27, a, 0, c.to_bits()),
        AddC(a, c) => Key(28, a, 0, c.to_bits()),
        SinCos(a) => Key(29, a, 0, 0),
        Noise(a, b, c, n) => Key(30, a, b, noise_key(c, n)),
    }
}

/// A handle to a builder slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Node(pub u32);

#[derive(Default)]
pub struct TapeBuilder {
    ops: Vec<Op>,
    seen: HashMap<Key, u32>,
}

impl TapeBuilder {
    pub fn new() -> Self {
        Self::default()
    }

    /// The value of `n` if it folded to a constant.
    pub fn constant(&self, n: Node) -> Option<f64> {
        self.constant_of(n)
    }

    fn constant_of(&self, n: Node) -> Option<f64> {
        match self.ops[n.0 as usize] {
            Op::Const(c) => Some(c),
            _ => None,
        }
    }

    fn op(&self, n: u32) -> Op {
        self.ops[n as usize]
    }

    /// Sign-normalising rewrites, exact in IEEE arithmetic: `c - w` becomes
    /// `-(w - c)`, negations move out of products and quotients, then
    /// `|u| / u` is `Unit(u)` and `sqrt(Unit(u))` is `Mask(u)`. So
    /// `|(a-1)(a-.75)| / ((1-a)(a-.75))` is recognised as `-Unit(u)` and its
    /// square root as `Mask(-u)`.
    fn rewrite(&mut self, op: Op) -> Option<Node> {
        use Op::*;
        let is_const = |b: &Self, n: u32| matches!(b.op(n), Const(_));
        match op {
            Neg(a) => {
                if let Neg(x) = self.op(a) {
                    return Some(Node(x));
                }
            }
            Sub(a, b) if is_const(self, a) && !is_const(self, b) => {
                let s = self.push(Sub(b, a));
                return Some(self.push(Neg(s.0)));
            }
            Mul(a, b) | Div(a, b) => {
                let rebuild = |x: u32, y: u32| match op {
                    Mul(..) => Mul(x, y),
                    _ => Div(x, y),
                };
                if let Neg(x) = self.op(a) {
                    let m = self.push(rebuild(x, b));
                    return Some(self.push(Neg(m.0)));
                }
                if let Neg(y) = self.op(b) {
                    let m = self.push(rebuild(a, y));
                    return Some(self.push(Neg(m.0)));
                }
                if let (Div(..), Abs(x)) = (op, self.op(a)) {
                    if x == b {
                        return Some(self.push(Unit(b)));
                    }
                }
            }
            Sqrt(a) => match self.op(a) {
                Unit(u) => return Some(self.push(Mask(u))),
                Neg(n) => {
                    if let Unit(u) = self.op(n) {
                        let m = self.push(Neg(u));
                        return Some(self.push(Mask(m.0)));
                    }
                }
                _ => {}
            },
            _ => {}
        }
        None
    }

    /// Appends an op, folding it if all operands are constants.
    pub fn push(&mut self, op: Op) -> Node {
        if let Some(n) = self.rewrite(op) {
            return n;
        }
        if let Some(c) = self.fold(&op) {
            if !c.is_nan() {
                return self.push_raw(Op::Const(c));
            }
        }
        self.push_raw(op)
    }

    fn push_raw(&mut self, op: Op) -> Node {
        let k = key(&op);
        if let Some(&i) = self.seen.get(&k) {
            return Node(i);
        }
        let i = self.ops.len() as u32;
        self.ops.push(op);
        self.seen.insert(k, i);
        Node(i)
    }

    fn fold(&self, op: &Op) -> Option<f64> {
        let c = |i: u32| self.constant_of(Node(i));
        let mut args = [0u32; 3];
        let n = operands(op, &mut args);
        if n == 0 {
            return None;
        }
        for &a in &args[..n] {
            c(a)?;
        }
        let slots: Vec<f64> = self
            .ops
            .iter()
            .map(|o| if let Op::Const(v) = o { *v } else { 0.0 })
            .collect();
        Some(eval_op(op, &slots, [0.0; 3]))
    }

    pub fn konst(&mut self, c: f64) -> Node {
        self.push(Op::Const(c))
    }
    pub fn x(&mut self) -> Node {
        self.push(Op::X)
    }
    pub fn y(&mut self) -> Node {
        self.push(Op::Y)
    }
    pub fn z(&mut self) -> Node {
        self.push(Op::Z)
    }
    pub fn add(&mut self, a: Node, b: Node) -> Node {
        self.push(Op::Add(a.0, b.0))
    }
    pub fn sub(&mut self, a: Node, b: Node) -> Node {
        self.push(Op::Sub(a.0, b.0))
    }
    pub fn mul(&mut self, a: Node, b: Node) -> Node {
        self.push(Op::Mul(a.0, b.0))
    }
    pub fn div(&mut self, a: Node, b: Node) -> Node {
        self.push(Op::Div(a.0, b.0))
    }
    pub fn neg(&mut self, a: Node) -> Node {
        self.push(Op::Neg(a.0))
    }
    pub fn abs(&mut self, a: Node) -> Node {
        self.push(Op::Abs(a.0))
    }
    pub fn sqrt(&mut self, a: Node) -> Node {
        self.push(Op::Sqrt(a.0))
    }
    pub fn min(&mut self, a: Node, b: Node) -> Node {
        self.push(Op::Min(a.0, b.0))
    }
    pub fn max(&mut self, a: Node, b: Node) -> Node {
        self.push(Op::Max(a.0, b.0))
    }
    /// `a^p` for constant `p`; `p = 2` becomes the tighter `Sqr`.
    pub fn powc(&mut self, a: Node, p: f64) -> Node {
        if p == 1.0 {
            a
        } else if p == 2.0 {
            self.push(Op::Sqr(a.0))
        } else {
            self.push(Op::PowC(a.0, p))
        }
    }
    /// Noise of `x`, `y`, `z` (`super::noise`).
    pub fn noise(&mut self, x: Node, y: Node, z: Node, n: Noise) -> Node {
        self.push(Op::Noise(x.0, y.0, z.0, n))
    }
    /// `a^b`, with a constant exponent compiled to `PowC`.
    pub fn pow(&mut self, a: Node, b: Node) -> Node {
        match self.constant_of(b) {
            Some(p) => self.powc(a, p),
            None => self.push(Op::Pow(a.0, b.0)),
        }
    }

    /// Finishes the tape with `out` as its result (see [`super::lower`]).
    pub fn finish(self, out: Node) -> Tape {
        super::lower::lower(&self.ops, out.0)
    }
}

pub(super) fn operands(op: &Op, out: &mut [u32; 3]) -> usize {
    use Op::*;
    match *op {
        Const(_) | X | Y | Z => 0,
        Noise(a, b, c, _) => {
            *out = [a, b, c];
            3
        }
        Add(a, b)
        | Sub(a, b)
        | Mul(a, b)
        | Div(a, b)
        | Pow(a, b)
        | Atan2(a, b)
        | Min(a, b)
        | Max(a, b) => {
            out[..2].copy_from_slice(&[a, b]);
            2
        }
        Neg(a)
        | Sqr(a)
        | Abs(a)
        | Sqrt(a)
        | Cbrt(a)
        | Exp(a)
        | Ln(a)
        | Sin(a)
        | Cos(a)
        | Tan(a)
        | Floor(a)
        | Sign(a)
        | PowC(a, _)
        | Unit(a)
        | Mask(a)
        | MulC(a, _)
        | AddC(a, _)
        | SinCos(a) => {
            out[0] = a;
            1
        }
    }
}

#[inline(always)]
fn eval_op<T: Num>(op: &Op, s: &[T], xyz: [T; 3]) -> T {
    use Op::*;
    let g = |i: u32| s[i as usize];
    match *op {
        Const(c) => T::konst(c),
        X => xyz[0],
        Y => xyz[1],
        Z => xyz[2],
        Add(a, b) => g(a).add(g(b)),
        Sub(a, b) => g(a).sub(g(b)),
        Mul(a, b) => g(a).mul(g(b)),
        Div(a, b) => g(a).div(g(b)),
        Neg(a) => g(a).neg(),
        Sqr(a) => g(a).sqr(),
        Abs(a) => g(a).abs(),
        Sqrt(a) => g(a).sqrt(),
        Cbrt(a) => g(a).cbrt(),
        Exp(a) => g(a).exp(),
        Ln(a) => g(a).ln(),
        Sin(a) => g(a).sin(),
        Cos(a) => g(a).cos(),
        Tan(a) => g(a).tan(),
        Floor(a) => g(a).floor(),
        Sign(a) => g(a).sign(),
        PowC(a, p) => g(a).powf(p),
        Pow(a, b) => g(a).pow(g(b)),
        Atan2(a, b) => g(a).atan2(g(b)),
        Min(a, b) => g(a).min(g(b)),
        Max(a, b) => g(a).max(g(b)),
        Unit(a) => g(a).unit(),
        Mask(a) => g(a).mask(),
        MulC(a, c) => g(a).mul_c(c),
        AddC(a, c) => g(a).add_c(c),
        // Two results: `Tape::eval` handles it.
        SinCos(a) => g(a).sin(),
        Noise(a, b, c, n) => T::noise(g(a), g(b), g(c), &n),
    }
}

/// Whether `op` maps every real input to a real output continuously: no
/// domain edge (sqrt, ln, real powers, division), pole (tan) or jump
/// (floor, sign, atan2's branch cut, the masks).
fn continuous_everywhere(op: &Op) -> bool {
    use Op::*;
    match *op {
        Const(_) | X | Y | Z | Add(..) | Sub(..) | Mul(..) | Neg(_) | Sqr(_) | Abs(_) | Cbrt(_)
        | Exp(_) | Sin(_) | Cos(_) | SinCos(_) | Min(..) | Max(..) | MulC(..) | AddC(..)
        | Noise(..) => true,
        PowC(_, p) => p >= 0.0 && p.fract() == 0.0,
        Div(..) | Sqrt(_) | Ln(_) | Tan(_) | Floor(_) | Sign(_) | Pow(..) | Atan2(..) | Unit(_)
        | Mask(_) => false,
    }
}

/// A compiled function `F(x, y, z)`: instructions in SSA order, each
/// writing one slot (`SinCos` two).
#[derive(Clone, Debug, PartialEq)]
pub struct Tape {
    ops: Vec<Op>,
    slots: usize,
    out: u32,
    continuous: bool,
}

impl Tape {
    /// `ops` must name only earlier slots, and `out` a slot they write.
    pub(super) fn from_parts(ops: Vec<Op>, slots: usize, out: u32) -> Self {
        let continuous = ops.iter().all(continuous_everywhere);
        Self {
            ops,
            slots,
            out,
            continuous,
        }
    }

    /// Whether the function is defined and continuous on all of R³ (in exact
    /// arithmetic), so that opposite signs at two points prove a zero
    /// between them.
    pub fn is_continuous(&self) -> bool {
        self.continuous
    }

    pub fn ops(&self) -> &[Op] {
        &self.ops
    }

    pub fn len(&self) -> usize {
        self.ops.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Evaluates over any [`Num`]; `slots` is reused scratch space, sized
    /// once (its old values are never read: every operand names a slot
    /// written earlier in the same pass).
    #[inline]
    pub fn eval<T: Num>(&self, x: T, y: T, z: T, slots: &mut Vec<T>) -> T {
        if slots.len() < self.slots {
            slots.resize(self.slots, T::konst(0.0));
        }
        let s = &mut slots[..self.slots];
        let xyz = [x, y, z];
        let mut k = 0;
        for op in &self.ops {
            if let Op::SinCos(a) = *op {
                let (sin, cos) = s[a as usize].sin_cos();
                s[k] = sin;
                s[k + 1] = cos;
                k += 2;
            } else {
                s[k] = eval_op(op, s, xyz);
                k += 1;
            }
        }
        s[self.out as usize]
    }

    /// Point evaluation with a throwaway buffer (tests, tools).
    pub fn eval_point(&self, x: f64, y: f64, z: f64) -> f64 {
        self.eval(x, y, z, &mut Vec::new())
    }

    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.ops.capacity() * std::mem::size_of::<Op>()
    }
}
