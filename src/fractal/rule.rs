//! The three self-similar objects: how a node of each makes its children.
//!
//! A node is a similarity frame — centre `c`, size `s`, rotation `R` — and
//! its geometry is the rule's unit shape mapped through it: `c + s R x`.
//! Every child is the parent's frame composed with a fixed one (offset,
//! scale, rotation), so a whole tree is described by the rule and a depth.

use crate::math::{DMat3, DQuat, DVec3};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Haines' sphereflake: a unit sphere with nine spheres of radius 1/3
    /// resting on it (six around its equator, three above), each oriented
    /// away from its parent and carrying nine of its own. Every node is
    /// drawn.
    Sphereflake,
    /// Menger's sponge: the cube `[-1, 1]³` split into 27 and the centre and
    /// the six face centres removed, 20 children of size 1/3. Only the
    /// leaves are drawn.
    Menger,
    /// Sierpiński's tetrahedron: four half-size copies at the corners of the
    /// tetrahedron `shapes::tetrahedron::CORNERS`. Only the leaves are drawn.
    Sierpinski,
}

/// A child's frame in its parent's unit frame.
#[derive(Clone, Copy, Debug)]
pub struct ChildFrame {
    pub offset: DVec3,
    pub rotation: DMat3,
}

impl Rule {
    pub const ALL: [Rule; 3] = [Rule::Sphereflake, Rule::Menger, Rule::Sierpinski];

    pub fn name(self) -> &'static str {
        match self {
            Rule::Sphereflake => "sphereflake",
            Rule::Menger => "menger-sponge",
            Rule::Sierpinski => "sierpinski",
        }
    }

    /// The deepest tree the scene format accepts: beyond it a child is far
    /// below any pixel of a render that shows the whole object (the
    /// sphereflake at 10 has 3.9e9 spheres, of radius 3^-10 ≈ 1.7e-5).
    pub fn max_depth(self) -> u32 {
        match self {
            Rule::Sphereflake => 10,
            Rule::Menger => 8,
            Rule::Sierpinski => 16,
        }
    }

    /// A child's size over its parent's.
    pub fn child_scale(self) -> f64 {
        match self {
            Rule::Sphereflake | Rule::Menger => 1.0 / 3.0,
            Rule::Sierpinski => 0.5,
        }
    }

    /// Whether inner nodes are drawn, or only the leaves.
    pub fn draws_inner_nodes(self) -> bool {
        self == Rule::Sphereflake
    }

    /// The radius, in node units, of a ball about the node's centre that
    /// holds its whole subtree: for the sphereflake `B = 4/3 + B/3`, so 2
    /// (a child rests at distance 1 + 1/3 and holds a subtree of `B/3`); the
    /// cube and the tetrahedron hold their children, so the circumradius √3.
    pub fn bound_radius(self) -> f64 {
        match self {
            Rule::Sphereflake => 2.0,
            Rule::Menger | Rule::Sierpinski => 3f64.sqrt(),
        }
    }

    /// Whether a node's subtree lies in its axis-aligned cube `c ± s` (true
    /// for the rules whose frames never rotate).
    pub fn bounded_by_cube(self) -> bool {
        self != Rule::Sphereflake
    }

    /// The children's frames in the parent's unit frame.
    pub fn children(self) -> Vec<ChildFrame> {
        let straight = |offset: DVec3| ChildFrame {
            offset,
            rotation: DMat3::IDENTITY,
        };
        match self {
            Rule::Sphereflake => {
                let mut dirs = Vec::with_capacity(9);
                for k in 0..6 {
                    let a = (k as f64 * 60.0).to_radians();
                    dirs.push(DVec3::new(a.cos(), a.sin(), 0.0));
                }
                let up = 55f64.to_radians();
                for k in 0..3 {
                    let a = (30.0 + k as f64 * 120.0).to_radians();
                    dirs.push(DVec3::new(up.cos() * a.cos(), up.cos() * a.sin(), up.sin()));
                }
                dirs.into_iter()
                    .map(|d| ChildFrame {
                        offset: d * (1.0 + 1.0 / 3.0),
                        // The child's own "up" (z) points away from the parent.
                        rotation: DMat3::from_quat(DQuat::from_rotation_arc(DVec3::Z, d)),
                    })
                    .collect()
            }
            Rule::Menger => {
                let mut out = Vec::with_capacity(20);
                for i in -1..=1 {
                    for j in -1..=1 {
                        for k in -1..=1 {
                            let zeros = [i, j, k].iter().filter(|&&v| v == 0).count();
                            if zeros <= 1 {
                                out.push(straight(
                                    DVec3::new(i as f64, j as f64, k as f64) * (2.0 / 3.0),
                                ));
                            }
                        }
                    }
                }
                out
            }
            Rule::Sierpinski => crate::shapes::tetrahedron::CORNERS
                .iter()
                .map(|&v| straight(v * 0.5))
                .collect(),
        }
    }

    /// How many primitives a tree of `depth` draws.
    pub fn primitive_count(self, depth: u32) -> u64 {
        let n = self.children().len() as u64;
        if self.draws_inner_nodes() {
            (0..=depth).map(|l| n.pow(l)).sum()
        } else {
            n.pow(depth)
        }
    }
}
