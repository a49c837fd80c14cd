//! A 2D implicit curve `f(x, y) = 0` extruded along z into a solid of depth
//! `2h`: walls where the curve is, flat caps at `z = ±h` over the region the
//! curve encloses.
//!
//! A plotted equation such as the Batman equation is a *product* of pieces,
//! each defined (through `sqrt(|u|/u)` masks) only where it is a piece of the
//! curve; where one factor is 0 the others are NaN, so the product itself is
//! NaN almost everywhere a plotter draws a line (plotters evaluate in complex
//! arithmetic, where 0 · i = 0). So a top-level product is split into its
//! factors and the curve is the union of their zero sets, each where it is
//! defined. The sign of such an `f` says nothing about inside, so inside is
//! decided by parity: a point is inside when the vertical half-line above it
//! crosses the curve an odd number of times (crossings found with the same
//! root isolation as the rays).

use super::dual::Dual;
use super::interval::Interval;
use super::parse::{emit, factors, Expr};
use super::solve::{self, Root, RootKind, Want};
use super::surface::{slabs, Buffers, TapeRay};
use super::tape::{Tape, TapeBuilder};
use crate::math::float::gamma;
use crate::math::{Aabb, DVec2, DVec3, Ray};
use crate::shapes::{Crossing, NotSolid, Shape, SurfaceHit};

#[derive(Clone, Debug)]
struct Piece {
    tape: Tape,
    /// Where this factor may vanish (from an interval quadtree), z = ±h.
    bounds: Aabb,
}

#[derive(Clone, Debug)]
pub struct Extruded2d {
    pieces: Vec<Piece>,
    bounds: Aabb,
    half_depth: f64,
}

/// Quadtree depth for the per-piece boxes (2^7 = 128 cells a side).
const PIECE_DEPTH: u32 = 7;

impl Extruded2d {
    /// `expr` in x and y over the rectangle `[lo, hi]`; depth along z.
    pub fn new(expr: &Expr, lo: DVec2, hi: DVec2, depth: f64) -> Self {
        let h = 0.5 * depth;
        let pieces = factors(expr)
            .into_iter()
            .filter_map(|e| {
                let mut b = TapeBuilder::new();
                let out = emit(&mut b, &e);
                let tape = b.finish(out);
                let r = piece_rect(&tape, lo, hi)?;
                Some(Piece {
                    tape,
                    bounds: Aabb::new(r.0.extend(-h), r.1.extend(h)),
                })
            })
            .collect();
        Self {
            pieces,
            bounds: Aabb::new(lo.extend(-h), hi.extend(h)),
            half_depth: h,
        }
    }

    pub fn piece_count(&self) -> usize {
        self.pieces.len()
    }

    fn scale(&self) -> f64 {
        self.bounds
            .min
            .abs()
            .max(self.bounds.max.abs())
            .max_element()
    }

    /// Parity of the curve crossings on the half-line above `(x, y)`.
    pub fn inside_2d(&self, x: f64, y: f64) -> bool {
        if !(self.bounds.min.x..=self.bounds.max.x).contains(&x)
            || !(self.bounds.min.y..=self.bounds.max.y).contains(&y)
        {
            return false;
        }
        let up = Ray::new(DVec3::new(x, y, 0.0), DVec3::Y);
        let mut buf = Buffers::default();
        let mut count = 0usize;
        let mut roots = Vec::new();
        for p in &self.pieces {
            if x < p.bounds.min.x || x > p.bounds.max.x || y > p.bounds.max.y {
                continue;
            }
            let (a, b) = (p.bounds.min.y.max(y) - y, p.bounds.max.y - y);
            let mut g = TapeRay {
                tape: &p.tape,
                o: up.origin,
                d: up.dir,
                buf: &mut buf,
            };
            let dt = solve::min_width(x.abs() + y.abs(), 1.0, b.abs(), self.scale());
            roots.clear();
            solve::find_roots(&mut g, a, b, dt, Want::All, &mut roots);
            count += roots
                .iter()
                .filter(|r| matches!(r.kind, RootKind::Crossing { .. }))
                .count();
        }
        count % 2 == 1
    }

    fn wall_hit(&self, piece: &Piece, ray: &Ray, r: &Root) -> SurfaceHit {
        let p = ray.at(r.t);
        let v = |a: f64, i: usize| {
            let mut d = [0.0; 3];
            d[i] = 1.0;
            Dual::var(a, d)
        };
        let g = piece
            .tape
            .eval(v(p.x, 0), v(p.y, 1), v(p.z, 2), &mut Vec::new());
        let mut n = DVec3::new(g.d[0], g.d[1], 0.0);
        if !(n.is_finite() && n != DVec3::ZERO) {
            n = DVec3::new(-ray.dir.x, -ray.dir.y, 0.0);
        }
        // Orient outward: toward the side that is outside in 2D.
        let probe = p.truncate() + n.truncate().normalize_or_zero() * 1e-6 * self.scale();
        if self.inside_2d(probe.x, probe.y) {
            n = -n;
        }
        SurfaceHit {
            t: r.t,
            normal: n,
            shading_normal: n,
            error: ray.dir.abs().max_element() * r.width
                + gamma(8) * (p.abs().max_element() + self.scale()),
            part: 0,
        }
    }

