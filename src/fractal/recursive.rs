//! A self-similar object expanded while a ray traverses it, never stored
//! leaf by leaf.
//!
//! A node is tested against its bounding volume before its children are
//! made; children whose bounds the ray meets are visited nearest first, and
//! one whose bound starts beyond the best hit so far is skipped. Instead of
//! carrying the ray into each child's frame (instancing by ray transform,
//! re-rounding the ray at every level), the traversal carries the child's
//! frame to the ray: a node is seven numbers (centre, size, and a rotation
//! for the sphereflake) composed from its parent's, and its shape is tested
//! where it lies. The ray is never re-rounded, a level costs one
//! matrix-vector product per child, and the hits are exactly those of the
//! same primitives placed one by one ([`RecursiveFractal::expand`]).
//!
//! Memory is the rule's child table, whatever the depth; the recursion
//! holds one small frame per level.
//!
//! # Level of detail
//! With a pixel angle `α` (radians per pixel of the scene's camera), a child
//! is not expanded when its bounding ball, radius `ρ`, would look smaller
//! than a pixel from the ray's origin: `ρ < α · t_entry · |d|`, where
//! `t_entry` is where the ray meets the ball. It is then drawn as one
//! primitive (its own sphere, cube or tetrahedron), which differs from the
//! subtree it stands for by at most `ρ`, so on screen by at most one pixel
//! footprint. For camera rays the origin is the eye and this is the pixel
//! footprint; a shadow or mirror ray, which starts at a surface, gets a cone
//! of the same angle from there (no ray differentials are tracked), so it
//! sees at least the detail a camera ray would at that distance. The rule
//! depends on the ray alone, so both backends cut the same nodes.
//! `full_depth` turns it off.

use smallvec::SmallVec;

use crate::math::{cost, Aabb, DMat3, DVec3, Ray};
use crate::shapes::cuboid::Cuboid;
use crate::shapes::sphere::Sphere;
use crate::shapes::tetrahedron::Tetrahedron;
use crate::shapes::{Shape, SurfaceHit};

use super::rule::{ChildFrame, Rule};

/// Relative widening of the bounding volumes: they only cull, so a bound
/// that rounding shrinks by an ulp must not drop a primitive on its edge.
const BOUND_PAD: f64 = 1e-9;

#[derive(Clone, Debug)]
pub struct RecursiveFractal {
    rule: Rule,
    depth: u32,
    center: DVec3,
    size: f64,
    children: Vec<ChildFrame>,
    /// Radians per pixel for the level of detail; `None`: full depth.
    pixel_angle: Option<f64>,
    /// Material per level (the last one for deeper levels); empty: the
    /// geometry's material.
    level_materials: Vec<Option<u32>>,
}

/// A node of the tree: its frame and level.
#[derive(Clone, Copy, Debug)]
pub struct Node {
    pub center: DVec3,
    pub size: f64,
    pub rotation: DMat3,
    pub level: u32,
}

/// A primitive a node draws.
#[derive(Clone, Debug, PartialEq)]
pub enum Primitive {
    Sphere(Sphere),
    Cube(Cuboid),
    Tetrahedron(Tetrahedron),
}

impl Primitive {
    #[inline]
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        match self {
            Primitive::Sphere(s) => Shape::intersect(s, ray, t_min, t_max),
            Primitive::Cube(c) => c.intersect(ray, t_min, t_max),
            Primitive::Tetrahedron(t) => t.intersect(ray, t_min, t_max),
        }
    }
}

impl RecursiveFractal {
    /// `depth <= rule.max_depth()` and `size > 0` (the scene loader checks
    /// them).
    pub fn new(rule: Rule, depth: u32, center: DVec3, size: f64) -> Self {
        Self {
            rule,
            depth,
            center,
            size,
            children: rule.children(),
            pixel_angle: None,
            level_materials: Vec::new(),
        }
    }

    /// Stops expanding below the footprint of pixels `angle` radians wide
    /// (module docs).
    pub fn with_pixel_angle(mut self, angle: f64) -> Self {
        self.pixel_angle = (angle > 0.0 && angle.is_finite()).then_some(angle);
        self
    }

    pub fn with_level_materials(mut self, m: Vec<Option<u32>>) -> Self {
        self.level_materials = m;
        self
    }

    pub fn rule(&self) -> Rule {
        self.rule
    }

    pub fn depth(&self) -> u32 {
        self.depth
    }

    fn root(&self) -> Node {
        Node {
            center: self.center,
            size: self.size,
            rotation: DMat3::IDENTITY,
            level: 0,
        }
    }

    #[inline]
    fn child(&self, n: &Node, c: &ChildFrame) -> Node {
        Node {
            center: n.center + n.size * (n.rotation * c.offset),
            size: n.size * self.rule.child_scale(),
            rotation: if self.rule.bounded_by_cube() {
                n.rotation
            } else {
                n.rotation * c.rotation
            },
            level: n.level + 1,
        }
    }

    /// The primitive a node draws when drawn.
    pub fn primitive(&self, n: &Node) -> Primitive {
        let s = DVec3::splat(n.size);
        match self.rule {
            Rule::Sphereflake => Primitive::Sphere(Sphere::new(n.center, n.size)),
            Rule::Menger => Primitive::Cube(Cuboid::new(n.center - s, n.center + s)),
            Rule::Sierpinski => Primitive::Tetrahedron(Tetrahedron::new(n.center, n.size)),
        }
    }

