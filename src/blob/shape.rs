//! The blob as a [`Shape`]: isosurface `P(x) = τ` of a BlobTree, solid
//! where `P > τ` (`τ > 0`, so far from every skeleton, where `P = 0`, is
//! outside).
//!
//! Per ray ([`Blob::sweep`]): the component BVH gives the supports the ray
//! crosses, sorted into spans with a constant active set
//! ([`super::spans`]). On each span:
//!
//! 1. **Cull**: the enclosure of the field over the span (kernel bounds,
//!    [`super::field`]) is compared with `τ`; if it excludes `τ` the span has
//!    no crossing and its inside/outside state is known.
//! 2. **Exact** (all-sum tree, every active component a point or ellipsoid
//!    with a kernel polynomial in `q` there): the field along the span is a
//!    polynomial of degree <= 6 in the span parameter `s in [0, 1]`, formed
//!    from the ray conditioned to the span (origin at its start, direction
//!    times its length, [`RayConditioning`]), and solved by
//!    `Solver::Auto` in `All` mode.
//! 3. **Robust isolation** otherwise (rational and exponential kernels,
//!    segments, polygons, the outer piece of the three-piece kernel,
//!    max/min/difference nodes): recursive bisection driven by the span's
//!    own Lipschitz bounds — a sub-segment is discarded when the value
//!    enclosure excludes `τ`, and a bracketed sign change on a sub-segment
//!    whose derivative enclosure excludes 0 is a single simple root, refined
//!    by the Illinois method. There is no fixed step: the bounds decide the
//!    subdivision, which only bottoms out (at 2^-40 of the span) next to
//!    tangencies, where a touching ray reports nothing.
//!
//! Crossings are the changes of the inside state between consecutive
//! sub-intervals, so tangent (double) roots produce no crossing and every
//! reported crossing alternates entering/leaving. Normals are `-∇P` from
//! the analytic gradient. `contains(p)` is `P(p) > τ`.

use std::cell::RefCell;
use std::ops::ControlFlow;

use smallvec::SmallVec;

use crate::blob::bvh::ComponentBvh;
use crate::blob::field::{Component, FieldVal, Iv, PointVal, RangeVal};
use crate::blob::spans::{self, Scratch, Support, Walk};
use crate::blob::tree::{BlendOp, Tree};
use crate::implicit::solve::note_budget_exhausted;
use crate::math::float::gamma;
use crate::math::{cost, Aabb, DVec3, Ray};
use crate::poly::bernstein::sign_on_unit_interval;
use crate::poly::{Poly, RayConditioning, SolveMode, Solver};
use crate::shapes::{Crossing, NotSolid, Shape, SurfaceHit};

/// Deepest bisection of a span in the robust path (2^-40 of its length).
const MAX_DEPTH: u32 = 40;
const MAX_ILLINOIS: u32 = 100;
/// Most field enclosures the robust path evaluates on one span. Isolating
/// the roots of a shipped blob takes far fewer; a span that needs more
/// has a field no bisection resolves.
const MAX_EVALS: u32 = 1 << 12;

/// How rays are solved (see the module docs). `Auto` is the default and
/// what scenes use unless they say otherwise.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum March {
    /// Exact polynomial spans where the field allows, robust isolation
    /// elsewhere.
    Auto,
    /// Robust (Lipschitz-bounded) isolation on every span, no polynomial
    /// path: the reference setting.
    Robust,
    /// Diagnostic only: `n` fixed steps over the ray's part in the bounds,
    /// bisection at sign changes. Misses features thinner than a step; it
    /// exists so tests can show what the robust solver is protecting
    /// against.
    Sample(u32),
}

#[derive(Debug)]
pub struct Blob {
    comps: Vec<Component>,
    tree: Tree,
    bvh: ComponentBvh,
    /// Per component: where its field is a polynomial along rays, as the
    /// `q` below which its kernel is one (1: the whole support, 0: nowhere;
    /// 0 too unless `d²` is a quadratic along rays).
    cores: Vec<f64>,
    bounds: Aabb,
    march: March,
    /// Material of each part (index = [`Component::part`]); part 0 is the
    /// blob's own (`None`).
    parts: Vec<Option<u32>>,
}

