//! CSG on interval lists against a brute-force point-membership oracle, on
//! random trees (depth up to 12) of transformed spheres and boxes; the seed's
//! sphere/box figure at known pixels; coincident faces.

mod common;

use std::path::Path;
use std::sync::Arc;

use proptest::prelude::*;
use rootray::bench::suites::Rng;
use rootray::csg::{spans, Csg, CsgOp};
use rootray::math::{DVec3, Ray, Transform};
use rootray::shapes::cuboid::Cuboid;
use rootray::shapes::placed::Placed;
use rootray::shapes::sphere::Sphere;
use rootray::shapes::Shape;

fn leaf(g: &mut Rng) -> Arc<dyn Shape> {
    let s: Arc<dyn Shape> = if g.unit() < 0.5 {
        Arc::new(Sphere::new(g.in_cube(0.6), g.range(0.3, 0.9)))
    } else {
        let c = g.in_cube(0.6);
        let h = DVec3::new(g.range(0.2, 0.8), g.range(0.2, 0.8), g.range(0.2, 0.8));
        Arc::new(Cuboid::new(c - h, c + h))
    };
    if g.unit() < 0.4 {
        // Non-uniform scale and rotation: exercises the normal and t mapping.
        let xf = Transform::rotate(g.in_cube(1.0) + DVec3::X * 0.01, g.range(0.0, 180.0))
            .unwrap()
            .then(
                &Transform::scale(DVec3::new(
                    g.range(0.5, 1.5),
                    g.range(0.5, 1.5),
                    g.range(0.5, 1.5),
                ))
                .unwrap(),
            );
        Arc::new(Placed::new(s, xf, None))
    } else {
        s
    }
}

fn tree(g: &mut Rng, depth: u32) -> Arc<dyn Shape> {
    if depth == 0 {
        return leaf(g);
    }
    let op = [CsgOp::Union, CsgOp::Intersection, CsgOp::Difference][(g.unit() * 3.0) as usize % 3];
    // Unbalanced trees reach the full depth with few leaves.
    let (l, r) = if g.unit() < 0.5 {
        (tree(g, depth - 1), leaf(g))
    } else {
        (leaf(g), tree(g, depth - 1))
    };
    Arc::new(Csg::new(op, l, r))
}

fn random_ray(g: &mut Rng) -> Ray {
    let o = g.in_cube(1.0).normalize() * 4.0;
    let target = g.in_cube(0.7);
    Ray::new(o, target - o)
}

/// Compares span membership with `contains` at many points along the ray,
/// away from boundaries (where either answer is right).
fn check_against_oracle(csg: &Csg, ray: &Ray) -> Result<(), TestCaseError> {
    let spans = csg.spans(ray).list;
    for w in spans.windows(2) {
        prop_assert!(w[0].exit.t <= w[1].enter.t, "spans sorted and disjoint");
    }
    let mut boundaries: Vec<f64> = spans.iter().flat_map(|s| [s.enter.t, s.exit.t]).collect();
    boundaries.sort_by(f64::total_cmp);
    for i in 0..400 {
        let t = -1.0 + 3.0 * i as f64 / 400.0;
        if boundaries.iter().any(|b| (b - t).abs() < 1e-6) {
            continue;
        }
        let p = ray.at(t);
        let oracle = csg.contains(p).unwrap();
        let inside = spans::contains(&spans, t);
        // Near a leaf boundary that the result does not keep, membership is
        // still well defined, so no skip is needed there.
        prop_assert_eq!(inside, oracle, "t = {}", t);
    }
    Ok(())
}