    /// Every primitive of the full-depth tree with its level, in traversal
    /// order (for tests and for counting; a render never builds this).
    pub fn expand(&self) -> Vec<(u32, Primitive)> {
        let mut out = Vec::new();
        let mut stack = vec![self.root()];
        while let Some(n) = stack.pop() {
            let leaf = n.level == self.depth;
            if leaf || self.rule.draws_inner_nodes() {
                out.push((n.level, self.primitive(&n)));
            }
            if !leaf {
                stack.extend(self.children.iter().rev().map(|c| self.child(&n, c)));
            }
        }
        out
    }

    /// Where `ray` enters the node's bounding volume within `[t_min,
    /// t_max]` (`t_min` if it starts inside), if it meets it there.
    #[inline]
    fn bound_entry(
        &self,
        ray: &Ray,
        inv_dir: DVec3,
        n: &Node,
        t_min: f64,
        t_max: f64,
    ) -> Option<f64> {
        let (t0, t1) = if self.rule.bounded_by_cube() {
            let h = n.size * (1.0 + BOUND_PAD) + BOUND_PAD * n.center.abs().max_element();
            let a = (n.center - h - ray.origin) * inv_dir;
            let b = (n.center + h - ray.origin) * inv_dir;
            (a.min(b).max_element(), a.max(b).min_element())
        } else {
            // Ball: the perpendicular distance formed directly (as
            // `shapes::sphere`), widened by the pad for its rounding.
            let oc = ray.origin - n.center;
            let a = ray.dir.length_squared();
            let mid = -oc.dot(ray.dir) / a;
            let perp = (oc + mid * ray.dir).length();
            let r = self.rule.bound_radius() * n.size * (1.0 + BOUND_PAD) + BOUND_PAD * oc.length();
            if perp > r {
                return None;
            }
            let half = ((r - perp) * (r + perp) / a).sqrt();
            (mid - half, mid + half)
        };
        let (t0, t1) = (t0.max(t_min), t1.min(t_max));
        // NaN (a zero direction component times an infinite reciprocal)
        // fails both comparisons: treated as a miss only when t0 > t1.
        (t0 <= t1).then_some(t0)
    }

    /// Whether a node is drawn as one primitive instead of expanded.
    #[inline]
    fn is_leaf(&self, n: &Node, ray: &Ray, t_entry: f64) -> bool {
        n.level == self.depth
            || self.pixel_angle.is_some_and(|a| {
                self.rule.bound_radius() * n.size < a * t_entry.max(0.0) * ray.dir.length()
            })
    }

    /// The nearest hit in `[t_min, t_max]`; with `any`, the first found.
    fn search(&self, ray: &Ray, t_min: f64, t_max: f64, any: bool) -> Option<SurfaceHit> {
        let inv_dir = ray.dir.recip();
        let root = self.root();
        let t_in = self.bound_entry(ray, inv_dir, &root, t_min, t_max)?;
        let mut best: Option<SurfaceHit> = None;
        let mut far = t_max;
        self.visit(ray, inv_dir, root, t_in, t_min, &mut far, &mut best, any);
        best
    }

    #[allow(clippy::too_many_arguments)]
    fn visit(
        &self,
        ray: &Ray,
        inv_dir: DVec3,
        n: Node,
        t_entry: f64,
        t_min: f64,
        far: &mut f64,
        best: &mut Option<SurfaceHit>,
        any: bool,
    ) -> bool {
        // A node is the unit of this search's work.
        cost::add(1);
        let leaf = self.is_leaf(&n, ray, t_entry);
        if leaf || self.rule.draws_inner_nodes() {
            if let Some(mut h) = self.primitive(&n).intersect(ray, t_min, *far) {
                // The first of equal-t hits (traversal order) is kept.
                if best.is_none_or(|b| h.t < b.t) {
                    h.part = n.level;
                    *far = h.t;
                    *best = Some(h);
                    if any {
                        return true;
                    }
                }
            }
        }
        if leaf {
            return false;
        }
        let mut order: SmallVec<[(f64, u8); 20]> = SmallVec::new();
        for (k, c) in self.children.iter().enumerate() {
            let child = self.child(&n, c);
            if let Some(t) = self.bound_entry(ray, inv_dir, &child, t_min, *far) {
                order.push((t, k as u8));
            }
        }
        // Nearest bound first (insertion sort: at most 20, mostly 1-4). The
        // order holds child indices and the frame is composed again below:
        // carrying the 112-byte frames through the sort measured 3-11 %
        // more instructions per pixel on the three fractal scenes.
        for i in 1..order.len() {
            let mut j = i;
            while j > 0 && order[j - 1].0 > order[j].0 {
                order.swap(j - 1, j);
                j -= 1;
            }
        }
        for (t, k) in order {
            if t > *far {
                break;
            }
            let child = self.child(&n, &self.children[k as usize]);
            if self.visit(ray, inv_dir, child, t, t_min, far, best, any) {
                return true;
            }
        }
        false
    }
}

impl Shape for RecursiveFractal {
    fn kind(&self) -> &'static str {
        self.rule.name()
    }

    fn bounds(&self) -> Aabb {
        let r = DVec3::splat(if self.rule.bounded_by_cube() {
            self.size
        } else {
            self.rule.bound_radius() * self.size
        });
        Aabb::new(self.center - r, self.center + r)
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        self.search(ray, t_min, t_max, false)
    }

    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.search(ray, t_min, t_max, true).is_some()
    }

    fn part_count(&self) -> u32 {
        self.depth + 1
    }

    fn part_material(&self, part: u32) -> Option<u32> {
        let m = &self.level_materials;
        m.get(part as usize).or(m.last()).copied().flatten()
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>()
            + self.children.capacity() * std::mem::size_of::<ChildFrame>()
            + self.level_materials.capacity() * std::mem::size_of::<Option<u32>>()
    }
}