thread_local! {
    // Boxed: taking one out and putting it back moves a pointer, not the
    // buffers' headers (a nested sweep takes its own).
    #[allow(clippy::vec_box)]
    static SCRATCH: RefCell<Vec<Box<Scratch>>> = const { RefCell::new(Vec::new()) };
}

fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    let mut s = SCRATCH.with(|p| p.borrow_mut().pop()).unwrap_or_default();
    let r = f(&mut s);
    SCRATCH.with(|p| p.borrow_mut().push(s));
    r
}

/// The state of one ray's sweep across its spans.
struct SpanSweep<'r> {
    ray: &'r Ray,
    dir_len: f64,
    t_min: f64,
    t_max: f64,
    /// Inside the blob at the current span's start (`None` until known:
    /// the ray starts inside a support).
    state: Option<bool>,
    search: Search,
    /// Reused by every span's solve.
    res: SpanResult,
}

/// What a sweep looks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Search {
    /// Every crossing at its refined `t` (closest hits, CSG).
    Crossings,
    /// Whether there is a crossing in `[t_min, t_max]` (shadow rays): a
    /// robust span stops at its first bracketed root and refines it only
    /// when its bracket straddles `t_max`, which gives the answer of
    /// [`Search::Crossings`] without its work.
    Any,
}

/// A shadow ray's question to one span: is there a crossing before
/// `t_max`, the ray being in `state` at the span's start?
#[derive(Clone, Copy, Debug)]
struct AnyBefore {
    t_max: f64,
    state: Option<bool>,
}

/// A crossing found by [`Blob::sweep`], before its hit is built (which
/// shadow rays skip): where, which way, and the components active there.
struct Found<'a> {
    t: f64,
    entering: bool,
    active: &'a [u32],
    /// The length of the span it lies on (bounds its error in `t`).
    span: f64,
}

/// What a span solve found: roots strictly inside, and the inside state of
/// each sub-interval between them (`roots.len() + 1` states).
#[derive(Default)]
struct SpanResult {
    roots: SmallVec<[f64; 8]>,
    states: SmallVec<[bool; 9]>,
}

impl Blob {
    /// A blob from its components and tree. When the tree is all sums the
    /// sum weights are folded into the component weights. Fails on an
    /// empty blob or a non-positive threshold.
    pub fn new(mut comps: Vec<Component>, mut tree: Tree) -> Result<Self, String> {
        if comps.is_empty() {
            return Err("a blob needs at least one component".into());
        }
        if !(tree.tau > 0.0 && tree.tau.is_finite()) {
            return Err("the threshold must be positive".into());
        }
        tree.linear = tree.nodes.iter().all(|n| n.op == BlendOp::Sum);
        if comps
            .iter()
            .any(|c| c.implicit.as_ref().is_some_and(|l| l.tau != tree.tau))
        {
            return Err("an implicit leaf was built for another threshold".into());
        }
        if tree.linear {
            for c in &mut comps {
                let mut w = 1.0;
                let mut at = Some(c.parent);
                while let Some(i) = at {
                    let n = &tree.nodes[i as usize];
                    if n.parent.is_some() {
                        w *= n.weight;
                    }
                    at = n.parent.map(|(p, _)| p);
                }
                c.weight *= w;
            }
        }
        let boxes: Vec<Aabb> = comps.iter().map(|c| c.support_box()).collect();
        let bounds = boxes.iter().fold(Aabb::EMPTY, |b, x| b.union(*x));
        let cores = comps
            .iter()
            .map(|c| {
                let quadratic = c.implicit.is_none()
                    && c.kernel.poly_in_q().is_some()
                    && c.skeleton.quadratic(DVec3::ZERO, DVec3::X).is_some();
                if quadratic {
                    c.kernel.polynomial_below()
                } else {
                    0.0
                }
            })
            .collect();
        Ok(Blob {
            bvh: ComponentBvh::build(&boxes),
            comps,
            tree,
            cores,
            bounds,
            march: March::Auto,
            parts: vec![None],
        })
    }

    /// The ray solver (default [`March::Auto`]).
    pub fn with_march(mut self, m: March) -> Self {
        self.march = m;
        self
    }

    /// Materials of parts `1..` (part 0 is the blob's own material); every
    /// component's [`Component::part`] must be below `parts.len() + 1`.
    pub fn with_part_materials(mut self, parts: Vec<Option<u32>>) -> Result<Self, String> {
        let n = parts.len() as u32 + 1;
        if self.comps.iter().any(|c| c.part >= n) {
            return Err("a component names a part without a material".into());
        }
        self.parts = std::iter::once(None).chain(parts).collect();
        Ok(self)
    }

