//! One plant: its species drawn, its grammar grown, its wood and leaves
//! built to the species' triangle budget.

use super::grow::{grow, Skeleton};
use super::mesh::{leaves, wood, wood_triangles, MeshBuf};
use super::species::Species;
use super::stream::Stream;

#[derive(Clone, Debug)]
pub struct Plant {
    pub species: Species,
    pub wood: MeshBuf,
    pub leaves: MeshBuf,
    /// Largest distance of the plant from its axis in x-z: what a neighbour
    /// should keep clear of.
    pub crown_radius: f64,
}

impl Plant {
    pub fn triangles(&self) -> u64 {
        (self.wood.triangles.len() + self.leaves.triangles.len()) as u64
    }
}

/// Plant `index` of the forest of `seed`, its budget scaled by
/// `budget_scale`: the leaves take whatever the wood leaves of the budget,
/// two triangles each.
pub fn build(seed: u64, index: usize, budget_scale: f64) -> Plant {
    let mut species = Species::draw(seed, index);
    species.budget = ((species.budget as f64) * budget_scale).round() as u64;
    let mut rng = Stream::new(seed, 0x9_0000 + index as u64);
    let sk: Skeleton = grow(&species, &mut rng);
    let wood_tris = wood_triangles(&species, &sk);
    let leaf_count = species.budget.saturating_sub(wood_tris) / 2;
    let wood = wood(&species, &sk);
    let leaves = leaves(&species, &sk, leaf_count, &mut rng);
    let crown_radius = wood
        .positions
        .iter()
        .chain(&leaves.positions)
        .map(|p| p.x.hypot(p.z))
        .fold(0.0, f64::max);
    Plant {
        species,
        wood,
        leaves,
        crown_radius,
    }
}

/// The budget of plant `index` before scaling (to aim a forest at a total
/// without building it twice).
pub fn base_budget(seed: u64, index: usize) -> u64 {
    Species::draw(seed, index).budget
}