fn csg_tree(g: &mut Rng, depth: u32) -> Csg {
    let op = [CsgOp::Union, CsgOp::Intersection, CsgOp::Difference][(g.unit() * 3.0) as usize % 3];
    Csg::new(op, tree(g, depth - 1), leaf(g))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn interval_lists_match_point_membership(seed in any::<u64>(), depth in 1u32..=12) {
        let mut g = Rng::new(seed);
        let csg = csg_tree(&mut g, depth);
        for _ in 0..8 {
            let ray = random_ray(&mut g);
            check_against_oracle(&csg, &ray)?;
        }
    }

    #[test]
    fn nearest_hit_is_the_first_surviving_boundary(seed in any::<u64>(), depth in 1u32..=12) {
        let mut g = Rng::new(seed);
        let csg = csg_tree(&mut g, depth);
        for _ in 0..8 {
            let ray = random_ray(&mut g);
            let spans = csg.spans(&ray).list;
            let hit = csg.intersect(&ray, 0.0, f64::INFINITY);
            // Rays start outside every box, so the first span's entry is the hit.
            match (spans.first(), hit) {
                (None, None) => {}
                (Some(s), Some(h)) => {
                    prop_assert_eq!(s.enter.t, h.t);
                    // Nothing is inside before the hit (sampled oracle).
                    for i in 0..200 {
                        let t = h.t * i as f64 / 200.0;
                        if h.t - t > 1e-6 {
                            prop_assert!(!csg.contains(ray.at(t)).unwrap(), "inside at t = {} < hit {}", t, h.t);
                        }
                    }
                    // The normal faces the ray at an entry.
                    prop_assert!(h.normal.dot(ray.dir) <= 0.0);
                    prop_assert!(csg.occluded(&ray, 0.0, h.t * 1.0000001));
                    prop_assert!(!csg.occluded(&ray, 0.0, h.t * 0.999999));
                }
                (s, h) => prop_assert!(false, "spans {:?} but hit {:?}", s, h),
            }
        }
    }

    /// Any-hit on segments that start or end outside the result (a shadow
    /// ray's do: it leaves a surface toward a light) and otherwise anywhere
    /// (inside operands, inside the result) agrees with the span lists:
    /// occluded exactly when a surface boundary of the result lies in the
    /// segment.
    #[test]
    fn any_hit_agrees_with_the_spans(seed in any::<u64>(), depth in 1u32..=12) {
        let mut g = Rng::new(seed);
        let csg = csg_tree(&mut g, depth);
        for _ in 0..8 {
            let ray = random_ray(&mut g);
            let spans = csg.spans(&ray).list;
            let mut ts: Vec<f64> = spans.iter().flat_map(|s| [s.enter.t, s.exit.t]).collect();
            ts.push(20.0 * g.unit());
            for _ in 0..6 {
                // Segment ends next to boundaries and at random.
                let mut pick = || {
                    let t = ts[(g.unit() * ts.len() as f64) as usize % ts.len()];
                    t + (g.unit() - 0.5) * 0.5
                };
                let (a, b) = (pick(), pick());
                let (a, b) = (a.min(b).max(0.0), a.max(b).max(0.0));
                if csg.contains(ray.at(a)).unwrap() && csg.contains(ray.at(b)).unwrap() {
                    continue;
                }
                let expected = spans
                    .iter()
                    .flat_map(|s| [s.enter, s.exit])
                    .any(|x| x.is_surface() && x.t >= a && x.t <= b);
                prop_assert_eq!(csg.occluded(&ray, a, b), expected, "[{}, {}] on {:?}", a, b, spans);
            }
        }
    }
}

fn unit_box() -> Arc<dyn Shape> {
    Arc::new(Cuboid::new(DVec3::splat(-1.0), DVec3::splat(1.0)))
}

