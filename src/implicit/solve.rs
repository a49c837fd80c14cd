//! Root isolation of `g(t) = F(o + t d)` on a ray segment.
//!
//! Interval method (default; after Mitchell 1990 and Knoll et al. 2009):
//! depth-first bisection of `[t0, t1]`, nearest half first. For a segment the
//! tape is evaluated once over `Dual<Interval, 1>`, giving enclosures of `g`
//! and `g'` at the same time:
//!
//! - `0 ∉ g([a, b])`: no root, drop the segment;
//! - `0 ∉ g'([a, b])`: `g` is monotone, so it has a root iff the end values
//!   differ in sign; the root is refined by Newton safeguarded by bisection
//!   inside the bracket (at most one root: nothing can be missed);
//! - otherwise split, down to the width `dt_min` (the t-step that moves the
//!   point by a few ulps of the scene scale — see [`min_width`]). A segment
//!   that narrow with a sign change holds a root; without one, it holds a
//!   zero without a sign change (a touch: `|G|`, `G²`, a tangent ray) iff the
//!   enclosure of `g` over it, rounding included, still contains 0.
//!
//! Nothing is tuned per function: no step length, no gradient bound. The
//! cost adapts: most segments are dropped after one or two evaluations.
//!
//! Lipschitz method (optional, for distance-like functions): sphere tracing
//! with step `|g(t)| / L`, where `L` bounds `|g'|` on the window ahead and is
//! computed by the same interval AD (so it is sound, and shrinks as the
//! window does), not typed by the user.
//!
//! Both honour a budget of tape evaluations per ray (the surface's, by
//! default [`MAX_EVALS`]) so a pathological function (sin(1/x)) cannot hang
//! a render; hitting it is counted in [`budget_exhausted`].
//!
//! Each search adds its segment evaluations, march steps and Newton
//! steps to the ray's work count ([`crate::math::cost`]) once, at its end.

use std::sync::atomic::{AtomicU64, Ordering};

use super::interval::Interval;
use crate::math::cost;
use crate::math::float::UNIT_ROUNDOFF;

/// Per-ray cap on segment evaluations unless a surface sets its own
/// (`implicit` key `budget`).
pub const MAX_EVALS: u32 = 1 << 16;

static EXHAUSTED: AtomicU64 = AtomicU64::new(0);

/// How many ray searches stopped at their evaluation budget since start-up.
pub fn budget_exhausted() -> u64 {
    EXHAUSTED.load(Ordering::Relaxed)
}

/// Counts one search that stopped at its budget (the blob's bisection
/// reports here too, so `render` tells of both).
pub fn note_budget_exhausted() {
    EXHAUSTED.fetch_add(1, Ordering::Relaxed);
}

/// `g` along a ray, in the forms the solver needs.
pub trait RayFunction {
    fn value(&mut self, t: f64) -> f64;
    /// `(g(t), g'(t))`.
    fn value_deriv(&mut self, t: f64) -> (f64, f64);
    /// Enclosures of `g` and `g'` over `[t.lo, t.hi]`, and their values at
    /// the point `m` of it (the same as `value_deriv(m)`).
    fn enclose(&mut self, t: Interval, m: f64) -> Enclosure;
    /// Enclosure of the computed `g(t)` including rounding: the tape over the
    /// point `o + t d` as a degenerate interval.
    fn rounding(&mut self, t: f64) -> Interval;
    /// Whether `g` is defined and continuous everywhere, so that values of
    /// opposite sign at two points prove a root between them.
    fn continuous(&self) -> bool {
        false
    }
}

/// [`RayFunction::enclose`]: `g` and `g'` over a segment and at one point.
#[derive(Clone, Copy, Debug)]
pub struct Enclosure {
    pub v: Interval,
    pub d: Interval,
    /// `g(m)` and `g'(m)`.
    pub gm: f64,
    pub dgm: f64,
}

