//! One vocabulary for the `normal` key of `algebraic` and `implicit`:
//! `gradient` and `central-difference` on both, the older spellings
//! (`autodiff`, `central`) accepted for them, anything else refused.

use std::path::Path;

use rootray::accel::{build, Backend};
use rootray::render::aov::Aov;
use rootray::render::{render, RenderRequest};
use rootray::scene::format::load_str;

const SCENE: &str = r#"
camera { position 0 0 4; look-at 0 0 0; fov 40 }
point-light { position 2 3 4 }
"#;

/// The normal AOV (raw f64 pixels) of a sphere written as `node` with
/// `normal "NAME"`.
fn normals(node: &str, name: &str) -> Vec<[u64; 3]> {
    let shape = match node {
        "algebraic" => format!(
            r#"algebraic {{ equation "x^2 + y^2 + z^2 - 1"; bounds -1.1 -1.1 -1.1 1.1 1.1 1.1; normal "{name}" }}"#
        ),
        _ => format!(
            r#"implicit {{ equation "x^2 + y^2 + z^2 - 1"; bounds -1.1 -1.1 -1.1 1.1 1.1 1.1; normal "{name}" }}"#
        ),
    };
    let text = format!("{SCENE}{shape}\n");
    let scene = load_str(&text, Path::new("normals.kdl")).unwrap_or_else(|e| panic!("{e}"));
    let accel = build(scene.world.clone(), Backend::Bvh).unwrap();
    let req = RenderRequest {
        width: 24,
        height: 24,
        spp: 1,
        aov: Aov::Normal,
        threads: 1,
    };
    let (film, _) = render(&scene, accel.as_ref(), &req).unwrap();
    film.pixels
        .iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
        .collect()
}

#[test]
fn both_nodes_take_both_names_and_the_old_ones_as_aliases() {
    for node in ["algebraic", "implicit"] {
        let gradient = normals(node, "gradient");
        let central = normals(node, "central-difference");
        assert_eq!(gradient, normals(node, "autodiff"), "{node}");
        assert_eq!(central, normals(node, "central"), "{node}");
        assert_ne!(
            gradient, central,
            "{node}: the two methods give other normals"
        );
    }
}

#[test]
fn an_unknown_normal_names_both_spellings() {
    let text = format!(
        "{SCENE}implicit {{ equation \"x^2 + y^2 + z^2 - 1\"; bounds -1 -1 -1 1 1 1; normal \"exact\" }}\n"
    );
    let e = load_str(&text, Path::new("n.kdl")).expect_err("refused");
    assert_eq!(e.key.as_deref(), Some("normal"));
    assert!(e.message.contains("gradient or central-difference"), "{e}");
}
