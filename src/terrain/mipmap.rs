//! The maximum mipmap of a heightfield (Tevs, Ihrke & Seidel 2008), with the
//! minimum beside it: level `k >= 1` holds, for each block of `2^k x 2^k`
//! cells, the highest and the lowest vertex of the block, so a ray that
//! passes above a block's maximum or below its minimum skips every cell in
//! it. The minimum is what keeps a ray that enters the grid's footprint
//! through its open side, under the surface, from visiting every cell on
//! its way down (with the maximum alone, such rays of a 1024² range cost 30
//! times the mesh). Level 0 (one cell) is not stored: its four heights are
//! read from the grid, so the mipmap costs about two thirds of the grid
//! (a third for each bound).
//!
//! A block at the grid's far edge may be cut short (the grid need not be a
//! power of two); its maximum is over the cells it has. The maxima are
//! f32 maxima of the f32 heights, exact.

use super::HeightGrid;

#[derive(Clone, Debug, PartialEq)]
pub struct MinMaxMipmap {
    /// `levels[k - 1]` is level `k`: `(blocks along x, blocks along z, [minimum, maximum] per block)`.
    levels: Vec<(usize, usize, Vec<[f32; 2]>)>,
}

impl MinMaxMipmap {
    pub fn new(grid: &HeightGrid) -> Self {
        let (cw, ch) = grid.cells();
        let mut levels: Vec<(usize, usize, Vec<[f32; 2]>)> = Vec::new();
        // Level 1 from the vertices: block (a, b) spans vertices 2a..=2a+2.
        let (w, h) = (cw.div_ceil(2), ch.div_ceil(2));
        let mut first = Vec::with_capacity(w * h);
        for b in 0..h {
            for a in 0..w {
                let mut m = [f32::INFINITY, f32::NEG_INFINITY];
                for j in 2 * b..=(2 * b + 2).min(ch) {
                    for i in 2 * a..=(2 * a + 2).min(cw) {
                        let h = grid.height(i, j);
                        m = [m[0].min(h), m[1].max(h)];
                    }
                }
                first.push(m);
            }
        }
        levels.push((w, h, first));
        while let Some((w, h, below)) = levels.last().filter(|l| l.0 > 1 || l.1 > 1) {
            let (w2, h2) = (w.div_ceil(2), h.div_ceil(2));
            let mut up = Vec::with_capacity(w2 * h2);
            for b in 0..h2 {
                for a in 0..w2 {
                    let mut m = [f32::INFINITY, f32::NEG_INFINITY];
                    for j in 2 * b..(2 * b + 2).min(*h) {
                        for i in 2 * a..(2 * a + 2).min(*w) {
                            let [lo, hi] = below[j * w + i];
                            m = [m[0].min(lo), m[1].max(hi)];
                        }
                    }
                    up.push(m);
                }
            }
            levels.push((w2, h2, up));
        }
        Self { levels }
    }

    /// The top level, whose single block covers the grid.
    pub fn top(&self) -> usize {
        self.levels.len()
    }

    /// Blocks along x and z at `level >= 1`.
    pub fn blocks(&self, level: usize) -> (usize, usize) {
        let (w, h, _) = &self.levels[level - 1];
        (*w, *h)
    }

    /// The lowest and the highest vertex of block `(a, b)` at `level >= 1`.
    #[inline]
    pub fn range(&self, level: usize, a: usize, b: usize) -> [f32; 2] {
        let (w, _, m) = &self.levels[level - 1];
        m[b * w + a]
    }

    pub fn memory_bytes(&self) -> usize {
        self.levels.iter().map(|l| l.2.len() * 8).sum()
    }
}
