//! Species: the parameters of a plant's grammar, drawn from a seed. A
//! species is one of four habits (how the plant branches), and within a
//! habit every number (height, branching angle and depth, children per
//! branch, leaf size and density, triangle budget) is drawn from the
//! habit's range, so no two plants of a forest are alike.

use super::stream::Stream;

/// How a plant grows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Habit {
    /// A sympodial tree: a trunk that forks into a rounded crown.
    Broadleaf,
    /// A monopodial tree: one straight leader with whorls of side branches,
    /// longest at the bottom, so the crown is a cone.
    Conifer,
    /// Several stems from the ground, forking, densely leaved.
    Shrub,
    /// Ground cover: arching fronds with leaflets (ferns, tufts).
    Fern,
}

impl Habit {
    pub fn name(self) -> &'static str {
        match self {
            Habit::Broadleaf => "broadleaf",
            Habit::Conifer => "conifer",
            Habit::Shrub => "shrub",
            Habit::Fern => "fern",
        }
    }

    /// The habit of plant `index`: a fixed cycle, so any forest of 4 or
    /// more plants has every habit, and a large one has 3/8 broadleaves,
    /// 2/8 conifers, 2/8 shrubs and 1/8 ferns.
    pub fn of_plant(index: usize) -> Habit {
        const CYCLE: [Habit; 8] = [
            Habit::Broadleaf,
            Habit::Conifer,
            Habit::Shrub,
            Habit::Fern,
            Habit::Broadleaf,
            Habit::Conifer,
            Habit::Shrub,
            Habit::Broadleaf,
        ];
        CYCLE[index % CYCLE.len()]
    }
}

/// The grammar's parameters for one plant. Lengths in metres, angles in
/// degrees.
#[derive(Clone, Debug)]
pub struct Species {
    pub habit: Habit,
    /// Length of the main axis (trunk, stem or frond).
    pub height: f64,
    /// Radius of the main axis at its base.
    pub radius: f64,
    /// Axes growing from the ground.
    pub stems: u32,
    /// Angle of the stems from the vertical.
    pub stem_angle: f64,
    /// Branching levels below the main axis.
    pub depth: u32,
    /// Children per branch at each level.
    pub children: [u32; 4],
    /// Angle between a child and its parent.
    pub branch_angle: f64,
    /// Child length over parent length.
    pub length_ratio: f64,
    /// Child radius over the parent's radius where it starts.
    pub radius_ratio: f64,
    /// Where along its parent the first child starts, in `[0, 1)`.
    pub first_child: f64,
    /// Bend per unit length toward +y (positive) or -y (negative).
    pub tropism: f64,
    /// Straight pieces per branch (its curvature's resolution).
    pub segments: u32,
    /// Sides of the main axis's cross-section (fewer on thinner branches).
    pub sides: u32,
    /// Leaf length and width.
    pub leaf_length: f64,
    pub leaf_width: f64,
    /// Angle of a leaf from its twig.
    pub leaf_angle: f64,
    /// Triangles the plant should have: leaves fill what the wood leaves of
    /// it.
    pub budget: u64,
    /// Indices into the bark and leaf palettes.
    pub bark: usize,
    pub leaf: usize,
}

/// Leaf colours to draw from.
pub const LEAF_PALETTE: &[[f64; 3]] = &[
    [0.16, 0.36, 0.12],
    [0.22, 0.42, 0.14],
    [0.30, 0.46, 0.16],
    [0.10, 0.26, 0.12],
    [0.08, 0.22, 0.14],
    [0.42, 0.44, 0.14],
];

/// Bark colours to draw from.
pub const BARK_PALETTE: &[[f64; 3]] = &[
    [0.30, 0.22, 0.15],
    [0.38, 0.30, 0.22],
    [0.24, 0.17, 0.12],
    [0.45, 0.42, 0.38],
];

impl Species {
    /// Plant `index` of the forest of `seed`.
    pub fn draw(seed: u64, index: usize) -> Species {
        let habit = Habit::of_plant(index);
        let mut r = Stream::new(seed, index as u64);
        match habit {
            Habit::Broadleaf => Species {
                habit,
                height: r.range(3.5, 7.0),
                radius: r.range(0.14, 0.28),
                stems: 1,
                stem_angle: r.range(0.0, 6.0),
                depth: r.int(3, 4),
                children: [r.int(3, 5), r.int(3, 4), r.int(3, 4), r.int(2, 3)],
                branch_angle: r.range(28.0, 50.0),
                length_ratio: r.range(0.52, 0.68),
                radius_ratio: r.range(0.55, 0.7),
                first_child: r.range(0.35, 0.55),
                tropism: r.range(-0.04, 0.08),
                segments: 3,
                sides: r.int(7, 9),
                leaf_length: r.range(0.25, 0.4),
                leaf_width: r.range(0.14, 0.24),
                leaf_angle: r.range(35.0, 60.0),
                budget: r.range(24e3, 48e3) as u64,
                bark: r.int(0, 2) as usize,
                leaf: r.int(0, 2) as usize,
            },
            Habit::Conifer => Species {
                habit,
                height: r.range(8.0, 16.0),
                radius: r.range(0.12, 0.25),
                stems: 1,
                stem_angle: r.range(0.0, 2.0),
                depth: 2,
                children: [r.int(22, 34), r.int(5, 8), 0, 0],
                branch_angle: r.range(75.0, 95.0),
                length_ratio: r.range(0.24, 0.32),
                radius_ratio: r.range(0.3, 0.42),
                first_child: r.range(0.12, 0.3),
                tropism: r.range(-0.05, 0.0),
                segments: 3,
                sides: r.int(6, 8),
                leaf_length: r.range(0.3, 0.45),
                leaf_width: r.range(0.08, 0.14),
                leaf_angle: r.range(40.0, 70.0),
                budget: r.range(20e3, 44e3) as u64,
                bark: r.int(0, 3) as usize,
                leaf: r.int(3, 4) as usize,
            },
            Habit::Shrub => Species {
                habit,
                height: r.range(0.7, 1.6),
                radius: r.range(0.015, 0.03),
                stems: r.int(3, 6),
                stem_angle: r.range(15.0, 35.0),
                depth: 2,
                children: [r.int(3, 4), r.int(2, 3), 0, 0],
                branch_angle: r.range(30.0, 50.0),
                length_ratio: r.range(0.5, 0.65),
                radius_ratio: r.range(0.6, 0.75),
                first_child: r.range(0.25, 0.4),
                tropism: r.range(0.0, 0.2),
                segments: 2,
                sides: 4,
                leaf_length: r.range(0.1, 0.16),
                leaf_width: r.range(0.06, 0.1),
                leaf_angle: r.range(40.0, 65.0),
                budget: r.range(4e3, 9e3) as u64,
                bark: r.int(0, 3) as usize,
                leaf: r.int(0, 5) as usize,
            },
            Habit::Fern => Species {
                habit,
                height: r.range(0.35, 0.8),
                radius: r.range(0.004, 0.008),
                stems: r.int(5, 10),
                stem_angle: r.range(35.0, 60.0),
                depth: 0,
                children: [0; 4],
                branch_angle: 0.0,
                length_ratio: 0.0,
                radius_ratio: 0.0,
                first_child: 0.0,
                tropism: r.range(-1.2, -0.5),
                segments: 4,
                sides: 3,
                leaf_length: r.range(0.08, 0.14),
                leaf_width: r.range(0.025, 0.045),
                leaf_angle: r.range(55.0, 80.0),
                budget: r.range(1.2e3, 2.8e3) as u64,
                bark: 1,
                leaf: r.int(1, 5) as usize,
            },
        }
    }
}
