//! From the builder's op list to the evaluated [`Tape`]: dead ops dropped,
//! and two rewrites that make every evaluation cheaper without changing a
//! single point value:
//!
//! - a constant operand moves into the instruction (`k * x` is `MulC(x, k)`,
//!   `u - 0.3` is `AddC(u, -0.3)`): the same f64 operation, but an interval
//!   or dual no longer multiplies out a constant with a zero derivative
//!   (an interval times a constant is two products, not four; a dual times a
//!   constant skips the product rule);
//! - `sin u` and `cos u` of the same `u` become one `SinCos(u)` writing two
//!   slots: an interval enclosure computes both from one evaluation at the
//!   midpoint anyway (`trig.rs`), and the derivative of each needs the other.
//!   Gyroids and other trigonometric lattices use both of every argument.

use std::collections::HashMap;

use super::tape::{operands, Op, Tape};

/// `op` with a constant operand folded into the instruction, where exact.
fn constant_operand(ops: &[Op], op: Op) -> Op {
    let konst = |i: u32| match ops[i as usize] {
        Op::Const(c) => Some(c),
        _ => None,
    };
    match op {
        Op::Mul(a, b) => match (konst(a), konst(b)) {
            (Some(c), None) => Op::MulC(b, c),
            (None, Some(c)) => Op::MulC(a, c),
            _ => op,
        },
        Op::Add(a, b) => match (konst(a), konst(b)) {
            (Some(c), None) => Op::AddC(b, c),
            (None, Some(c)) => Op::AddC(a, c),
            _ => op,
        },
        // u - c and u + (-c) round identically.
        Op::Sub(a, b) => match (konst(a), konst(b)) {
            (None, Some(c)) => Op::AddC(a, -c),
            _ => op,
        },
        _ => op,
    }
}

/// Which ops `out` depends on.
fn live(ops: &[Op], out: u32) -> Vec<bool> {
    let mut live = vec![false; ops.len()];
    live[out as usize] = true;
    for i in (0..ops.len()).rev() {
        if live[i] {
            let mut args = [0u32; 3];
            let n = operands(&ops[i], &mut args);
            for &a in &args[..n] {
                live[a as usize] = true;
            }
        }
    }
    live
}

/// Renames the operands of `op` through `slot`.
fn renamed(op: Op, slot: impl Fn(u32) -> u32) -> Op {
    use Op::*;
    match op {
        Add(a, b) => Add(slot(a), slot(b)),
        Sub(a, b) => Sub(slot(a), slot(b)),
        Mul(a, b) => Mul(slot(a), slot(b)),
        Div(a, b) => Div(slot(a), slot(b)),
        Pow(a, b) => Pow(slot(a), slot(b)),
        Atan2(a, b) => Atan2(slot(a), slot(b)),
        Min(a, b) => Min(slot(a), slot(b)),
        Max(a, b) => Max(slot(a), slot(b)),
        Neg(a) => Neg(slot(a)),
        Sqr(a) => Sqr(slot(a)),
        Abs(a) => Abs(slot(a)),
        Sqrt(a) => Sqrt(slot(a)),
        Cbrt(a) => Cbrt(slot(a)),
        Exp(a) => Exp(slot(a)),
        Ln(a) => Ln(slot(a)),
        Sin(a) => Sin(slot(a)),
        Cos(a) => Cos(slot(a)),
        Tan(a) => Tan(slot(a)),
        Floor(a) => Floor(slot(a)),
        Sign(a) => Sign(slot(a)),
        PowC(a, p) => PowC(slot(a), p),
        Unit(a) => Unit(slot(a)),
        Mask(a) => Mask(slot(a)),
        MulC(a, c) => MulC(slot(a), c),
        AddC(a, c) => AddC(slot(a), c),
        SinCos(a) => SinCos(slot(a)),
        Noise(a, b, c, n) => Noise(slot(a), slot(b), slot(c), n),
        o @ (Const(_) | X | Y | Z) => o,
    }
}

/// The tape of `ops` (the builder's list, one slot per op) with result `out`.
pub(super) fn lower(ops: &[Op], out: u32) -> Tape {
    let ops: Vec<Op> = ops.iter().map(|&op| constant_operand(ops, op)).collect();
    let live = live(&ops, out);
    // The live sin and cos of each argument.
    let mut trig: HashMap<u32, [Option<usize>; 2]> = HashMap::new();
    for (i, op) in ops.iter().enumerate() {
        match *op {
            Op::Sin(a) if live[i] => trig.entry(a).or_default()[0] = Some(i),
            Op::Cos(a) if live[i] => trig.entry(a).or_default()[1] = Some(i),
            _ => {}
        }
    }
    let mut slot_of = vec![u32::MAX; ops.len()];
    let mut tape = Vec::new();
    let mut slots = 0u32;
    for (i, &op) in ops.iter().enumerate() {
        if !live[i] || slot_of[i] != u32::MAX {
            continue;
        }
        let pair = match op {
            Op::Sin(a) | Op::Cos(a) => match trig[&a] {
                [Some(s), Some(c)] => Some((a, s, c)),
                _ => None,
            },
            _ => None,
        };
        if let Some((a, s, c)) = pair {
            // At the first of the two; both operands precede it.
            tape.push(Op::SinCos(slot_of[a as usize]));
            slot_of[s] = slots;
            slot_of[c] = slots + 1;
            slots += 2;
        } else {
            tape.push(renamed(op, |a| slot_of[a as usize]));
            slot_of[i] = slots;
            slots += 1;
        }
    }
    Tape::from_parts(tape, slots as usize, slot_of[out as usize])
}
