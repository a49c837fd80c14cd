//! Completions and manual pages generated from the command's definition,
//! and the help texts: every subcommand is in them, the roots help lists
//! its solvers and an example.
#![cfg(feature = "cli")]

use std::process::{Command, Output};

fn rootray(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rootray"))
        .args(args)
        .output()
        .expect("run rootray")
}

fn stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

const SUBCOMMANDS: &[&str] = &[
    "render", "info", "check", "roots", "diff", "bench", "generate", "man",
];

#[test]
fn completions_of_every_shell_name_the_subcommands() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let text = stdout(&rootray(&["completions", shell]));
        for sub in SUBCOMMANDS {
            assert!(text.contains(sub), "{shell}: no `{sub}`");
        }
        // Nested subcommands and options too.
        assert!(
            text.contains("accuracy") && text.contains("tolerance"),
            "{shell}"
        );
    }
    let o = rootray(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn the_man_page_lists_the_subcommands_and_one_page_each_is_written() {
    let page = stdout(&rootray(&["man"]));
    assert!(
        page.starts_with(".ie") || page.contains(".TH rootray"),
        "{page}"
    );
    assert!(page.contains(".SH SUBCOMMANDS"));
    for sub in SUBCOMMANDS {
        assert!(
            page.contains(&format!("rootray\\-{sub}(1)")),
            "no `{sub}` in:\n{page}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    stdout(&rootray(&["man", "-o", dir.path().to_str().unwrap()]));
    for name in [
        "rootray.1",
        "rootray-render.1",
        "rootray-bench-roots.1",
        "rootray-diff.1",
    ] {
        let text = std::fs::read_to_string(dir.path().join(name)).unwrap_or_default();
        assert!(text.contains(".SH"), "{name} missing or empty");
    }
    let render = std::fs::read_to_string(dir.path().join("rootray-render.1")).unwrap();
    assert!(render.contains("Image width in pixels"), "{render}");
}

#[test]
fn help_describes_render_arguments_and_roots_lists_its_values() {
    let render = stdout(&rootray(&["render", "--help"]));
    for text in [
        "The scene file",
        "Image width in pixels",
        "Image height in pixels",
        "--json",
    ] {
        assert!(render.contains(text), "`{text}` missing:\n{render}");
    }
    let roots = stdout(&rootray(&["roots", "--help"]));
    for text in [
        "laguerre",
        "yuksel",
        "first",
        "echo '-6 11 -6 1' | rootray roots",
    ] {
        assert!(roots.contains(text), "`{text}` missing:\n{roots}");
    }
}
