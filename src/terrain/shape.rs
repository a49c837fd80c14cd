//! The terrain as a [`Shape`]: a ray descends the min/max mipmap's quadtree
//! from the top block, visiting the children whose boxes (footprint x
//! [block minimum, block maximum]) it crosses, nearest first, and tests the
//! two triangles of each leaf cell it reaches with the mesh's watertight
//! f64 test. A hit shrinks the search interval, so blocks behind it are
//! skipped; the first hit need not be final, because a box test is
//! conservative, but a block whose entry lies beyond the best hit cannot
//! hold a nearer one.
//!
//! Hits are those of [`HeightGrid::to_mesh`] traced by a backend: the same
//! f32 vertices, the same triangle test over the same `[t_min, t_max]`, the
//! same shading normals. Boxes are widened by a few ulps of the terrain's
//! coordinates (beyond the slab test's own margin), so rounding in a box
//! test never drops a cell whose triangle the exact test hits.

use smallvec::SmallVec;

use crate::math::{cost, Aabb, DVec3, Ray};
use crate::shapes::mesh::{v3, watertight_triangle, TriangleCrossing};
use crate::shapes::{Shape, SurfaceHit};

use super::{HeightGrid, MinMaxMipmap};

#[derive(Clone, Debug)]
pub struct Terrain {
    grid: HeightGrid,
    mipmap: MinMaxMipmap,
    bounds: Aabb,
    /// The widening of every block box (see the module docs).
    pad: f64,
}

/// The triangle a ray hit: where, and its vertices as (column, row).
type CellHit = (TriangleCrossing, [(usize, usize); 3]);

impl Terrain {
    pub fn new(grid: HeightGrid) -> Self {
        let mipmap = MinMaxMipmap::new(&grid);
        let bounds = grid.bounds();
        let magnitude = bounds.min.abs().max(bounds.max.abs()).max_element();
        Self {
            pad: magnitude * f64::EPSILON * 64.0,
            grid,
            mipmap,
            bounds,
        }
    }

    pub fn grid(&self) -> &HeightGrid {
        &self.grid
    }

    pub fn mipmap(&self) -> &MinMaxMipmap {
        &self.mipmap
    }

    /// Cells along x and z of a block at `level` (level 0 is one cell).
    fn blocks(&self, level: usize) -> (usize, usize) {
        if level == 0 {
            self.grid.cells()
        } else {
            self.mipmap.blocks(level)
        }
    }

    fn block_range(&self, level: usize, a: usize, b: usize) -> [f32; 2] {
        if level == 0 {
            let g = &self.grid;
            let h = [
                g.height(a, b),
                g.height(a + 1, b),
                g.height(a, b + 1),
                g.height(a + 1, b + 1),
            ];
            [
                h[0].min(h[1]).min(h[2]).min(h[3]),
                h[0].max(h[1]).max(h[2]).max(h[3]),
            ]
        } else {
            self.mipmap.range(level, a, b)
        }
    }

    /// The widened box of block `(a, b)` at `level`.
    fn block_box(&self, level: usize, a: usize, b: usize) -> Aabb {
        let (cw, ch) = self.grid.cells();
        let (i0, i1) = (a << level, ((a + 1) << level).min(cw));
        let (j0, j1) = (b << level, ((b + 1) << level).min(ch));
        let g = &self.grid;
        let pad = DVec3::splat(self.pad);
        let [lo, hi] = self.block_range(level, a, b);
        Aabb::new(
            DVec3::new(g.x(i0) as f64, lo as f64, g.z(j0) as f64) - pad,
            DVec3::new(g.x(i1) as f64, hi as f64, g.z(j1) as f64) + pad,
        )
    }

    /// The nearest triangle hit in `[t_min, t_max]`, or with `any` the first
    /// found.
    fn trace(&self, ray: &Ray, t_min: f64, t_max: f64, any: bool) -> Option<CellHit> {
        if !ray.is_defined() {
            return None;
        }
        let inv = DVec3::ONE / ray.dir;
        let top = self.mipmap.top();
        let (t0, _) = self
            .block_box(top, 0, 0)
            .ray_range_inv(ray, inv, t_min, t_max)?;
        let mut stack: SmallVec<[(usize, usize, usize, f64); 64]> = SmallVec::new();
        stack.push((top, 0, 0, t0));
        let mut best: Option<CellHit> = None;
        let mut t_best = t_max;
        // A block visited is a unit of the ray's work ([`cost`]), added once.
        let mut visited = 0u64;
        while let Some((level, a, b, t_enter)) = stack.pop() {
            if t_enter > t_best {
                continue;
            }
            visited += 1;
            if level == 0 {
                for tri in HeightGrid::cell_triangles(a, b) {
                    let p = tri.map(|(i, j)| v3(self.grid.vertex(i, j)));
                    if let Some(c) = watertight_triangle(p, ray, t_min, t_best) {
                        t_best = c.t;
                        best = Some((c, tri));
                        if any {
                            cost::add(visited);
                            return best;
                        }
                    }
                }
                continue;
            }
            let (w, h) = self.blocks(level - 1);
            let mut children: SmallVec<[(usize, usize, f64); 4]> = SmallVec::new();
            for (ca, cb) in [
                (2 * a, 2 * b),
                (2 * a + 1, 2 * b),
                (2 * a, 2 * b + 1),
                (2 * a + 1, 2 * b + 1),
            ] {
                if ca < w && cb < h {
                    if let Some((t0, _)) = self
                        .block_box(level - 1, ca, cb)
                        .ray_range_inv(ray, inv, t_min, t_best)
                    {
                        children.push((ca, cb, t0));
                    }
                }
            }
            // Farthest pushed first, so the nearest is visited first.
            children.sort_unstable_by(|x, y| y.2.total_cmp(&x.2));
            stack.extend(
                children
                    .into_iter()
                    .map(|(ca, cb, t)| (level - 1, ca, cb, t)),
            );
        }
        cost::add(visited);
        best
    }
}

impl Shape for Terrain {
    fn kind(&self) -> &'static str {
        "terrain"
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let (crossing, tri) = self.trace(ray, t_min, t_max, false)?;
        let p = tri.map(|(i, j)| v3(self.grid.vertex(i, j)));
        let normals = tri.map(|(i, j)| v3(self.grid.vertex_normal(i, j)));
        Some(crossing.surface_hit(p, Some(normals)))
    }

    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.trace(ray, t_min, t_max, true).is_some()
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self) + self.grid.memory_bytes() + self.mipmap.memory_bytes()
    }
}