/// What a search is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Want {
    /// Every root, in increasing `t` (CSG crossings).
    All,
    /// The nearest root, refined (closest hit).
    First,
    /// Whether there is a root at all (shadow rays): the first crossing is
    /// reported unrefined (`t` within its bracket `width`), and for a
    /// [`RayFunction::continuous`] `g` a sign change between two evaluated
    /// points is enough.
    Any,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RootKind {
    /// `g` goes from >= 0 to < 0 (outside to inside): `entering`.
    Crossing { entering: bool },
    /// `g` reaches 0 without changing sign.
    Touch,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Root {
    pub t: f64,
    pub kind: RootKind,
    /// Width of the final bracket (error in t).
    pub width: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Interval,
    Lipschitz,
}

/// The narrowest segment worth splitting: where the point `o + t d` moves by
/// 8 ulps of the largest coordinate involved (ray origin, segment ends,
/// `scale` = the shape's box). Below it the tape cannot resolve anything.
pub fn min_width(origin_mag: f64, dir_mag: f64, t_mag: f64, scale: f64) -> f64 {
    let p = origin_mag + t_mag * dir_mag + scale;
    (8.0 * UNIT_ROUNDOFF * p / dir_mag).max(f64::MIN_POSITIVE)
}

/// `s(v)`: inside (< 0) or not; NaN is "undefined".
#[inline]
fn inside(v: f64) -> bool {
    v < 0.0
}

/// Newton steps per refinement before giving up on a bracket (bisection
/// alone halves a bracket of any f64 width to `dt_min` in fewer).
const MAX_REFINE_STEPS: u32 = 200;

/// Newton in a bracket `[a, b]` with `inside(ga) != inside(gb)`, from
/// `start = (x, g(x), g'(x))` inside it, safeguarded
/// by bisection (Numerical Recipes' `rtsafe`: bisect when the Newton point
/// leaves the bracket or the step is not half the one before last). Returns
/// a point of the final bracket and the bracket's width (at most `dt_min`).
///
/// Newton converging from one side moves only that end of the bracket, so
/// once its step is below `dt_min / 2` the next evaluation is a probe a
/// quarter of `dt_min` beyond the Newton point: it lands past the root and
/// closes the bracket from the other side in one evaluation.
fn refine(
    g: &mut impl RayFunction,
    (mut a, mut b): (f64, f64),
    ga: f64,
    start: (f64, f64, f64),
    dt_min: f64,
) -> (f64, f64) {
    let a_in = inside(ga);
    let (mut x, mut v, mut dv) = start;
    // The best estimate: the last Newton point.
    let mut best = x;
    let (mut step, mut step_old) = (b - a, b - a);
    let mut steps = 0;
    for i in 0..MAX_REFINE_STEPS {
        steps = i + 1;
        if i > 0 {
            (v, dv) = g.value_deriv(x);
        }
        if v == 0.0 {
            cost::add(steps as u64);
            return (x, 0.0);
        }
        // Undefined (NaN) is not inside: the bracket keeps its defined end.
        if !v.is_nan() && inside(v) == a_in {
            a = x;
        } else {
            b = x;
        }
        if b - a <= dt_min {
            break;
        }
        let dx = v / dv;
        let newton = x - dx;
        let last = step;
        if dx.abs() < 0.5 * dt_min {
            // Converged (the Newton point may even round to x): probe past it.
            best = newton;
            let q = dx.abs() + 0.25 * dt_min;
            let probe = if dx > 0.0 { x - q } else { x + q };
            step = q;
            x = if probe > a && probe < b {
                probe
            } else {
                0.5 * (a + b)
            };
        } else if newton > a && newton < b && dx.abs() <= 0.5 * step_old {
            best = newton;
            step = dx.abs();
            x = newton;
        } else {
            step = 0.5 * (b - a);
            x = 0.5 * (a + b);
        }
        step_old = last;
    }
    cost::add(steps as u64);
    let t = if best >= a && best <= b {
        best
    } else {
        0.5 * (a + b)
    };
    (t, b - a)
}

/// The roots `want` asks for of `g` in `[t0, t1]`, in increasing `t`,
/// within the default budget [`MAX_EVALS`].
pub fn find_roots(
    g: &mut impl RayFunction,
    t0: f64,
    t1: f64,
    dt_min: f64,
    want: Want,
    out: &mut Vec<Root>,
) {
    if t0 <= t1 {
        let ends = ((t0, g.value(t0)), (t1, g.value(t1)));
        find_roots_from(g, ends, dt_min, want, MAX_EVALS, out);
    }
}

/// A segment of the search with the values of `g` at its ends.
#[derive(Clone, Copy, Debug, Default)]
struct Segment {
    a: f64,
    b: f64,
    ga: f64,
    gb: f64,
}

thread_local! {
    /// The search stack, kept per thread so a ray allocates nothing (a
    /// nested search, if any, gets a fresh one).
    static STACK: std::cell::RefCell<Vec<Segment>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// [`find_roots`] with `g` already evaluated at the ends: `((t0, g(t0)),
/// (t1, g(t1)))` (the box faces of a shape test those values anyway), and
/// at most `budget` segment evaluations.
pub fn find_roots_from(
    g: &mut impl RayFunction,
    ends: ((f64, f64), (f64, f64)),
    dt_min: f64,
    want: Want,
    budget: u32,
    out: &mut Vec<Root>,
) {
    let mut stack = STACK.with(|s| std::mem::take(&mut *s.borrow_mut()));
    stack.clear();
    let evals = search(g, ends, dt_min, want, budget, out, &mut stack);
    cost::add(evals as u64);
    STACK.with(|s| *s.borrow_mut() = stack);
}

fn search(
    g: &mut impl RayFunction,
    ((t0, g0), (t1, g1)): ((f64, f64), (f64, f64)),
    dt_min: f64,
    want: Want,
    budget: u32,
    out: &mut Vec<Root>,
    stack: &mut Vec<Segment>,
) -> u32 {
    if !(t0 <= t1) {
        return 0;
    }
    let sign_change_proves_root = want == Want::Any && g.continuous();
    let crossing = |a: f64, b: f64, ga: f64, width: f64, t: f64| Root {
        t,
        kind: RootKind::Crossing {
            entering: !inside(ga),
        },
        width: width.min(b - a),
    };
    stack.push(Segment {
        a: t0,
        b: t1,
        ga: g0,
        gb: g1,
    });
    let mut evals = 0u32;
    while let Some(Segment { a, b, ga, gb }) = stack.pop() {
        let defined = !ga.is_nan() && !gb.is_nan();
        if sign_change_proves_root && defined && inside(ga) != inside(gb) {
            out.push(crossing(a, b, ga, b - a, 0.5 * (a + b)));
            return evals;
        }
        evals += 1;
        if evals > budget {
            EXHAUSTED.fetch_add(1, Ordering::Relaxed);
            return evals;
        }
        let m = 0.5 * (a + b);
        let e = g.enclose(Interval::new(a, b), m);
        let (v, dv, gm) = (e.v, e.d, e.gm);
        if v.is_empty() || !v.contains_zero() {
            continue;
        }
        let narrow = b - a <= dt_min;
        if defined && (!dv.contains_zero() || narrow) {
            if inside(ga) != inside(gb) {
                if want == Want::Any {
                    out.push(crossing(a, b, ga, b - a, m));
                    return evals;
                }
                let (t, width) = refine(g, (a, b), ga, (m, gm, e.dgm), dt_min);
                out.push(crossing(a, b, ga, width, t));
                if want != Want::All {
                    return evals;
                }
                continue;
            }
            if !dv.contains_zero() {
                continue;
            }
        }
        if narrow {
            // A zero without a sign change (`|G|`, `G²`, a tangent ray): the
            // segment is as narrow as the point's coordinates resolve and the
            // enclosure of `g` over it, which includes every rounding error,
            // holds 0, so `g`'s minimum on it is 0 within its error bound. The
            // touch is reported at the end or midpoint nearest to 0. (A
            // minimum that is positive by more than the bound is dropped
            // above, where the enclosure excludes 0.)
            let best = [(a, ga), (m, gm), (b, gb)]
                .into_iter()
                .filter(|(_, v)| !v.is_nan())
                .min_by(|x, y| x.1.abs().total_cmp(&y.1.abs()));
            if let Some((t, _)) = best {
                out.push(Root {
                    t,
                    kind: RootKind::Touch,
                    width: b - a,
                });
                if want != Want::All {
                    return evals;
                }
            }
            continue;
        }
        stack.push(Segment {
            a: m,
            b,
            ga: gm,
            gb,
        });
        stack.push(Segment {
            a,
            b: m,
            ga,
            gb: gm,
        });
    }
    evals
}

/// Sphere tracing with interval-derived Lipschitz bounds, at most `budget`
/// steps (a window handed to the interval method gets a budget of its own).
pub fn find_roots_lipschitz(
    g: &mut impl RayFunction,
    t0: f64,
    t1: f64,
    dt_min: f64,
    want: Want,
    budget: u32,
    out: &mut Vec<Root>,
) {
    let steps = lipschitz_search(g, t0, t1, dt_min, want, budget, out);
    cost::add(steps as u64);
}

/// [`find_roots_lipschitz`]'s march; returns its steps.
fn lipschitz_search(
    g: &mut impl RayFunction,
    t0: f64,
    t1: f64,
    dt_min: f64,
    want: Want,
    budget: u32,
    out: &mut Vec<Root>,
) -> u32 {
    let first_only = want != Want::All;
    if !(t0 <= t1) {
        return 0;
    }
    let mut t = t0;
    let mut gt = g.value(t);
    let mut window = t1 - t0;
    let mut evals = 0u32;
    let (mut tp, mut gp) = (t, gt);
    while t < t1 {
        evals += 1;
        if evals > budget {
            EXHAUSTED.fetch_add(1, Ordering::Relaxed);
            return evals;
        }
        // A step that rounding carried just past a crossing: refine it in
        // the bracket behind.
        if t > tp && !gt.is_nan() && !gp.is_nan() && inside(gt) != inside(gp) {
            let (v, dv) = g.value_deriv(0.5 * (tp + t));
            let (rt, width) = refine(g, (tp, t), gp, (0.5 * (tp + t), v, dv), dt_min);
            out.push(Root {
                t: rt,
                kind: RootKind::Crossing {
                    entering: !inside(gp),
                },
                width,
            });
            if first_only {
                return evals;
            }
        }
        (tp, gp) = (t, gt);
        let w = window.min(t1 - t).max(dt_min);
        let span = Interval::new(t, (t + w).min(t1));
        let Enclosure { v, d: dv, .. } = g.enclose(span, span.mid());
        if !v.is_empty() && !v.contains_zero() {
            // No root in the window at all.
            t += w;
            gt = g.value(t.min(t1));
            window = 2.0 * w;
            continue;
        }
        let lip = dv.mag();
        let step = if gt.is_nan() {
            // Undefined here: fall back to the interval method on the window.
            let mut sub = Vec::new();
            let end = (t + w).min(t1);
            let ends = ((t, gt), (end, g.value(end)));
            find_roots_from(g, ends, dt_min, want, budget, &mut sub);
            let stop = first_only && !sub.is_empty();
            out.extend(sub);
            if stop {
                return evals;
            }
            t += w;
            gt = g.value(t.min(t1));
            continue;
        } else if lip > 0.0 {
            gt.abs() / lip
        } else {
            w
        };
        if step >= w {
            t += w;
            gt = g.value(t.min(t1));
            window = 2.0 * w;
            continue;
        }
        if step <= dt_min {
            if w > 4.0 * dt_min {
                // The bound is too coarse to tell (an unbounded derivative
                // somewhere in a wide window): halve the window, stay put.
                window = 0.5 * w;
                continue;
            }
            // At the surface: bracket the crossing just ahead and refine.
            let b = (t + w).min(t1);
            let gb = g.value(b);
            let root = if !gb.is_nan() && inside(gt) != inside(gb) {
                let (v, dv) = g.value_deriv(0.5 * (t + b));
                let (rt, width) = refine(g, (t, b), gt, (0.5 * (t + b), v, dv), dt_min);
                Some(Root {
                    t: rt,
                    kind: RootKind::Crossing {
                        entering: !inside(gt),
                    },
                    width,
                })
            } else if g
                .enclose(Interval::new(t, b), 0.5 * (t + b))
                .v
                .contains_zero()
            {
                // No sign change, but `g`'s minimum over the last narrow
                // window is 0 within its error bound (the interval method's
                // touch rule).
                Some(Root {
                    t,
                    kind: RootKind::Touch,
                    width: w,
                })
            } else {
                None
            };
            if let Some(r) = root {
                out.push(r);
                if first_only {
                    return evals;
                }
            }
            // Step past it.
            t = b + dt_min;
            gt = g.value(t.min(t1));
            (tp, gp) = (t, gt);
            window = t1 - t;
            continue;
        }
        t += step;
        gt = g.value(t.min(t1));
        // The bound holds on the window; shrink it toward the step size so
        // the next bound is tighter.
        window = (8.0 * step).min(w);
    }
    evals
}
