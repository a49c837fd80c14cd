//! Extreme but well-formed input: every case gets a located error or a
//! render in bounded time, never a stack overflow, a panic or a hang
//! (`docs/reliability.md`, "Limits and stack depth").

use std::path::Path;
use std::time::{Duration, Instant};

use rootray::accel::{self, Backend};
use rootray::render::aov::Aov;
use rootray::render::{render, RenderRequest};
use rootray::scene::format::load_str;
use rootray::scene::{Scene, SceneError};
use rootray::shapes::nesting::MAX_NESTING;

fn load(text: &str) -> Result<Scene, SceneError> {
    load_str(text, Path::new("test.kdl"))
}

#[track_caller]
fn fails(text: &str) -> SceneError {
    match load(text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

/// The 8-bit image of `scene` at `w` x `h`, one sample per pixel.
fn image(scene: &Scene, backend: Backend, w: u32, h: u32) -> Vec<u8> {
    let accel = accel::build(scene.world.clone(), backend).unwrap_or_else(|e| panic!("{e}"));
    let req = RenderRequest {
        width: w,
        height: h,
        spp: 1,
        aov: Aov::Color,
        threads: 1,
    };
    render(scene, accel.as_ref(), &req).unwrap().0.to_rgb8()
}

const CAMERA: &str = "camera { position 0 0 5; look-at 0 0 0 }\n";

fn with_equation(kind: &str, equation: &str) -> String {
    format!("{CAMERA}{kind} {{ equation \"{equation}\"; bounds -1 -1 -1 1 1 1 }}\n")
}

/// Column of the equation's first character on line 2.
fn equation_col(kind: &str) -> usize {
    format!("{kind} {{ equation \"").len() + 1
}

#[test]
fn equations_nested_past_the_limit_are_refused_where_they_pass_it() {
    let n = MAX_NESTING + 50;
    for kind in ["algebraic", "implicit"] {
        let cases = [
            format!("{}x{}+y", "(".repeat(n), ")".repeat(n)),
            format!("{}x+y", "-".repeat(n)),
            format!("{}x+y", "+-".repeat(n)),
        ];
        for eq in cases {
            let e = fails(&with_equation(kind, &eq));
            assert_eq!(e.key.as_deref(), Some("equation"), "{kind}: {e}");
            assert_eq!(e.line, 2, "{kind}: {e}");
            // The level past the limit opens at the 257th nesting character.
            let depth_char = eq
                .char_indices()
                .filter(|&(_, c)| c != 'x')
                .nth(MAX_NESTING);
            let at = depth_char.unwrap().0;
            assert_eq!(e.col, equation_col(kind) + at, "{kind}: {e}");
            assert!(e.message.contains("nested deeper than"), "{kind}: {e}");
        }
    }
    // Exponents and function arguments nest too.
    let pow = format!("x{}", "^x".repeat(n));
    assert!(fails(&with_equation("implicit", &pow))
        .message
        .contains("nested deeper"));
    let call = format!("{}x{}", "sin(".repeat(n), ")".repeat(n));
    assert!(fails(&with_equation("implicit", &call))
        .message
        .contains("nested deeper"));
}

#[test]
fn equations_nested_to_the_limit_load_and_render() {
    // Each parenthesis is one level and the sum inside another.
    let k = MAX_NESTING - 1;
    let sphere = "x*x+y*y+z*z-0.5";
    let signs = format!("{}({sphere})", "--".repeat((MAX_NESTING - 2) / 2));
    for kind in ["algebraic", "implicit"] {
        let paren = format!("{}{sphere}{}", "(".repeat(k), ")".repeat(k));
        for eq in [&paren, &signs] {
            let s = load(&with_equation(kind, eq)).unwrap_or_else(|e| panic!("{kind}: {e}"));
            let img = image(&s, Backend::Bvh, 8, 6);
            assert!(img.iter().any(|&v| v > 0), "{kind}: the sphere is not seen");
        }
    }
}

#[test]
fn long_flat_sums_and_products_are_loops_not_depth() {
    // A sum of 87,000 terms was an 87,000-deep tree whose emission and drop
    // overflowed the stack; a test thread has a 2 MiB stack.
    let terms = 87_000;
    let sum = vec!["x"; terms].join("+");
    let start = Instant::now();
    let s = load(&with_equation("implicit", &format!("{sum}-1"))).unwrap_or_else(|e| panic!("{e}"));
    drop(s);
    let product = vec!["x"; terms].join("*");
    load(&with_equation("implicit", &product)).unwrap_or_else(|e| panic!("{e}"));
    let quotient = vec!["(x+2)"; terms].join("/");
    load(&with_equation("implicit", &quotient)).unwrap_or_else(|e| panic!("{e}"));
    let elapsed = start.elapsed();
    assert!(elapsed < Duration::from_secs(2), "{elapsed:?}");
}

/// A `union` of `n` spheres about the origin: folded left to right, a
/// CSG tree `n - 1` deep along every ray that hits it.
fn flat_union(n: usize) -> String {
    let kids: Vec<String> = (0..n)
        .map(|i| format!("sphere {{ center {} 0 0; radius 0.5 }}", 1e-5 * i as f64))
        .collect();
    format!(
        "{CAMERA}point-light {{ position 3 3 5 }}\nunion {{\n{}\n}}\n",
        kids.join("\n")
    )
}

#[test]
fn csg_trees_at_the_depth_limit_render_and_deeper_ones_are_refused() {
    // 8,192 levels took about 3.3 MB of stack, more than a default
    // 2 MiB thread has: the render threads overflowed on both backends.
    let max = rootray::csg::MAX_DEPTH as usize;
    let s = load(&flat_union(max + 1)).unwrap_or_else(|e| panic!("{e}"));
    for &backend in Backend::available() {
        let img = image(&s, backend, 8, 6);
        assert!(img.iter().any(|&v| v > 0), "{backend:?}: nothing seen");
    }
    let e = fails(&flat_union(max + 2));
    assert_eq!(e.key.as_deref(), Some("union"), "{e}");
    assert_eq!(e.line, 4 + max + 1, "{e}");
    assert!(e.message.contains("nest deeper than"), "{e}");
}

#[test]
fn huge_bounds_reach_both_builders_finite_and_render_alike() {
    // obvhs indexed out of bounds on these (f32 surface areas overflowed),
    // and Embree dropped the huge primitive (the plane rendered black).
    let scenes = [
        "plane { point 0 -1 0; size 1e30 }\nsphere {}\n",
        "blob { kernel \"gaussian\"; b 1e-300; threshold 0.5\n point { center 0 0 0 }\n}\nsphere {}\n",
    ];
    for body in scenes {
        let text = format!(
            "camera {{ position 0 1 5; look-at 0 0 0 }}\npoint-light {{ position 3 3 5 }}\n{body}"
        );
        let s = load(&text).unwrap_or_else(|e| panic!("{e}"));
        let images: Vec<_> = Backend::available()
            .iter()
            .map(|&b| image(&s, b, 16, 12))
            .collect();
        assert!(
            images.iter().all(|i| *i == images[0]),
            "{body}: the backends differ"
        );
        // The bottom row sees the plane or the blob, not the background.
        let img = &images[0];
        assert!(img[img.len() - 48..].iter().all(|&v| v > 0), "{body}");
    }
    // Embree gets instance transforms in f32: 1e60 would be infinite.
    let e = fails(&format!(
        "{CAMERA}object \"o\" {{ sphere {{}} }}\ninstance \"o\" {{ scale 1e30; scale 1e30 }}\n"
    ));
    assert_eq!((e.line, e.key.as_deref()), (3, Some("instance")), "{e}");
    assert!(e.message.contains("more than 1e30"), "{e}");
    let e = fails(&format!(
        "{CAMERA}object \"o\" {{ sphere {{}} }}\ninstance \"o\" {{ scale 1e-20; scale 1e-20 }}\n"
    ));
    assert!(e.message.contains("inverse"), "{e}");
}

#[test]
fn algebraic_expansion_is_paid_before_it_is_spent() {
    // 100 KB of these took 22 s to expand (1 MB: minutes).
    let term = "+0*(x+y+z+1)^16";
    let eq = format!("x^2+y^2+z^2-1{}", term.repeat(100_000 / term.len()));
    let start = Instant::now();
    let e = fails(&with_equation("algebraic", &eq));
    let elapsed = start.elapsed();
    assert_eq!((e.line, e.key.as_deref()), (2, Some("equation")), "{e}");
    assert!(e.message.contains("term operations"), "{e}");
    assert!(elapsed < Duration::from_secs(2), "{elapsed:?}");
    // A dense degree-16 expansion is well inside the budget.
    load(&with_equation(
        "algebraic",
        "(x+y+z+1)^16 - (x+y+z)^8*(x-y+z+1)^8 - 1",
    ))
    .unwrap_or_else(|e| panic!("{e}"));
}

/// Renders `text` at `w` x `h` on both backends, each within `limit`.
#[track_caller]
fn renders_within(text: &str, w: u32, h: u32, limit: Duration) {
    let s = load(text).unwrap_or_else(|e| panic!("{e}"));
    for &backend in Backend::available() {
        let start = Instant::now();
        image(&s, backend, w, h);
        let elapsed = start.elapsed();
        assert!(elapsed < limit, "{backend:?}: {elapsed:?}");
    }
}

#[test]
fn blob_isolation_stops_at_its_budget() {
    // An 8x6 image of this leaf took more than 300 s: every bisection cell
    // of the band |y| < 0.08 straddles τ, to 2^40 cells a span.
    let leaf =
        "camera { position 0 3.2 6.5; look-at 0 0 0; fov 40 }\npoint-light { position -4 8 6 }\n\
        blob { kernel \"soft-object\"; radius 1; threshold 0.4\n\
        implicit { equation \"y-0.08*sin(1e30*x)\"; bounds -2.5 -2 -2.5 2.5 2 2.5 }\n}\n";
    renders_within(leaf, 8, 6, Duration::from_millis(500));
    // Shadow rays along a segment's axis: 16 s at 32x24.
    let segment =
        "camera { position 0 2 6; look-at 0 0 0 }\ndirectional-light { direction 1 0 0 }\n\
        blob { kernel \"soft-object\"; radius 1; threshold 0.4\n\
        segment { from -1 0 0; to 1 0 0; radius 0.7 }\n}\n";
    renders_within(segment, 32, 24, Duration::from_millis(500));
}

#[test]
fn division_by_a_constant_zero_is_refused_by_both_equation_languages() {
    // In `implicit` it loaded and spent the whole budget on every ray
    // (batman.kdl with `(y/0)`: 4.9 CPU-s for 8x6).
    for kind in ["algebraic", "implicit"] {
        for (eq, at) in [
            ("x^2+y^2/0-1", 7),
            ("x^2 + y/(2-2) - 1", 7),
            ("x^2+y/-0-1", 5),
        ] {
            let e = fails(&with_equation(kind, eq));
            assert_eq!(e.key.as_deref(), Some("equation"), "{kind} {eq}: {e}");
            assert_eq!(e.col, equation_col(kind) + at, "{kind} {eq}: {e}");
            assert!(e.message.contains("division by zero"), "{kind} {eq}: {e}");
        }
    }
    load(&with_equation("implicit", "x^2+y^2/(1-0.5)+z^2-1")).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn forty_thousand_top_level_spheres_load_in_linear_time() {
    let spheres: Vec<String> = (0..40_000)
        .map(|i| {
            format!(
                "sphere {{ center {} {} {}; radius 0.3 }}",
                i % 100,
                (i / 100) % 100,
                i / 10_000
            )
        })
        .collect();
    let text = format!("{CAMERA}{}\n", spheres.join("\n"));
    let start = Instant::now();
    let s = load(&text).unwrap_or_else(|e| panic!("{e}"));
    let elapsed = start.elapsed();
    assert_eq!(s.world.prototypes[0].geometries.len(), 40_000);
    assert!(elapsed < Duration::from_secs(2), "{elapsed:?}");
}
