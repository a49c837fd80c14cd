//! Midpoint displacement on a square grid by the diamond-square steps
//! (Fournier, Fussell & Carpenter 1982; Carpenter's Vol Libre): the corners
//! get random heights, then each pass halves the step, setting square
//! centres from their four corners (diamond step) and edge midpoints from
//! their three or four neighbours (square step), each plus a random offset
//! whose amplitude shrinks by `2^-H` per pass. `H` near 1 gives smooth
//! hills, near 0 rough crags.

use super::gain::octave_gain;
use super::hash::lattice_unit;
use super::TerrainError;

/// Heights of a `(n + 1) x (n + 1)` grid, `n` a power of two, row-major;
/// every displacement is `amplitude * g^pass * u`, with `u` in `[-1, 1)` the
/// hash of the seed and the point (so each point's offset is fixed by its
/// position alone) and `g = 2^-roughness`. The corners are pass 0.
pub fn diamond_square(
    n: u32,
    seed: u64,
    roughness: f64,
    amplitude: f64,
) -> Result<Vec<f64>, TerrainError> {
    if n == 0 || n > super::MAX_RESOLUTION {
        return Err(TerrainError::Resolution(n));
    }
    if !n.is_power_of_two() {
        return Err(TerrainError::NotPowerOfTwo(n));
    }
    let n = n as usize;
    let side = n + 1;
    let mut h = vec![0.0f64; side * side];
    let offset =
        |x: usize, z: usize, scale: f64| amplitude * scale * lattice_unit(seed, x as i64, z as i64);
    for (x, z) in [(0, 0), (n, 0), (0, n), (n, n)] {
        h[z * side + x] = offset(x, z, 1.0);
    }
    let gain = octave_gain(roughness);
    let mut scale = 1.0;
    let mut step = n;
    while step > 1 {
        let half = step / 2;
        scale *= gain;
        // Diamond step: centres of the squares of side `step`.
        for z in (half..n).step_by(step) {
            for x in (half..n).step_by(step) {
                let at = |dx: isize, dz: isize| {
                    h[(z as isize + dz) as usize * side + (x as isize + dx) as usize]
                };
                let h_ = half as isize;
                let mean = 0.25 * (at(-h_, -h_) + at(h_, -h_) + at(-h_, h_) + at(h_, h_));
                h[z * side + x] = mean + offset(x, z, scale);
            }
        }
        // Square step: the midpoints of the squares' edges, those at odd
        // multiples of `half` in exactly one coordinate.
        for z in (0..=n).step_by(half) {
            let first = if (z / half).is_multiple_of(2) {
                half
            } else {
                0
            };
            for x in (first..=n).step_by(step) {
                let (mut sum, mut count) = (0.0, 0.0);
                for (dx, dz) in [(-1isize, 0isize), (1, 0), (0, -1), (0, 1)] {
                    let (nx, nz) = (
                        x as isize + dx * half as isize,
                        z as isize + dz * half as isize,
                    );
                    if (0..=n as isize).contains(&nx) && (0..=n as isize).contains(&nz) {
                        sum += h[nz as usize * side + nx as usize];
                        count += 1.0;
                    }
                }
                h[z * side + x] = sum / count + offset(x, z, scale);
            }
        }
        step = half;
    }
    Ok(h)
}
