//! Geometry primitives shared by every part of the tracer: rays, boxes,
//! affine transforms and the floating-point error helpers that keep the
//! intersection code conservative (pbrt-v4's `gamma(n)` style).
//!
//! Geometry is f64 throughout; f32 appears only where Embree or obvhs need it,
//! and every conversion to f32 rounds outward ([`bounds::Aabb::to_f32_outward`],
//! [`float::next_up_f32`]).

pub mod bounds;
pub mod cost;
pub mod float;
pub mod hash;
pub mod ray;
pub mod transform;

pub use bounds::Aabb;
pub use glam::{DMat3, DMat4, DQuat, DVec2, DVec3};
pub use ray::Ray;
pub use transform::Transform;
