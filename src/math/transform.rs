//! Affine transforms with their inverse, for instancing by ray transformation
//! (the lecture's method: the ray goes into object space by the inverse, points
//! come back by the matrix, normals by the inverse transpose).

use glam::{DAffine3, DMat4, DVec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub m: DAffine3,
    pub inv: DAffine3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        m: DAffine3::IDENTITY,
        inv: DAffine3::IDENTITY,
    };

    /// `None` when the matrix is singular or not finite.
    pub fn from_affine(m: DAffine3) -> Option<Self> {
        let det = m.matrix3.determinant();
        if !det.is_finite() || det.abs() < 1e-300 || !m.translation.is_finite() {
            return None;
        }
        let inv = m.inverse();
        if !inv.matrix3.is_finite() || !inv.translation.is_finite() {
            return None;
        }
        Some(Self { m, inv })
    }

    /// From a row-major 4x4 (the last row must be 0 0 0 1).
    pub fn from_rows(rows: [[f64; 4]; 4]) -> Option<Self> {
        if rows[3] != [0.0, 0.0, 0.0, 1.0] {
            return None;
        }
        let m4 = DMat4::from_cols_array_2d(&rows).transpose();
        Self::from_affine(DAffine3::from_mat4(m4))
    }

    pub fn translate(v: DVec3) -> Self {
        Self {
            m: DAffine3::from_translation(v),
            inv: DAffine3::from_translation(-v),
        }
    }

    pub fn scale(s: DVec3) -> Option<Self> {
        Self::from_affine(DAffine3::from_scale(s))
    }

    /// Rotation about `axis` by `degrees`.
    pub fn rotate(axis: DVec3, degrees: f64) -> Option<Self> {
        let axis = axis.try_normalize()?;
        let m = DAffine3::from_axis_angle(axis, degrees.to_radians());
        Some(Self {
            m,
            inv: m.inverse(),
        })
    }

    /// `self` applied after `first`.
    pub fn then(&self, first: &Transform) -> Self {
        Self {
            m: self.m * first.m,
            inv: first.inv * self.inv,
        }
    }

    pub fn is_identity(&self) -> bool {
        self.m == DAffine3::IDENTITY
    }

    #[inline]
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.m.transform_point3(p)
    }

    #[inline]
    pub fn vector(&self, v: DVec3) -> DVec3 {
        self.m.transform_vector3(v)
    }

    /// Normal from object to world: inverse transpose.
    #[inline]
    pub fn normal(&self, n: DVec3) -> DVec3 {
        self.inv.matrix3.transpose() * n
    }

    /// How much an absolute error of a point can grow under the matrix: its
    /// largest absolute row sum (the infinity norm), so a per-component
    /// error bound `e` in object space is at most `e * error_scale()` in
    /// the outer space.
    #[inline]
    pub fn error_scale(&self) -> f64 {
        let m = self.m.matrix3;
        (0..3)
            .map(|r| m.row(r).abs().element_sum())
            .fold(0.0, f64::max)
    }

    /// The ray in object space; `t` is unchanged because the direction is not
    /// renormalised.
    #[inline]
    pub fn ray_to_object(&self, ray: &crate::math::Ray) -> crate::math::Ray {
        crate::math::Ray {
            origin: self.inv.transform_point3(ray.origin),
            dir: self.inv.transform_vector3(ray.dir),
        }
    }
}
