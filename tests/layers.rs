//! The library's modules stand on floors (listed in `src/lib.rs`), and a
//! module imports only from its own floor or below. This test reads every
//! `crate::` path in `src/` and fails on one that points up a floor, and on
//! any command-line crate named outside the command line (`src/main.rs`,
//! `src/cli/`).
//!
//! Test modules (`#[cfg(test)]` to the end of a file) may use the test
//! suites of a higher floor (`bench::suites`): they are not part of the
//! library's dependency graph.

use std::path::Path;

mod common;

/// Floor of each top-level module of the library.
const FLOORS: &[(&str, u32)] = &[
    ("math", 0),
    ("poly", 1),
    ("shapes", 2),
    ("implicit", 3),
    ("csg", 3),
    ("fractal", 3),
    ("terrain", 3),
    ("world", 3),
    ("blob", 4),
    ("accel", 4),
    ("scene", 5),
    ("generate", 5),
    ("render", 6),
    ("bench", 7),
];

/// Crates only the command line may use.
const CLI_CRATES: &[&str] = &[
    "clap",
    "clap_complete",
    "clap_mangen",
    "indicatif",
    "plotters",
];

fn floor(module: &str) -> Option<u32> {
    FLOORS.iter().find(|(m, _)| *m == module).map(|&(_, f)| f)
}

/// The code lines of a file: comments dropped, test modules cut off.
fn code_lines(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") {
            break;
        }
        if t.starts_with("//") {
            continue;
        }
        let code = match t.find("//") {
            Some(k) if !t[..k].contains('"') => &t[..k],
            _ => t,
        };
        out.push((i + 1, code.to_string()));
    }
    out
}

/// The top-level modules a line names through `crate::`, including those of
/// a grouped `crate::{a::x, b::{y, z}}`.
fn crate_modules(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(k) = rest.find("crate::") {
        // `rootray::crate::` cannot occur; skip identifiers ending in
        // `crate` such as `my_crate::`.
        let before = rest[..k].chars().next_back();
        rest = &rest[k + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            // Top-level items of the group: split on commas at depth 0.
            let mut depth = 0;
            let mut item = String::new();
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.push(item.trim().to_string());
                        item.clear();
                        continue;
                    }
                    _ => {}
                }
                item.push(c);
            }
            out.push(item.trim().to_string());
        } else {
            out.push(rest.to_string());
        }
    }
    out.into_iter()
        .map(|p| {
            p.chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect::<String>()
        })
        .filter(|m| !m.is_empty() && m != "self")
        .collect()
}

#[test]
fn no_module_imports_from_a_higher_floor() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = common::files_with_extension(&src, "rs");
    let mut uphill = Vec::new();
    let mut checked = 0;
    for file in &files {
        let rel = file.strip_prefix(&src).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let top = top.trim_end_matches(".rs");
        let text = std::fs::read_to_string(file).unwrap();
        let is_cli = top == "cli" || top == "main";
        for (line, code) in code_lines(&text) {
            if !is_cli {
                for krate in CLI_CRATES {
                    if code.contains(&format!("{krate}::")) {
                        uphill.push(format!(
                            "{}:{line}: `{krate}` belongs to the command line",
                            rel.display()
                        ));
                    }
                }
            }
            let Some(own) = floor(top) else { continue };
            for module in crate_modules(&code) {
                checked += 1;
                match floor(&module) {
                    Some(f) if f > own => uphill.push(format!(
                        "{}:{line}: `{top}` (floor {own}) imports `{module}` (floor {f})",
                        rel.display()
                    )),
                    Some(_) => {}
                    None => uphill.push(format!(
                        "{}:{line}: `crate::{module}` is not a module listed in FLOORS",
                        rel.display()
                    )),
                }
            }
        }
    }
    assert!(
        checked > 100,
        "only {checked} crate paths found: is the scan broken?"
    );
    assert!(uphill.is_empty(), "upward imports:\n{}", uphill.join("\n"));
}

#[test]
fn the_scan_sees_grouped_and_inline_paths() {
    assert_eq!(
        crate_modules("use crate::{math::Ray, world::{Hit, World}, self};"),
        ["math", "world"]
    );
    assert_eq!(
        crate_modules("let x = crate::math::float::gamma(3) + crate::poly::X;"),
        ["math", "poly"]
    );
    assert!(crate_modules("use my_crate::foo;").is_empty());
    let lines = code_lines(
        "// crate::render\nuse crate::math; // crate::scene\n#[cfg(test)]\nuse crate::render;\n",
    );
    assert_eq!(lines, [(2, "use crate::math; ".to_string())]);
}

/// Whether a comment reads like a log entry: a work session's number, a
/// commit hash or a date. Such history belongs in commit messages and
/// `docs/benchmarks.md`; comments say why.
fn reads_like_history(comment: &str) -> bool {
    let lower = comment.to_lowercase();
    let words: Vec<&str> = lower
        .split(|c: char| !c.is_alphanumeric() && c != '-')
        .filter(|w| !w.is_empty())
        .collect();
    let session = words
        .windows(2)
        .any(|w| w[0] == "session" && w[1].chars().all(|c| c.is_ascii_digit()))
        || words.iter().any(|w| {
            w.strip_prefix("session-")
                .is_some_and(|n| n.parse::<u32>().is_ok())
        });
    let hash = words.iter().any(|w| {
        (7..=40).contains(&w.len())
            && w.chars().all(|c| c.is_ascii_hexdigit())
            && w.chars().any(|c| c.is_ascii_digit())
            && w.chars().any(|c| c.is_ascii_alphabetic())
    });
    let date = words.iter().any(|w| {
        let parts: Vec<&str> = w.split('-').collect();
        parts.len() == 3
            && parts[0].len() == 4
            && parts[0].starts_with("20")
            && parts.iter().all(|p| p.parse::<u32>().is_ok())
    });
    session || hash || date
}

#[test]
fn no_comment_carries_history() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = common::files_with_extension(&src, "rs");
    let mut found = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        for (i, line) in text.lines().enumerate() {
            if let Some(k) = line.find("//") {
                if reads_like_history(&line[k..]) {
                    found.push(format!("{}:{}: {}", file.display(), i + 1, line.trim()));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "comments with history:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_history_scan_sees_sessions_hashes_and_dates() {
    assert!(reads_like_history("// measured in session 5"));
    assert!(reads_like_history("// since commit a592e86"));
    assert!(reads_like_history("// the sweep of 2026-12-16"));
    assert!(!reads_like_history(
        "// the seed 0x9e3779b9 and 4 sessions of users"
    ));
    assert!(!reads_like_history("// add the deadbeef constant"));
}
