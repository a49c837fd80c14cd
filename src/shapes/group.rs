//! Rays traced as a group: the arguments a group carries, and a scheduler
//! that runs one search per ray four at a time through a four-point test
//! (a SIMD routine answering for four points about as fast as for one).

use std::ops::ControlFlow;

use crate::math::{DVec3, Ray};

/// One ray of a group traced together ([`super::Shape::intersect_group`]):
/// the arguments of [`super::Shape::intersect_before`].
#[derive(Clone, Copy, Debug)]
pub struct GroupRay {
    pub ray: Ray,
    pub t_min: f64,
    pub t_max: f64,
    pub keep: f64,
}

impl GroupRay {
    /// A placeholder for unused slots of a fixed-size group.
    pub const IDLE: GroupRay = GroupRay {
        ray: Ray {
            origin: DVec3::ZERO,
            dir: DVec3::ZERO,
        },
        t_min: 0.0,
        t_max: 0.0,
        keep: 0.0,
    };
}

/// The most rays [`super::Shape::intersect_group`] is handed at once
/// (Embree's widest packet).
pub const GROUP_MAX: usize = 16;

/// A search along each of several rays (a march, a bisection) that asks,
/// step by step, about one point per ray.
pub trait FourLaneSearch {
    /// One ray's search in progress.
    type State: Copy;
    /// What the test says of one point.
    type Answer: Copy;
    /// One ray's result.
    type Out;
    /// Ray `ray`'s search, or its result if it needs no test.
    fn start(&self, ray: usize) -> ControlFlow<Self::Out, Self::State>;
    /// The point the search asks about next.
    fn probe(&self, ray: usize, state: &Self::State) -> DVec3;
    /// The answers for four points.
    fn test(&self, points: [DVec3; 4]) -> [Self::Answer; 4];
    /// The answer for one point (the same as [`FourLaneSearch::test`]'s),
    /// used where only one lane is busy.
    fn test_one(&self, point: DVec3) -> Self::Answer;
    /// The search after the answer for its probe, or its result.
    fn step(
        &self,
        ray: usize,
        state: &mut Self::State,
        answer: Self::Answer,
    ) -> ControlFlow<Self::Out>;
}

/// Runs the searches of rays `0..rays`, four at a time: a lane whose search
/// ends takes the next ray, so the lanes stay busy up to the last rays.
/// Each search sees the same steps as alone, so `done(ray, result)` gets
/// the same result.
pub fn run_four<S: FourLaneSearch>(search: &S, rays: usize, mut done: impl FnMut(usize, S::Out)) {
    let mut next = 0;
    let mut lanes: [Option<(usize, S::State)>; 4] = [None; 4];
    loop {
        for lane in lanes.iter_mut() {
            while lane.is_none() && next < rays {
                match search.start(next) {
                    ControlFlow::Continue(s) => *lane = Some((next, s)),
                    ControlFlow::Break(out) => done(next, out),
                }
                next += 1;
            }
        }
        let mut busy = lanes.iter().flatten();
        let Some((ray, state)) = busy.next() else {
            return;
        };
        // An idle lane repeats a busy one's point; its answer is unread.
        let spare = search.probe(*ray, state);
        let answers = if busy.next().is_none() {
            [search.test_one(spare); 4]
        } else {
            search.test(lanes.map(|l| l.map_or(spare, |(r, s)| search.probe(r, &s))))
        };
        for (lane, answer) in lanes.iter_mut().zip(answers) {
            if let Some((ray, state)) = lane {
                if let ControlFlow::Break(out) = search.step(*ray, state, answer) {
                    done(*ray, out);
                    *lane = None;
                }
            }
        }
    }
}
