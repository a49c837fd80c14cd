//! A regular heightfield: `cols x rows` heights in f32 on square cells,
//! centred on the origin in x and z. Vertex positions are rounded to f32
//! once, by [`HeightGrid::vertex`], and every user (the direct tracer, the
//! mesh, the mipmap's boxes) reads them from there, so all of them see the
//! same surface bit for bit.

use crate::math::{Aabb, DVec3};
use crate::shapes::mesh::{v3, TriangleMesh};

use super::TerrainError;

#[derive(Clone, Debug, PartialEq)]
pub struct HeightGrid {
    /// Samples along x (columns) and z (rows), each at least 2.
    pub cols: usize,
    pub rows: usize,
    /// Row-major: `heights[j * cols + i]` is the height at column `i`, row `j`.
    pub heights: Vec<f32>,
    /// Edge length of a cell.
    pub spacing: f64,
}

impl HeightGrid {
    /// A grid from heights in world units; `extent` is its size along x.
    pub fn new(
        cols: usize,
        rows: usize,
        heights: Vec<f32>,
        extent: f64,
    ) -> Result<Self, TerrainError> {
        assert!(cols >= 2 && rows >= 2 && heights.len() == cols * rows);
        if let Some(h) = heights.iter().find(|h| !h.is_finite()) {
            return Err(TerrainError::NonFinite(*h as f64));
        }
        Ok(Self {
            cols,
            rows,
            heights,
            spacing: extent / (cols - 1) as f64,
        })
    }

    /// Cells along x and z.
    pub fn cells(&self) -> (usize, usize) {
        (self.cols - 1, self.rows - 1)
    }

    #[inline]
    pub fn height(&self, i: usize, j: usize) -> f32 {
        self.heights[j * self.cols + i]
    }

    /// The x (or z) of column (or row) `i` of `n` samples, rounded to f32:
    /// the grid is centred, `(i - (n - 1) / 2) * spacing` in f64 first.
    #[inline]
    fn coordinate(&self, i: usize, n: usize) -> f32 {
        ((i as f64 - 0.5 * (n - 1) as f64) * self.spacing) as f32
    }

    #[inline]
    pub fn x(&self, i: usize) -> f32 {
        self.coordinate(i, self.cols)
    }

    #[inline]
    pub fn z(&self, j: usize) -> f32 {
        self.coordinate(j, self.rows)
    }

    /// The vertex at column `i`, row `j`, as stored in the mesh.
    #[inline]
    pub fn vertex(&self, i: usize, j: usize) -> [f32; 3] {
        [self.x(i), self.height(i, j), self.z(j)]
    }

    /// The smooth normal at a vertex: the upward normal `(-dh/dx, 1, -dh/dz)`
    /// of central differences (one-sided on the border), normalised and
    /// rounded to f32 like a mesh file's normals, so that the tracer and the
    /// mesh interpolate the same values.
    pub fn vertex_normal(&self, i: usize, j: usize) -> [f32; 3] {
        let slope = |lo: DVec3, hi: DVec3, axis: usize| (hi.y - lo.y) / (hi[axis] - lo[axis]);
        let p = |i, j| v3(self.vertex(i, j));
        let (i0, i1) = (i.saturating_sub(1), (i + 1).min(self.cols - 1));
        let (j0, j1) = (j.saturating_sub(1), (j + 1).min(self.rows - 1));
        let dx = slope(p(i0, j), p(i1, j), 0);
        let dz = slope(p(i, j0), p(i, j1), 2);
        let n = DVec3::new(-dx, 1.0, -dz).normalize();
        [n.x as f32, n.y as f32, n.z as f32]
    }

    /// The two triangles of cell `(i, j)`, split along the diagonal from
    /// `(i + 1, j)` to `(i, j + 1)`, each wound so that its normal points up
    /// (+y): `[a, c, b]` and `[b, c, d]` for corners `a = (i, j)`,
    /// `b = (i + 1, j)`, `c = (i, j + 1)`, `d = (i + 1, j + 1)`. Returned as
    /// vertex (column, row) pairs.
    #[inline]
    pub fn cell_triangles(i: usize, j: usize) -> [[(usize, usize); 3]; 2] {
        let (a, b, c, d) = ((i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1));
        [[a, c, b], [b, c, d]]
    }

    /// Lowest and highest height.
    pub fn height_range(&self) -> (f32, f32) {
        self.heights
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &h| {
                (lo.min(h), hi.max(h))
            })
    }

    pub fn bounds(&self) -> Aabb {
        let (lo, hi) = self.height_range();
        Aabb::new(
            DVec3::new(self.x(0) as f64, lo as f64, self.z(0) as f64),
            DVec3::new(
                self.x(self.cols - 1) as f64,
                hi as f64,
                self.z(self.rows - 1) as f64,
            ),
        )
    }

    /// The grid as an indexed triangle mesh with vertex normals: vertex
    /// `j * cols + i`, triangles in cell order as [`HeightGrid::cell_triangles`].
    pub fn to_mesh(&self, name: &str) -> TriangleMesh {
        let (cw, ch) = self.cells();
        let mut positions = Vec::with_capacity(self.cols * self.rows);
        let mut normals = Vec::with_capacity(self.cols * self.rows);
        for j in 0..self.rows {
            for i in 0..self.cols {
                positions.push(self.vertex(i, j));
                normals.push(self.vertex_normal(i, j));
            }
        }
        let index = |(i, j): (usize, usize)| (j * self.cols + i) as u32;
        let mut indices = Vec::with_capacity(2 * cw * ch);
        for j in 0..ch {
            for i in 0..cw {
                for tri in Self::cell_triangles(i, j) {
                    indices.push(tri.map(index));
                }
            }
        }
        TriangleMesh {
            name: name.to_string(),
            positions,
            indices,
            normals: Some(normals),
            texcoords: None,
        }
    }

    pub fn memory_bytes(&self) -> usize {
        self.heights.len() * std::mem::size_of::<f32>()
    }
}