#[test]
fn seed_figure_sphere_and_box() {
    let ball: Arc<dyn Shape> = Arc::new(Sphere::new(DVec3::ZERO, 1.25));
    let down = Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, -1.0));
    let corner = Ray::new(DVec3::new(0.95, 0.95, 5.0), DVec3::new(0.0, 0.0, -1.0));
    let union = Csg::new(CsgOp::Union, unit_box(), ball.clone());
    let inter = Csg::new(CsgOp::Intersection, unit_box(), ball.clone());
    let diff = Csg::new(CsgOp::Difference, unit_box(), ball.clone());
    // Through the middle: the sphere bulges out of the box face.
    assert!((union.intersect(&down, 0.0, f64::INFINITY).unwrap().t - 3.75).abs() < 1e-12);
    assert!((inter.intersect(&down, 0.0, f64::INFINITY).unwrap().t - 4.0).abs() < 1e-12);
    assert!(
        diff.intersect(&down, 0.0, f64::INFINITY).is_none(),
        "the ball removes the middle"
    );
    // At a corner the sphere is absent: box only.
    assert!((union.intersect(&corner, 0.0, f64::INFINITY).unwrap().t - 4.0).abs() < 1e-12);
    assert!(inter.intersect(&corner, 0.0, f64::INFINITY).is_none());
    let h = diff.intersect(&corner, 0.0, f64::INFINITY).unwrap();
    assert!((h.t - 4.0).abs() < 1e-12);
    // Non-contiguous: a ray along the x axis through box minus a thinner
    // slab sphere pair gives two spans.
    let two = Csg::new(
        CsgOp::Difference,
        unit_box(),
        Arc::new(Cuboid::new(
            DVec3::new(-0.2, -2.0, -2.0),
            DVec3::new(0.2, 2.0, 2.0),
        )),
    );
    let along = Ray::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X);
    let spans = two.spans(&along);
    let s = &spans.list;
    assert_eq!(s.len(), 2);
    assert!((s[0].exit.t - 4.8).abs() < 1e-12 && (s[1].enter.t - 5.2).abs() < 1e-12);
    // The exit face of the first span bounds the subtracted slab: its
    // outward normal points along +x, out of the result.
    let exit = spans.outward_hit(&s[0].exit).unwrap();
    assert!(exit.normal.x > 0.0, "{:?}", exit.normal);
}

#[test]
fn coincident_faces_leave_no_sliver() {
    // B shares A's faces at y = ±1 and z = ±1 and covers x in [0, 2].
    let b: Arc<dyn Shape> = Arc::new(Cuboid::new(
        DVec3::new(0.0, -1.0, -1.0),
        DVec3::new(2.0, 1.0, 1.0),
    ));
    let diff = Csg::new(CsgOp::Difference, unit_box(), b.clone());
    let inter = Csg::new(CsgOp::Intersection, unit_box(), b.clone());
    let union = Csg::new(CsgOp::Union, unit_box(), b);
    // Down through the shared region x = 0.5: A - B is empty there.
    let ray = Ray::new(DVec3::new(0.5, 0.3, 5.0), DVec3::new(0.0, 0.0, -1.0));
    assert!(diff.intersect(&ray, 0.0, f64::INFINITY).is_none());
    assert!(diff.spans(&ray).list.is_empty());
    assert!((inter.intersect(&ray, 0.0, f64::INFINITY).unwrap().t - 4.0).abs() < 1e-12);
    // Union across the shared face x = 0 of A ∪ B... along x: one span,
    // the inner coincident boundaries merge.
    let along = Ray::new(DVec3::new(-5.0, 0.2, 0.2), DVec3::X);
    let s = union.spans(&along).list;
    assert_eq!(s.len(), 1, "{s:?}");
    assert!((s[0].enter.t - 4.0).abs() < 1e-12 && (s[0].exit.t - 7.0).abs() < 1e-12);
}