    /// Boundary events in increasing t: (hit, entering).
    fn events(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        first_only: bool,
    ) -> Vec<(SurfaceHit, bool)> {
        let mut out: Vec<(SurfaceHit, bool)> = Vec::new();
        if slabs(&self.bounds, ray).is_none() {
            return out;
        }
        let mut buf = Buffers::default();
        let mut roots = Vec::new();
        let scale = self.scale();
        for piece in &self.pieces {
            let Some((a, _, b, _)) = slabs(&piece.bounds, ray) else {
                continue;
            };
            let (a, b) = (a.max(t_min), b.min(t_max));
            if !(a <= b) {
                continue;
            }
            // Stop at the nearest event found so far.
            let b = if first_only {
                out.first().map_or(b, |e| b.min(e.0.t))
            } else {
                b
            };
            let mut g = TapeRay {
                tape: &piece.tape,
                o: ray.origin,
                d: ray.dir,
                buf: &mut buf,
            };
            let dt = solve::min_width(
                ray.origin.abs().max_element(),
                ray.dir.abs().max_element(),
                a.abs().max(b.abs()),
                scale,
            );
            roots.clear();
            let want = if first_only { Want::First } else { Want::All };
            solve::find_roots(&mut g, a, b, dt, want, &mut roots);
            for r in &roots {
                if let RootKind::Crossing { .. } = r.kind {
                    let hit = self.wall_hit(piece, ray, r);
                    let entering = hit.normal.dot(ray.dir) < 0.0;
                    out.push((hit, entering));
                }
            }
            if first_only {
                out.sort_by(|x, y| x.0.t.total_cmp(&y.0.t));
                out.truncate(1);
            }
        }
        // Caps: where the ray crosses z = ±h inside the curve.
        if ray.dir.z != 0.0 {
            for (zc, nz) in [(-self.half_depth, -1.0), (self.half_depth, 1.0)] {
                let t = (zc - ray.origin.z) / ray.dir.z;
                // Not compared with the slab range: `(h - o) / d` and the
                // slab's `(h - o) * (1 / d)` round differently.
                if !(t >= t_min && t <= t_max) {
                    continue;
                }
                let p = ray.at(t);
                if self.inside_2d(p.x, p.y) {
                    let n = DVec3::new(0.0, 0.0, nz);
                    let hit = SurfaceHit::new(t, n, gamma(8) * (p.abs().max_element() + scale));
                    out.push((hit, n.dot(ray.dir) < 0.0));
                }
            }
        }
        out.sort_by(|x, y| x.0.t.total_cmp(&y.0.t));
        if first_only {
            out.truncate(1);
        }
        out
    }
}

/// The box of the cells of `[lo, hi]` where the piece may vanish (interval
/// quadtree); `None` if nowhere.
fn piece_rect(tape: &Tape, lo: DVec2, hi: DVec2) -> Option<(DVec2, DVec2)> {
    let mut buf: Vec<Interval> = Vec::new();
    let (mut bmin, mut bmax) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    let mut stack = vec![(lo, hi, 0u32)];
    while let Some((a, b, depth)) = stack.pop() {
        let v = tape.eval(
            Interval::new(a.x, b.x),
            Interval::new(a.y, b.y),
            Interval::point(0.0),
            &mut buf,
        );
        if v.is_empty() || !v.contains_zero() {
            continue;
        }
        if depth == PIECE_DEPTH {
            bmin = bmin.min(a);
            bmax = bmax.max(b);
            continue;
        }
        let m = 0.5 * (a + b);
        stack.push((a, m, depth + 1));
        stack.push((DVec2::new(m.x, a.y), DVec2::new(b.x, m.y), depth + 1));
        stack.push((DVec2::new(a.x, m.y), DVec2::new(m.x, b.y), depth + 1));
        stack.push((m, b, depth + 1));
    }
    (bmin.x <= bmax.x).then_some((bmin, bmax))
}

impl Shape for Extruded2d {
    fn kind(&self) -> &'static str {
        "implicit-2d"
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        self.events(ray, t_min, t_max, true).first().map(|e| e.0)
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        for (hit, entering) in self.events(ray, t_min, t_max, false) {
            out.push(Crossing { hit, entering });
        }
        Ok(())
    }

    fn contains(&self, p: DVec3) -> Option<bool> {
        Some(p.z.abs() <= self.half_depth && self.inside_2d(p.x, p.y))
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self)
            + self
                .pieces
                .iter()
                .map(|p| std::mem::size_of_val(p) + p.tape.memory_bytes())
                .sum::<usize>()
    }
}