    /// A blob from a nested tree and its threshold.
    pub fn from_tree(root: crate::blob::tree::NodeDesc, tau: f64) -> Result<Self, String> {
        let (comps, tree) = crate::blob::tree::flatten(root, tau);
        Self::new(comps, tree)
    }

    pub fn components(&self) -> &[Component] {
        &self.comps
    }

    pub fn threshold(&self) -> f64 {
        self.tree.tau
    }

    /// The field `P(x)` with its gradient (all components, via the BVH).
    pub fn field(&self, x: DVec3) -> PointVal {
        let mut active: SmallVec<[u32; 32]> = SmallVec::new();
        self.bvh.visit_point(x, |i| active.push(i));
        active.sort_unstable();
        self.point(&active, x, DVec3::ZERO)
    }

    fn point(&self, active: &[u32], x: DVec3, dir: DVec3) -> PointVal {
        if self.tree.linear {
            active.iter().fold(PointVal::zero(), |acc, &i| {
                acc.add(self.comps[i as usize].point(x, dir))
            })
        } else {
            self.tree.eval(active.iter().map(|&i| {
                let c = &self.comps[i as usize];
                (c.parent, c.position, c.point(x, dir))
            }))
        }
    }

    fn range(&self, active: &[u32], xm: DVec3, dir: DVec3, dir_len: f64, h: f64) -> RangeVal {
        if self.tree.linear {
            active.iter().fold(RangeVal::zero(), |acc, &i| {
                acc.add(self.comps[i as usize].range(xm, dir, dir_len, h))
            })
        } else {
            self.tree.eval(active.iter().map(|&i| {
                let c = &self.comps[i as usize];
                (c.parent, c.position, c.range(xm, dir, dir_len, h))
            }))
        }
    }

    /// `P(o + t d) - τ`.
    fn g(&self, active: &[u32], ray: &Ray, t: f64) -> f64 {
        self.point(active, ray.at(t), ray.dir).v - self.tree.tau
    }

    /// The exact path: the span's field as a polynomial in `s in [0, 1]`.
    ///
    /// `Some(inside)` when the span has no crossing; otherwise `out`.
    fn solve_polynomial(
        &self,
        active: &[u32],
        ray: &Ray,
        t0: f64,
        t1: f64,
        out: &mut SpanResult,
    ) -> Option<bool> {
        let cond = RayConditioning::from_interval(t0, t1);
        let o = ray.at(cond.t_offset);
        let v = ray.dir * cond.t_scale;
        let mut c = [0.0f64; 7];
        c[0] = -self.tree.tau;
        let mut degree = 0;
        for &i in active {
            let comp = &self.comps[i as usize];
            let Some(q) = comp.skeleton.quadratic(o, v) else {
                continue;
            };
            let q = q.map(|x| x * comp.inv_r2);
            let f = comp.kernel.poly_in_q().unwrap_or(&[]);
            let w = comp.weight;
            // Unrolled for each kernel's length (the same operations).
            let deg = if let Ok(f) = <&[f64; 3]>::try_from(f) {
                add_kernel_poly(&mut c, q, w, f)
            } else if let Ok(f) = <&[f64; 4]>::try_from(f) {
                add_kernel_poly(&mut c, q, w, f)
            } else if let Ok(f) = <&[f64; 2]>::try_from(f) {
                add_kernel_poly(&mut c, q, w, f)
            } else {
                0
            };
            degree = degree.max(deg);
        }
        // Most spans the cull cannot decide still stay on one side of τ.
        if let Some(inside) = sign_on_unit_interval(&c[..=degree]) {
            return Some(inside);
        }
        out.roots.clear();
        out.states.clear();
        let p = Poly::new(&c[..=degree]);
        let roots = Solver::Auto.solve(&p, 0.0, 1.0, SolveMode::All);
        let mut prev = 0.0;
        for &s in roots.iter().filter(|&&s| s > 0.0 && s < 1.0) {
            out.states.push(p.eval(0.5 * (prev + s)) > 0.0);
            out.roots.push(cond.to_t(s));
            prev = s;
        }
        out.states.push(p.eval(0.5 * (prev + 1.0)) > 0.0);
        None
    }