#[test]
fn leaf_materials_follow_the_contributing_leaf() {
    let a = Arc::new(Placed::new(unit_box(), Transform::IDENTITY, Some(3)));
    let b = Arc::new(Placed::new(
        Arc::new(Sphere::new(DVec3::ZERO, 1.25)),
        Transform::IDENTITY,
        Some(5),
    ));
    let diff = Csg::new(CsgOp::Difference, a, b);
    let corner = Ray::new(DVec3::new(0.95, 0.95, 5.0), DVec3::new(0.0, 0.0, -1.0));
    let h = diff.intersect(&corner, 0.0, f64::INFINITY).unwrap();
    assert_eq!(diff.part_material(h.part), Some(3), "box face");
    // An oblique ray enters through the bite and meets the sphere's inner
    // wall inside the box.
    let bite = Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.7, 0.7, -6.0));
    let h = diff.intersect(&bite, 0.0, f64::INFINITY).unwrap();
    assert_eq!(diff.part_material(h.part), Some(5), "sphere wall");
    assert!(
        h.normal.dot(bite.dir) < 0.0,
        "flipped normal of the subtracted sphere faces the ray"
    );
}

#[test]
fn random_trees_are_not_trivially_empty() {
    // Guards the property tests above: their rays do meet the solids.
    let (mut rays, mut nonempty, mut multi) = (0, 0, 0);
    for seed in 0..200u64 {
        let mut g = Rng::new(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let csg = csg_tree(&mut g, 1 + (seed % 12) as u32);
        for _ in 0..8 {
            let n = csg.spans(&random_ray(&mut g)).list.len();
            rays += 1;
            nonempty += (n > 0) as u32;
            multi += (n > 1) as u32;
        }
    }
    assert!(
        nonempty * 4 > rays,
        "{nonempty} of {rays} rays meet their tree"
    );
    assert!(
        multi * 50 > rays,
        "{multi} of {rays} rays see non-contiguous spans"
    );
}

#[test]
fn closed_meshes_are_solids_and_match_the_oracle() {
    use rootray::shapes::mesh_solid::MeshSolid;
    let ico: Arc<dyn Shape> = Arc::new(MeshSolid::new(Arc::new(common::icosahedron())).unwrap());
    let csg = Csg::new(
        CsgOp::Difference,
        ico,
        Arc::new(Sphere::new(DVec3::new(0.0, 0.0, 0.9), 0.5)),
    );
    let mut g = Rng::new(7);
    let mut nonempty = 0;
    for _ in 0..300 {
        let ray = random_ray(&mut g);
        check_against_oracle(&csg, &ray).unwrap();
        nonempty += (!csg.spans(&ray).list.is_empty()) as u32;
    }
    assert!(nonempty > 100, "{nonempty}");
}

#[test]
fn open_or_misoriented_meshes_are_refused_in_csg() {
    use rootray::shapes::mesh_solid::{MeshSolid, SolidMeshError};
    let mut open = common::icosahedron();
    open.indices.pop();
    assert!(matches!(
        MeshSolid::new(Arc::new(open)),
        Err(SolidMeshError::Open { .. })
    ));
    let mut flipped = common::icosahedron();
    flipped.indices[0].swap(1, 2);
    assert!(matches!(
        MeshSolid::new(Arc::new(flipped)),
        Err(SolidMeshError::Orientation { .. })
    ));
    // In a scene: the error names the file, line and column of the mesh node.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let text = "difference {\n    sphere\n    mesh \"meshes/triangle.obj\"\n}\n";
    let err = rootray::scene::format::load_str(text, &dir.join("inline.kdl")).unwrap_err();
    assert_eq!((err.line, err.col), (3, 5), "{err}");
    assert!(err.to_string().contains("not closed"), "{err}");
    // A closed mesh file works.
    let ok = "difference {\n    mesh \"meshes/icosphere.obj\"\n    sphere { center 0 0 1; radius 0.5 }\n}\n";
    rootray::scene::format::load_str(ok, &dir.join("inline.kdl")).unwrap();
}

/// An operand that is a union of separate pieces must not shadow the gap
/// between them: sphere ∩ (slab ∪ slab far outside the sphere) seen from
/// just above the lower slab's top face, looking up. The exit of the lower
/// slab lies just behind the shadow ray's origin, at a negative t, which the
/// whole-line box range of the slab once cut away, leaving the slab's span
/// open to the far end.
#[test]
fn no_phantom_shadow_from_a_union_operand() {
    let slabs: Arc<dyn Shape> = Arc::new(Csg::new(
        CsgOp::Union,
        Arc::new(Cuboid::new(
            DVec3::new(-2.0, -0.4, -2.0),
            DVec3::new(2.0, 0.2, 2.0),
        )),
        Arc::new(Cuboid::new(
            DVec3::new(-2.0, 5.5, -2.0),
            DVec3::new(2.0, 5.9, 2.0),
        )),
    ));
    let cap = Csg::new(
        CsgOp::Intersection,
        Arc::new(Sphere::new(DVec3::ZERO, 1.2)),
        slabs,
    );
    let mut rng = Rng::new(3);
    for _ in 0..2000 {
        let (x, z) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        for lift in [1e-12, 1e-9, 1e-6, 1e-3] {
            let up = Ray::new(DVec3::new(x, 0.2 + lift, z), DVec3::new(0.01, 1.0, -0.02));
            assert!(
                !cap.occluded(&up, 0.0, 20.0),
                "shadow ray from ({x}, 0.2 + {lift}, {z}) is occluded"
            );
            assert!(cap.intersect(&up, 0.0, 20.0).is_none());
        }
    }
}

/// Shadow rays through random trees (unions answered operand by operand)
/// agree with the closest-hit search for segments that start outside the
/// solid, ending anywhere along the ray.
#[test]
fn occlusion_agrees_with_the_closest_hit() {
    let mut disagree = 0;
    let mut g = Rng::new(77);
    for seed in 0..300u64 {
        let csg = csg_tree(&mut g, 1 + (seed % 10) as u32);
        for _ in 0..8 {
            let ray = random_ray(&mut g);
            if csg.contains(ray.origin) == Some(true) {
                continue;
            }
            for t_max in [0.5, 2.0, 3.5, 5.0, f64::INFINITY] {
                let any = csg.occluded(&ray, 0.0, t_max);
                let first = csg.intersect(&ray, 0.0, t_max).is_some();
                disagree += (any != first) as u32;
            }
        }
    }
    assert_eq!(disagree, 0);
}

/// A ray through an edge of a box meets it in a span of no width. That
/// span bounds no volume: subtracted, it removes nothing from the solid
/// behind it (its spans lie apart from the solid's and are skipped), and in
/// a union it leaves the other operand as it is (their spans are combined).
#[test]
fn a_box_touched_at_an_edge_takes_no_part() {
    let sphere: Arc<dyn Shape> = Arc::new(Sphere::new(DVec3::ZERO, 1.0));
    // The ray passes the box's edge x = -3, y = -4 at t = 2, before the
    // sphere.
    let edge: Arc<dyn Shape> = Arc::new(Cuboid::new(
        DVec3::new(-4.0, -4.0, -1.0),
        DVec3::new(-3.0, -3.0, 1.0),
    ));
    let ray = Ray::new(DVec3::new(-5.0, -6.0, 0.0), DVec3::new(1.0, 1.0, 0.0));
    let want = sphere
        .intersect(&ray, 0.0, f64::INFINITY)
        .expect("the ray meets the sphere");
    let touched = edge
        .intersect(&ray, 0.0, f64::INFINITY)
        .expect("the ray meets the edge");
    assert_eq!(touched.t, 2.0);
    let difference = Csg::new(CsgOp::Difference, sphere.clone(), edge.clone());
    let union = Csg::new(CsgOp::Union, edge, sphere);
    for csg in [&difference, &union] {
        let hit = csg.intersect(&ray, 0.0, f64::INFINITY);
        assert_eq!(hit.map(|h| h.t), Some(want.t), "{:?}", csg.spans(&ray).list);
    }
}
