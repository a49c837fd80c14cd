//! A seeded stream of uniform numbers: SplitMix64 of a counter, so a plant's
//! shape depends on its seed and on nothing else (no library generator whose
//! algorithm may change).

use crate::math::hash::{signed_unit, splitmix64};

pub struct Stream {
    key: u64,
    counter: u64,
}

impl Stream {
    /// The stream of `seed` for the purpose `salt` (a plant index, a role).
    pub fn new(seed: u64, salt: u64) -> Self {
        Self {
            key: splitmix64(seed ^ splitmix64(salt)),
            counter: 0,
        }
    }

    fn next(&mut self) -> u64 {
        self.counter += 1;
        splitmix64(self.key ^ splitmix64(self.counter))
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        0.5 * (signed_unit(self.next()) + 1.0)
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// A whole number in `lo..=hi`.
    pub fn int(&mut self, lo: u32, hi: u32) -> u32 {
        let span = (hi - lo + 1) as f64;
        lo + ((self.unit() * span) as u32).min(hi - lo)
    }
}