    /// The robust path on `[a, b]` with known `g(a)`, `g(b)`. `ANY`
    /// (shadow rays): it stops at the first root, and pushes a bracket's
    /// end instead of refining it when the whole bracket lies on one side
    /// of `t_max` (the refined root would lie on that side too).
    #[allow(clippy::too_many_arguments)]
    fn isolate<const ANY: bool>(
        &self,
        active: &[u32],
        ray: &Ray,
        dir_len: f64,
        a: f64,
        b: f64,
        ga: f64,
        gb: f64,
        depth: u32,
        t_max: f64,
        evals: &mut u32,
        roots: &mut SmallVec<[f64; 8]>,
    ) {
        if ANY && !roots.is_empty() {
            return;
        }
        // A field that oscillates faster than any bisection resolves
        // (`sin(1e30 x)`) keeps every enclosure around τ, and the full tree
        // to MAX_DEPTH is 2^40 cells: past the budget the span reports what
        // it has found, and the give-up is counted like an implicit's.
        if *evals >= MAX_EVALS {
            if *evals == MAX_EVALS {
                note_budget_exhausted();
                *evals += 1;
            }
            return;
        }
        *evals += 1;
        let m = 0.5 * (a + b);
        let h = 0.5 * (b - a);
        let r = self.range(active, ray.at(m), ray.dir, dir_len, h);
        let v = Iv::new(r.v.lo - self.tree.tau, r.v.hi - self.tree.tau);
        if !v.contains_zero() {
            return;
        }
        let change = (ga > 0.0) != (gb > 0.0);
        if !r.d.contains_zero() || depth >= MAX_DEPTH || m <= a || m >= b {
            // Monotone (at most one simple root), or as deep as we go.
            if change {
                let root = if ANY && b <= t_max {
                    b
                } else if ANY && a > t_max {
                    a
                } else {
                    self.illinois(active, ray, a, b, ga, gb)
                };
                roots.push(root);
            }
            return;
        }
        let gm = self.g(active, ray, m);
        let d = depth + 1;
        self.isolate::<ANY>(active, ray, dir_len, a, m, ga, gm, d, t_max, evals, roots);
        self.isolate::<ANY>(active, ray, dir_len, m, b, gm, gb, d, t_max, evals, roots);
    }

