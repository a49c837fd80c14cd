//! Fractional Brownian motion of lattice noise (Musgrave's fBm: a sum of
//! octaves, each at twice the frequency and `2^-H` times the amplitude of
//! the one before), with value noise (random heights at the lattice points)
//! or gradient noise (random slopes, Perlin's), both interpolated by the
//! quintic fade `6t^5 - 15t^4 + 10t^3` so the surface has continuous
//! curvature across lattice lines.

use super::gain::octave_gain;
use super::hash::{lattice, lattice_unit, signed_unit};

/// Which lattice noise the octaves sum.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Noise {
    Value,
    Gradient,
}

#[inline]
fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

#[inline]
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + t * (b - a)
}

impl Noise {
    /// The noise at `(x, z)` in lattice units, about in `[-1, 1]`.
    pub fn at(self, seed: u64, x: f64, z: f64) -> f64 {
        let (fx, fz) = (x.floor(), z.floor());
        let (ix, iz) = (fx as i64, fz as i64);
        let (tx, tz) = (x - fx, z - fz);
        let corner = |dx: i64, dz: i64| -> f64 {
            match self {
                Noise::Value => lattice_unit(seed, ix + dx, iz + dz),
                Noise::Gradient => {
                    // Two slopes: the point's hash and one more round of it.
                    let h = lattice(seed, ix + dx, iz + dz);
                    let (gx, gz) = (signed_unit(h), signed_unit(super::hash::splitmix64(h)));
                    gx * (tx - dx as f64) + gz * (tz - dz as f64)
                }
            }
        };
        let (ux, uz) = (fade(tx), fade(tz));
        lerp(
            lerp(corner(0, 0), corner(1, 0), ux),
            lerp(corner(0, 1), corner(1, 1), ux),
            uz,
        )
    }
}

/// The fBm at `(x, z)` in lattice units of the first octave: octave `o`
/// samples [`Noise::at`] at `2^o (x, z)` under its own seed, weighted by
/// `g^o` with `g = 2^-roughness`.
pub fn fbm(noise: Noise, seed: u64, octaves: u32, roughness: f64, x: f64, z: f64) -> f64 {
    let gain = octave_gain(roughness);
    let (mut sum, mut amplitude, mut frequency) = (0.0, 1.0, 1.0);
    for o in 0..octaves {
        let s = super::hash::splitmix64(seed ^ (o as u64).wrapping_mul(0x2545_F491_4F6C_DD1D));
        sum += amplitude * noise.at(s, x * frequency, z * frequency);
        amplitude *= gain;
        frequency *= 2.0;
    }
    sum
}
