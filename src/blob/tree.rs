//! The BlobTree (Wyvill, Guy & Galin 1999): blend nodes over components.
//!
//! A node's operands are its children in order, each a component or a
//! node. `Sum` is the weighted sum of the operands (a component's weight is
//! its `a_i`, a child node's its `weight`); `Max` is their maximum (the
//! union blend of the lecture), `Min` their minimum (intersection), and
//! `Difference` is `min(P_1, 2τ - P_2, ..., 2τ - P_n)`: inside exactly where
//! `P_1 > τ` and every other `P_k < τ`, i.e. `A \ (B ∪ ...)` with the
//! surfaces of the operands kept. Transforms are baked into the skeletons
//! when the tree is built (see `super::skeleton::Similarity`).
//!
//! Nodes are stored in post-order (children before parents, the root last),
//! so one pass evaluates the tree. An operand whose support the ray does not
//! touch has the value 0 exactly; sums skip it, and `Max`/`Min` include one 0
//! when any of their component operands is inactive.

use smallvec::SmallVec;

use crate::blob::field::{Component, FieldVal};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BlendOp {
    Sum,
    Max,
    Min,
    Difference,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub op: BlendOp,
    /// Factor on this node's field inside a parent `Sum`.
    pub weight: f64,
    /// Parent node and position among its operands (the root: none).
    pub parent: Option<(u32, u32)>,
    /// Number of component operands (to know when some are inactive).
    pub component_operands: u32,
    /// Whether the first operand is a component (for `Difference`).
    pub first_is_component: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Tree {
    pub nodes: Vec<Node>,
    /// All nodes are sums: the field is one flat sum of weighted components.
    pub linear: bool,
    pub tau: f64,
}

#[derive(Clone, Copy)]
struct Acc<T> {
    val: Option<T>,
    active: u32,
    seen_first: bool,
}

impl Tree {
    fn combine<T: FieldVal>(&self, op: BlendOp, acc: Option<T>, v: T, position: u32) -> T {
        let v = if op == BlendOp::Difference && position > 0 {
            v.reflect(2.0 * self.tau)
        } else {
            v
        };
        match (op, acc) {
            (_, None) => v,
            (BlendOp::Sum, Some(a)) => a.add(v),
            (BlendOp::Max, Some(a)) => a.max(v),
            (BlendOp::Min | BlendOp::Difference, Some(a)) => a.min(v),
        }
    }

    /// Evaluates the tree from the values of the active components, given
    /// as `(parent node, position, value)` with sum weights already applied
    /// to the value (component weights are inside the value).
    pub fn eval<T: FieldVal>(&self, comps: impl Iterator<Item = (u32, u32, T)>) -> T {
        let mut acc: SmallVec<[Acc<T>; 16]> = SmallVec::from_elem(
            Acc {
                val: None,
                active: 0,
                seen_first: false,
            },
            self.nodes.len(),
        );
        for (p, pos, v) in comps {
            let n = &self.nodes[p as usize];
            let a = &mut acc[p as usize];
            a.val = Some(self.combine(n.op, a.val, v, pos));
            a.active += 1;
            a.seen_first |= pos == 0;
        }
        let mut root = T::zero();
        for (i, n) in self.nodes.iter().enumerate() {
            let a = acc[i];
            let mut val = a.val;
            if a.active < n.component_operands && n.op != BlendOp::Sum {
                // Inactive component operands are exactly 0.
                let first_missing = n.first_is_component && !a.seen_first;
                let others_missing = a.active + (first_missing as u32) < n.component_operands;
                if n.op != BlendOp::Difference || first_missing {
                    val = Some(self.combine(n.op, val, T::zero(), 0));
                }
                if n.op == BlendOp::Difference && others_missing {
                    val = Some(self.combine(n.op, val, T::zero(), 1));
                }
            }
            let v = val.unwrap_or_else(T::zero);
            match n.parent {
                None => root = v,
                Some((p, pos)) => {
                    let pn = &self.nodes[p as usize];
                    let v = if pn.op == BlendOp::Sum {
                        v.scaled(n.weight)
                    } else {
                        v
                    };
                    let pa = &mut acc[p as usize];
                    pa.val = Some(self.combine(pn.op, pa.val, v, pos));
                }
            }
        }
        root
    }
}

/// A BlobTree as written (nested), before flattening into post-order.
#[derive(Clone, Debug, PartialEq)]
pub enum Operand {
    Component(Component),
    Node(NodeDesc),
}

#[derive(Clone, Debug, PartialEq)]
pub struct NodeDesc {
    pub op: BlendOp,
    pub weight: f64,
    pub operands: Vec<Operand>,
}

impl NodeDesc {
    /// A sum node of weight 1 over components (a plain metaball group).
    pub fn sum(components: impl IntoIterator<Item = Component>) -> Self {
        NodeDesc {
            op: BlendOp::Sum,
            weight: 1.0,
            operands: components.into_iter().map(Operand::Component).collect(),
        }
    }
}

/// Flattens a nested tree into components and post-order nodes.
pub fn flatten(root: NodeDesc, tau: f64) -> (Vec<Component>, Tree) {
    fn walk(n: NodeDesc, nodes: &mut Vec<Node>, comps: &mut Vec<Component>) -> u32 {
        let mut mine: Vec<(usize, u32)> = Vec::new();
        let mut kids: Vec<(u32, u32)> = Vec::new();
        let first_is_component = matches!(n.operands.first(), Some(Operand::Component(_)));
        let mut count = 0;
        for (pos, op) in n.operands.into_iter().enumerate() {
            match op {
                Operand::Component(c) => {
                    comps.push(c);
                    mine.push((comps.len() - 1, pos as u32));
                    count += 1;
                }
                Operand::Node(d) => kids.push((walk(d, nodes, comps), pos as u32)),
            }
        }
        let me = nodes.len() as u32;
        nodes.push(Node {
            op: n.op,
            weight: n.weight,
            parent: None,
            component_operands: count,
            first_is_component,
        });
        for (c, pos) in mine {
            comps[c].parent = me;
            comps[c].position = pos;
        }
        for (k, pos) in kids {
            nodes[k as usize].parent = Some((me, pos));
        }
        me
    }
    let (mut nodes, mut comps) = (Vec::new(), Vec::new());
    walk(root, &mut nodes, &mut comps);
    let linear = nodes.iter().all(|n| n.op == BlendOp::Sum);
    (comps, Tree { nodes, linear, tau })
}