    /// Illinois (modified regula falsi) on a bracket with a sign change.
    fn illinois(
        &self,
        active: &[u32],
        ray: &Ray,
        mut a: f64,
        mut b: f64,
        mut ga: f64,
        mut gb: f64,
    ) -> f64 {
        let mut side = 0i8;
        let mut steps = 0u64;
        for _ in 0..MAX_ILLINOIS {
            if b - a <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) {
                break;
            }
            steps += 1;
            let mut t = (a * gb - b * ga) / (gb - ga);
            if !(t > a && t < b) {
                t = 0.5 * (a + b);
            }
            let gt = self.g(active, ray, t);
            if gt == 0.0 {
                cost::add(steps);
                return t;
            }
            if (gt > 0.0) == (ga > 0.0) {
                a = t;
                ga = gt;
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            } else {
                b = t;
                gb = gt;
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            }
        }
        cost::add(steps);
        0.5 * (a + b)
    }

    /// An enclosure of the field over the span `[t0, t1]` (the cull).
    fn span_value(
        &self,
        walk: &Walk,
        sups: &[Support],
        ray: &Ray,
        dir_len: f64,
        t0: f64,
        t1: f64,
    ) -> Iv {
        let value = |s: &Support| {
            self.comps[s.comp as usize].value_range(s.chord.as_ref(), ray, dir_len, t0, t1)
        };
        if self.tree.linear {
            walk.supports(sups)
                .fold(Iv::ZERO, |acc, s| acc.plus(value(s)))
        } else {
            self.tree.eval(walk.supports(sups).map(|s| {
                let c = &self.comps[s.comp as usize];
                (c.parent, c.position, value(s))
            }))
        }
    }

    /// The span `[t0, t1]`: `Some(inside)` when it has no crossing (the
    /// usual case, decided by the cull or the certificate), otherwise its
    /// roots and states in `out`. `any` (shadow rays): only the first
    /// change of state matters (see [`Search::Any`]).
    #[allow(clippy::too_many_arguments)]
    fn solve_span(
        &self,
        walk: &mut Walk,
        sups: &[Support],
        ray: &Ray,
        dir_len: f64,
        t0: f64,
        t1: f64,
        any: Option<AnyBefore>,
        out: &mut SpanResult,
    ) -> Option<bool> {
        // A span is a unit of the ray's work, and so is each enclosure and
        // regula-falsi step spent on it.
        cost::add(1);
        let tau = self.tree.tau;
        // Below τ even at every component's peak: outside, nothing to do.
        if self.tree.linear && walk.peak_sum() < tau {
            return Some(false);
        }
        let v = self.span_value(walk, sups, ray, dir_len, t0, t1);
        if v.lo > tau || v.hi < tau {
            return Some(v.lo > tau);
        }
        let polynomial = walk.all_polynomial();
        let active = walk.components();
        if polynomial && self.tree.linear && self.march == March::Auto {
            return self.solve_polynomial(active, ray, t0, t1, out);
        }
        out.roots.clear();
        out.states.clear();
        let (ga, gb) = (self.g(active, ray, t0), self.g(active, ray, t1));
        let mut inside = ga > 0.0;
        let roots = &mut out.roots;
        match any {
            // The state changes at `t0` already: that is the crossing.
            Some(AnyBefore {
                state: Some(state), ..
            }) if state != inside => {}
            Some(AnyBefore { t_max, .. }) => {
                let evals = &mut 0;
                self.isolate::<true>(active, ray, dir_len, t0, t1, ga, gb, 0, t_max, evals, roots);
                cost::add(*evals as u64);
            }
            None => {
                let t_max = f64::INFINITY;
                let evals = &mut 0;
                self.isolate::<false>(active, ray, dir_len, t0, t1, ga, gb, 0, t_max, evals, roots);
                cost::add(*evals as u64);
            }
        }
        out.states.push(inside);
        for _ in 0..out.roots.len() {
            inside = !inside;
            out.states.push(inside);
        }
        None
    }

    fn hit_at(&self, active: &[u32], ray: &Ray, t: f64, span: f64) -> SurfaceHit {
        let x = ray.at(t);
        let pv = self.point(active, x, ray.dir);
        let n = -pv.grad;
        // Error in t from the residual and the rounding of the field sum,
        // over the slope; plus the rounding of o + t d.
        let resid = (pv.v - self.tree.tau).abs() + 8.0 * f64::EPSILON * (pv.mag + self.tree.tau);
        let err_t = if pv.dv != 0.0 {
            (resid / pv.dv.abs()).min(span)
        } else {
            span
        };
        let error = ray.dir.length() * err_t
            + gamma(3) * (ray.origin.abs() + (t * ray.dir).abs()).max_element();
        SurfaceHit {
            t,
            normal: n,
            shading_normal: n,
            error,
            part: self.dominant_part(active, x),
        }
    }

    /// The part that decides the field at `x` (see [`Tagged`]); 0 when no
    /// part has its own material. An all-sum tree: the active component
    /// with the largest weighted potential; otherwise the tree is evaluated
    /// over every component (once per hit) and followed from the root.
    fn dominant_part(&self, active: &[u32], x: DVec3) -> u32 {
        if self.parts.len() <= 1 {
            return 0;
        }
        if self.tree.linear {
            let mut best = (f64::NEG_INFINITY, 0);
            for &i in active {
                let c = &self.comps[i as usize];
                let v = c.point(x, DVec3::ZERO).v;
                if v > best.0 {
                    best = (v, c.part);
                }
            }
            return best.1;
        }
        self.tree
            .eval(self.comps.iter().map(|c| {
                let v = c.point(x, DVec3::ZERO).v;
                (
                    c.parent,
                    c.position,
                    Tagged {
                        v,
                        best: v,
                        part: c.part,
                    },
                )
            }))
            .part
    }

    /// [`March::Sample`]: fixed steps over the bounds, bisection.
    fn sweep_sampled(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        n: u32,
        mut emit: impl FnMut(Found) -> bool,
    ) {
        let Some((t0, t1)) = self.bounds.ray_range(ray, t_min, t_max) else {
            return;
        };
        let inside = |t: f64| self.field(ray.at(t)).v > self.tree.tau;
        let n = n.max(1);
        let dt = (t1 - t0) / n as f64;
        let mut prev = (t0, inside(t0));
        for k in 1..=n {
            let t = if k == n { t1 } else { t0 + k as f64 * dt };
            let st = inside(t);
            if st != prev.1 {
                let (mut a, mut b) = (prev.0, t);
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if inside(m) == prev.1 {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                let th = 0.5 * (a + b);
                let mut active: SmallVec<[u32; 32]> = SmallVec::new();
                self.bvh.visit_point(ray.at(th), |i| active.push(i));
                active.sort_unstable();
                let found = Found {
                    t: th,
                    entering: st,
                    active: &active,
                    span: b - a,
                };
                if !emit(found) {
                    return;
                }
            }
            prev = (t, st);
        }
    }

    /// Walks the ray's spans from `t_min`, calling `emit` for every crossing
    /// in `[t_min, t_max]` in order until it returns false.
    pub fn sweep(&self, ray: &Ray, t_min: f64, t_max: f64, mut emit: impl FnMut(Crossing) -> bool) {
        self.search(ray, t_min, t_max, Search::Crossings, |f| {
            let hit = self.hit_at(f.active, ray, f.t, f.span);
            emit(Crossing {
                hit,
                entering: f.entering,
            })
        });
    }

    /// [`Blob::sweep`] for `search`, before the hits are built.
    fn search(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        search: Search,
        mut emit: impl FnMut(Found) -> bool,
    ) {
        // NaN or infinite parts would keep the span walk from ending.
        if !ray.is_defined() || t_min.is_nan() || t_max.is_nan() || t_min > t_max {
            return;
        }
        let dir_len = ray.dir.length();
        if let March::Sample(n) = self.march {
            return self.sweep_sampled(ray, t_min, t_max, n, emit);
        }
        with_scratch(|s| {
            let clipped = spans::collect(
                &self.comps,
                &self.bvh,
                &self.cores,
                ray,
                t_min,
                t_max,
                &mut s.supports,
            );
            let mut sweep = SpanSweep {
                ray,
                dir_len,
                t_min,
                t_max,
                state: if clipped { None } else { Some(false) },
                search,
                res: SpanResult::default(),
            };
            // Below τ even with every support at its peak at once: the ray
            // meets no surface.
            if self.tree.linear && spans::peak_sum(&s.supports) < self.tree.tau {
                return;
            }
            let mut at = s.walk.start(&s.supports);
            while let Some(t0) = at {
                at = s.walk.advance(&mut s.supports, t0);
                let Some(t1) = at else { break };
                if t0 > t_max {
                    break;
                }
                // Outside and staying so (below τ even at every active
                // component's peak): nothing to solve or report.
                let below = self.tree.linear && s.walk.peak_sum() < self.tree.tau;
                if below && sweep.state == Some(false) {
                    continue;
                }
                if self.sweep_span(&mut sweep, s, t0, t1, &mut emit).is_break() {
                    break;
                }
            }
        });
    }

    /// The crossings on one span `[t0, t1]` between events, with the active
    /// set of `s`; `Break` once `emit` wants no more or `t_max` is passed.
    fn sweep_span(
        &self,
        sw: &mut SpanSweep,
        s: &mut Scratch,
        t0: f64,
        t1: f64,
        emit: &mut impl FnMut(Found) -> bool,
    ) -> ControlFlow<()> {
        let ray = sw.ray;
        if s.walk.is_empty() {
            if sw.state == Some(true) {
                // Only rounding gets here (the field is 0 < τ on an empty
                // span): leave with the last span's normal.
                let found = Found {
                    t: t0,
                    entering: false,
                    active: &s.last,
                    span: t1 - t0,
                };
                if t0 >= sw.t_min && !emit(found) {
                    return ControlFlow::Break(());
                }
            }
            sw.state = Some(false);
            return ControlFlow::Continue(());
        }
        let any = (sw.search == Search::Any).then_some(AnyBefore {
            t_max: sw.t_max,
            state: sw.state,
        });
        let uniform;
        let (states, roots): (&[bool], &[f64]) = match self.solve_span(
            &mut s.walk,
            &s.supports,
            ray,
            sw.dir_len,
            t0,
            t1,
            any,
            &mut sw.res,
        ) {
            Some(inside) => {
                uniform = [inside];
                (&uniform, &[])
            }
            None => (&sw.res.states, &sw.res.roots),
        };
        let mut at = t0;
        for (k, &inside) in states.iter().enumerate() {
            let changed = sw.state.is_some_and(|st| st != inside);
            if changed && at >= sw.t_min {
                if at > sw.t_max {
                    return ControlFlow::Break(());
                }
                let found = Found {
                    t: at,
                    entering: inside,
                    active: s.walk.components(),
                    span: t1 - t0,
                };
                if !emit(found) {
                    return ControlFlow::Break(());
                }
            }
            sw.state = Some(inside);
            if k < roots.len() {
                at = roots[k];
            }
        }
        if sw.state == Some(true) {
            s.last.clear();
            s.last.extend_from_slice(s.walk.components());
        }
        ControlFlow::Continue(())
    }
}

