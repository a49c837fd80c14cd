//! Scene errors as a user sees them: the scene's line with a caret under
//! the column, a suggestion for a misspelt key (by edit distance against
//! the keys the node accepts) and the KDL v1 `true` -> `#true` hint.

use std::path::Path;

use rootray::scene::format::load_str;
use rootray::scene::SceneError;

fn fails(text: &str) -> SceneError {
    match load_str(text, Path::new("scene.kdl")) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn a_misspelt_key_is_suggested_and_underlined() {
    let text = "camera { fov 40 }\nsphere { center 0 1 0; raduis 1 }\n";
    let e = fails(text);
    assert!(e.message.ends_with("did you mean `radius`?"), "{e}");
    assert_eq!(
        e.with_snippet(text),
        format!(
            "{e}\n  |\n2 | sphere {{ center 0 1 0; raduis 1 }}\n  |                        ^^^^^^"
        )
    );
    // A property, a nested node and the top level.
    assert!(fails("sphere radus=1\n")
        .message
        .ends_with("did you mean `radius`?"));
    assert!(fails("torus { major 1; minr 0.2 }\n")
        .message
        .ends_with("did you mean `minor`?"));
    assert!(fails("sphre { radius 1 }\n")
        .message
        .ends_with("did you mean `sphere`?"));
    assert!(fails("point-light { positon 0 1 0 }\n")
        .message
        .ends_with("did you mean `position`?"));
}

#[test]
fn a_key_far_from_every_accepted_one_gets_no_suggestion() {
    let e = fails("sphere { colour 1 }\n");
    assert!(e.message.contains("unknown key `colour`"), "{e}");
    assert!(!e.message.contains("did you mean"), "{e}");
}

#[test]
fn kdl_v1_booleans_get_the_v2_keyword_hint_with_the_word_underlined() {
    let text = "point-light { position 0 5 0; falloff true }\n";
    let e = fails(text);
    assert!(
        e.message.contains("`#true`") && e.message.contains("KDL v2"),
        "{e}"
    );
    let snippet = e.with_snippet(text);
    let caret = snippet.lines().last().unwrap();
    assert_eq!(caret.find('^').unwrap() - 4, e.col - 1, "{snippet}");
    assert_eq!(caret.matches('^').count(), 4, "{snippet}");
}
