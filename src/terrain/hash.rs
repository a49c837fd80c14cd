//! The terrain's random numbers: an integer hash of (seed, lattice point),
//! not a sequential generator, so a point's value does not depend on the
//! order in which points are visited, and the algorithm is fixed here rather
//! than chosen by a library that may change it.

/// The SplitMix64 output function (Steele, Lea & Flood 2014): a bijection
/// of `u64` whose outputs pass BigCrush when fed a counter.
#[inline]
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A 64-bit hash of a lattice point under a seed; each coordinate goes
/// through its own round so that (x, z) and (z, x) differ.
#[inline]
pub fn lattice(seed: u64, x: i64, z: i64) -> u64 {
    splitmix64(splitmix64(splitmix64(seed) ^ x as u64) ^ z as u64)
}

/// A uniform number in `[-1, 1)` from the top 53 bits of a hash: the
/// conversion and the scaling are exact, so the value is the same bits on
/// every machine.
#[inline]
pub fn signed_unit(h: u64) -> f64 {
    const TO_UNIT: f64 = 1.0 / (1u64 << 53) as f64;
    2.0 * ((h >> 11) as f64 * TO_UNIT) - 1.0
}

/// [`signed_unit`] of [`lattice`].
#[inline]
pub fn lattice_unit(seed: u64, x: i64, z: i64) -> f64 {
    signed_unit(lattice(seed, x, z))
}