/// Adds `w Σ_k f_k q(s)^k` (`q(s) = q0 + q1 s + q2 s²`, at most four
/// `f_k`) to the coefficients `c` in `s`, and returns its degree. The powers
/// of `q` come by repeated products, and each coefficient of `c` takes the
/// terms in the order of `k`: every span's polynomial, hence its roots,
/// has one set of bits.
#[inline(always)]
fn add_kernel_poly<const M: usize>(c: &mut [f64; 7], q: [f64; 3], w: f64, f: &[f64; M]) -> usize {
    const { assert!(M >= 1 && M <= 4) };
    let mut pw = [0.0f64; 7];
    pw[0] = 1.0;
    for (k, &fk) in f.iter().enumerate() {
        if k > 0 {
            let mut next = [0.0f64; 7];
            for j in 0..=2 * (k - 1) {
                for (l, &ql) in q.iter().enumerate() {
                    next[j + l] += pw[j] * ql;
                }
            }
            pw = next;
        }
        let a = w * fk;
        for j in 0..=2 * k {
            c[j] += a * pw[j];
        }
    }
    2 * (M - 1)
}

/// A field value tagged with the part that decides it: `max` keeps its
/// largest operand's part, `min` and `difference` their smallest (after the
/// `2τ - P` reflection), a sum the part of its operand with the largest
/// weighted value (`best`, reset when a node's value enters its parent).
#[derive(Clone, Copy, Debug)]
struct Tagged {
    v: f64,
    best: f64,
    part: u32,
}

