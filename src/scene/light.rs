//! Point and directional lights (hard shadows).

use crate::math::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// Radiant intensity `color` at `position`, falling off with 1/r² when
    /// `falloff` is set.
    Point {
        position: DVec3,
        color: DVec3,
        falloff: bool,
    },
    /// Light travelling along `direction` (from the light toward the scene).
    Directional { direction: DVec3, color: DVec3 },
}
