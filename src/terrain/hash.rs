//! The terrain's random numbers: an integer hash of (seed, lattice point),
//! not a sequential generator, so a point's value does not depend on the
//! order in which points are visited, and the algorithm is fixed here rather
//! than chosen by a library that may change it (`math::hash`).

pub use crate::math::hash::{signed_unit, splitmix64};

/// A 64-bit hash of a lattice point under a seed; each coordinate goes
/// through its own round so that (x, z) and (z, x) differ.
#[inline]
pub fn lattice(seed: u64, x: i64, z: i64) -> u64 {
    splitmix64(splitmix64(splitmix64(seed) ^ x as u64) ^ z as u64)
}

/// [`signed_unit`] of [`lattice`].
#[inline]
pub fn lattice_unit(seed: u64, x: i64, z: i64) -> f64 {
    signed_unit(lattice(seed, x, z))
}
