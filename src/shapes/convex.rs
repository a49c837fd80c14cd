//! A convex solid meets a line in one interval: an entry and an exit, each
//! with what the solid needs to build its hit there (a face). The box and
//! the tetrahedron clip the line against their planes and hand the pair
//! here, which answers the closest hit, the any-hit and the crossings the
//! same way for both.

use crate::shapes::{Crossing, SurfaceHit};

/// Where a line enters and leaves a convex solid: `(t, face)` each, `near.0
/// <= far.0`.
#[derive(Clone, Copy, Debug)]
pub struct Chord<F> {
    pub near: (f64, F),
    pub far: (f64, F),
}

impl<F: Copy> Chord<F> {
    /// The first end in `[t_min, t_max]`.
    #[inline]
    pub fn first_in(&self, t_min: f64, t_max: f64) -> Option<(f64, F)> {
        [self.near, self.far]
            .into_iter()
            .find(|&(t, _)| t >= t_min && t <= t_max)
    }

    /// Whether an end lies in `[t_min, t_max]`.
    #[inline]
    pub fn meets(&self, t_min: f64, t_max: f64) -> bool {
        self.first_in(t_min, t_max).is_some()
    }

    /// The ends in `[t_min, t_max]` as crossings, the entry first.
    pub fn crossings(
        &self,
        t_min: f64,
        t_max: f64,
        hit: impl Fn((f64, F)) -> SurfaceHit,
        out: &mut Vec<Crossing>,
    ) {
        for (end, entering) in [(self.near, true), (self.far, false)] {
            if end.0 >= t_min && end.0 <= t_max {
                out.push(Crossing {
                    hit: hit(end),
                    entering,
                });
            }
        }
    }
}