impl FieldVal for Tagged {
    fn zero() -> Self {
        Tagged {
            v: 0.0,
            best: f64::NEG_INFINITY,
            part: 0,
        }
    }
    fn scaled(self, w: f64) -> Self {
        Tagged {
            v: self.v * w,
            best: self.v * w,
            part: self.part,
        }
    }
    fn add(self, o: Self) -> Self {
        let (best, part) = if o.best > self.best {
            (o.best, o.part)
        } else {
            (self.best, self.part)
        };
        Tagged {
            v: self.v + o.v,
            best,
            part,
        }
    }
    fn max(self, o: Self) -> Self {
        let w = if o.v > self.v { o } else { self };
        Tagged { best: w.v, ..w }
    }
    fn min(self, o: Self) -> Self {
        let w = if o.v < self.v { o } else { self };
        Tagged { best: w.v, ..w }
    }
    fn reflect(self, c: f64) -> Self {
        Tagged {
            v: c - self.v,
            best: c - self.v,
            part: self.part,
        }
    }
}

impl Shape for Blob {
    fn kind(&self) -> &'static str {
        "blob"
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let mut first = None;
        self.sweep(ray, t_min, t_max, |c| {
            first = Some(c.hit);
            false
        });
        first
    }

    /// Any crossing in the segment ([`Search::Any`]), without its hit.
    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let mut found = false;
        self.search(ray, t_min, t_max, Search::Any, |_| {
            found = true;
            false
        });
        found
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        self.sweep(ray, t_min, t_max, |c| {
            out.push(c);
            true
        });
        Ok(())
    }

    /// Inside where `P(p) > τ`.
    fn contains(&self, p: DVec3) -> Option<bool> {
        Some(self.field(p).v > self.tree.tau)
    }

    fn part_count(&self) -> u32 {
        self.parts.len() as u32
    }

    fn part_material(&self, part: u32) -> Option<u32> {
        self.parts.get(part as usize).copied().flatten()
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>()
            + self.comps.len() * std::mem::size_of::<Component>()
            + self.tree.nodes.len() * std::mem::size_of::<crate::blob::tree::Node>()
            + self.bvh.memory_bytes()
            + self.cores.len() * 8
    }
}
