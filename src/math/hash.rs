//! Integer hashing for the scene's seeded randomness (instance jitter,
//! terrain heights): fixed here, not chosen by a library that may change
//! its algorithm, so a seed gives the same bits on every machine.

/// The SplitMix64 finalizer (Steele, Lea & Flood 2014): a bijection of
/// `u64` that mixes every input bit into every output bit.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// SplitMix64's output for the state `x`: the golden-ratio step, then
/// [`mix64`]. Its outputs for a counter pass BigCrush.
#[inline]
pub fn splitmix64(x: u64) -> u64 {
    mix64(x.wrapping_add(0x9E37_79B9_7F4A_7C15))
}

/// A uniform number in `[-1, 1)` from the top 53 bits of a hash: the
/// conversion and the scaling are exact, so the value is the same bits on
/// every machine.
#[inline]
pub fn signed_unit(h: u64) -> f64 {
    const TO_UNIT: f64 = 1.0 / (1u64 << 53) as f64;
    2.0 * ((h >> 11) as f64 * TO_UNIT) - 1.0
}

/// A uniform number in `[0, 1)` hashed from two numbers (the scene
/// language's `rand(n, seed)`): a fixed function of their bits, `-0` taken
/// as `0`, so the same arguments give the same value on every machine and
/// neighbouring `n` give independent values.
#[inline]
pub fn unit_hash(n: f64, seed: f64) -> f64 {
    let bits = |v: f64| (v + 0.0).to_bits();
    let h = splitmix64(bits(n) ^ mix64(bits(seed).wrapping_add(0x632B_E59B_D9B4_E019)));
    0.5 * (signed_unit(h) + 1.0)
}
