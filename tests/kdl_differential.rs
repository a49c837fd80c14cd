//! Our KDL reader (`rootray::scene::kdl`) against the `kdl` crate, the
//! reference implementation of KDL v2: on every input both must accept or
//! both refuse, and on accepted input they must read the same tree (node
//! names, entries with their keys and values, children) with the same spans
//! (where each node starts, where each entry starts and ends).
//!
//! The inputs: every shipped scene and the generated race scenes, a corpus
//! of tricky snippets (every string form, escapes, comments in odd places,
//! slashdash, numbers of every radix, keywords, type annotations, every
//! whitespace and newline), and a few thousand deterministic mutants of the
//! shipped scenes. Where the `kdl` crate departs from the KDL v2 grammar we
//! follow the grammar; those inputs are listed in [`KDL_CRATE_DEPARTS`] with
//! what the grammar says.

use std::path::PathBuf;

use rootray::scene::kdl as ours;

mod common;

/// A value, comparable across the two parsers (NaN equal to NaN).
#[derive(Debug, PartialEq)]
enum Val {
    Str(String),
    Int(i128),
    Float(u64),
    Bool(bool),
    Null,
}

fn float(v: f64) -> Val {
    Val::Float(if v.is_nan() {
        f64::NAN.to_bits()
    } else {
        v.to_bits()
    })
}

#[derive(Debug, PartialEq)]
struct Leaf {
    key: Option<String>,
    value: Val,
    start: usize,
    end: usize,
}

#[derive(Debug, PartialEq)]
struct Tree {
    name: String,
    start: usize,
    entries: Vec<Leaf>,
    children: Option<Vec<Tree>>,
}

/// The tree the `kdl` crate reads, or `None` if it refuses the input.
fn reference(text: &str) -> Option<Vec<Tree>> {
    let doc = kdl::KdlDocument::parse_v2(text).ok()?;
    Some(doc.nodes().iter().map(|n| tree(&as_ours(n))).collect())
}

/// The tree our reader reads, or `None` if it refuses the input.
fn ours(text: &str) -> Option<Vec<Tree>> {
    let doc = ours::parse(text, usize::MAX).ok()?;
    Some(doc.nodes.iter().map(tree).collect())
}

fn span_of(offset: usize, len: usize) -> ours::Span {
    ours::Span {
        start: offset,
        end: offset + len,
    }
}

/// A node of the `kdl` crate as a node of ours.
fn as_ours(n: &kdl::KdlNode) -> ours::Node<'static> {
    let value = |v: &kdl::KdlValue| match v {
        kdl::KdlValue::String(s) => ours::Value::String(s.clone().into()),
        kdl::KdlValue::Integer(i) => ours::Value::Integer(*i),
        kdl::KdlValue::Float(f) => ours::Value::Float(*f),
        kdl::KdlValue::Bool(b) => ours::Value::Bool(*b),
        kdl::KdlValue::Null => ours::Value::Null,
    };
    ours::Node {
        name: n.name().value().to_string().into(),
        span: span_of(n.span().offset(), n.span().len()),
        entries: n
            .entries()
            .iter()
            .map(|e| ours::Entry {
                name: e.name().map(|k| k.value().to_string().into()),
                value: value(e.value()),
                span: span_of(e.span().offset(), e.span().len()),
                scope: 0,
            })
            .collect(),
        children: n
            .children()
            .map(|d| d.nodes().iter().map(as_ours).collect()),
    }
}

/// What the comparison looks at: names, entries (key, value, start, end),
/// children, and where each node starts.
fn tree(n: &ours::Node) -> Tree {
    let value = |v: &ours::Value| match v {
        ours::Value::String(s) => Val::Str(s.to_string()),
        ours::Value::Integer(i) => Val::Int(*i),
        ours::Value::Float(f) => float(*f),
        ours::Value::Bool(b) => Val::Bool(*b),
        ours::Value::Null => Val::Null,
    };
    Tree {
        name: n.name().to_string(),
        start: n.span.start,
        entries: n
            .entries
            .iter()
            .map(|e| Leaf {
                key: e.name().map(str::to_string),
                value: value(&e.value),
                start: e.span.start,
                end: e.span.end,
            })
            .collect(),
        children: n.children.as_ref().map(|c| c.iter().map(tree).collect()),
    }
}

/// Where the two parsers differ on `text`, if they do.
fn disagreement(text: &str) -> Option<String> {
    let (theirs, mine) = (reference(text), ours(text));
    if theirs == mine {
        return None;
    }
    let verdict = |t: &Option<Vec<Tree>>| if t.is_some() { "accepts" } else { "refuses" };
    let why = match ours::parse(text, usize::MAX) {
        Err(e) => format!("ours: {e}"),
        Ok(_) => match kdl::KdlDocument::parse_v2(text) {
            Err(e) => format!("kdl: {:?}", e.diagnostics.first().map(|d| &d.message)),
            Ok(_) => format!("kdl {theirs:?}\nours {mine:?}"),
        },
    };
    Some(format!(
        "{text:?}: kdl {}, ours {}; {why}",
        verdict(&theirs),
        verdict(&mine)
    ))
}

/// Fails on every input the parsers disagree on, unless `excused` (a
/// known departure); returns how many inputs there were and how many were
/// excused.
fn assert_agree_unless(
    inputs: impl IntoIterator<Item = String>,
    excused: impl Fn(&str) -> bool,
) -> (usize, usize) {
    let (mut count, mut excuses) = (0, 0);
    let mut failures = Vec::new();
    for text in inputs {
        count += 1;
        match disagreement(&text) {
            None => {}
            Some(_) if excused(&text) => excuses += 1,
            Some(d) => failures.push(d),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {count} inputs disagree:\n{}",
        failures.len(),
        failures[..failures.len().min(30)].join("\n")
    );
    (count, excuses)
}

fn assert_agree(inputs: impl IntoIterator<Item = String>) {
    assert_agree_unless(inputs, |_| false);
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `scenes/**/*.kdl` and `benches/povray/scenes/*.kdl`, by path.
fn shipped_scenes() -> Vec<(PathBuf, String)> {
    let mut paths = common::files_with_extension(&root().join("scenes"), "kdl");
    paths.extend(common::files_with_extension(
        &root().join("benches/povray/scenes"),
        "kdl",
    ));
    assert!(paths.len() > 30, "scenes not found");
    paths
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

#[test]
fn shipped_scenes_agree() {
    assert_agree(shipped_scenes().into_iter().map(|(_, text)| text));
}

/// The race scenes `benches/povray/generate.py` writes (too large to ship).
#[test]
fn generated_scenes_agree() {
    let dir = tempfile::tempdir().unwrap();
    let status = std::process::Command::new("python3")
        .arg(root().join("benches/povray/generate.py"))
        .arg(dir.path())
        .status()
        .expect("python3 runs benches/povray/generate.py");
    assert!(status.success());
    let paths = common::files_with_extension(dir.path(), "kdl");
    assert!(paths.len() >= 4, "{paths:?}");
    assert_agree(paths.iter().map(|p| std::fs::read_to_string(p).unwrap()));
}

/// Snippets both parsers must read alike, accepted or refused.
const CORPUS: &[&str] = &[
    // documents, nodes and terminators
    "",
    "\n",
    "a",
    "a;",
    "a\n",
    "a;b",
    "a; b;",
    "a;;",
    ";",
    "a\n\n\nb",
    "a {}",
    "a{}",
    "a { }",
    "a {b}",
    "a { b; c }",
    "a { b; c; }",
    "a { b }\n",
    "a {\n  b\n  c\n}",
    "a {} b",
    "a {}; b",
    "a {}\nb",
    "a{b{c{d}}}",
    "}",
    "{",
    "{}",
    "a {",
    "a }",
    "a { b } }",
    "a { b { c }",
    "a {\n",
    // names
    "\"a b\" 1",
    "\"\" 1",
    "#\"a\"# 1",
    "(t)a",
    "( t )a",
    "(t) a",
    "(t)(u)a",
    "()a",
    "(\"t\")a",
    "(#\"t\"#)a",
    "(1)a",
    "a(t)",
    "1 a",
    "#true a",
    "a.b-c_d",
    // entries and properties
    "a 1 2 3",
    "a b=1",
    "a b = 1",
    "a b =1",
    "a b= 1",
    "a \"b\"=1",
    "a #\"b\"#=1",
    "a (t)b=1",
    "a b=(t)1",
    "a b=(t) 1",
    "a b=",
    "a =1",
    "a b==1",
    "a 1=2",
    "a b=c=d",
    "a b=1 b=2",
    "a\"b\"",
    "a \"b\"\"c\"",
    "a 1\"b\"",
    "a b\n=1",
    "a b \\\n =1",
    "a 1/*c*/2",
    "a 1/*c*/ 2",
    "a/*c*/1",
    "a{ }",
    "a 1{}",
    "a \"x\"{}",
    "a b=1{}",
    "a #true{}",
    "a 1;b 2",
    "a b=\"\"",
    // line continuations
    "a \\\n 1",
    "a \\ // c\n 1",
    "a \\",
    "a \\ x",
    "a \\\n\n1",
    "a \\ /* c */\n 1",
    "\\\na",
    "a 1 \\\r\n 2",
    "a \\\\\n 1",
    "a 1\\\n2",
    // comments
    "// c",
    "// c\n",
    "/* c */ a",
    "a /* c */ 1",
    "/* /* nested */ */ a",
    "/* unclosed",
    "/* /* */ a",
    "a // c\nb",
    "a 1 // c",
    "a 1// c",
    "/**/a",
    "/*/ a */ b",
    "a /* multi\nline */ 1",
    "a /*c*/{}",
    "*/ a",
    "a /*/",
    "a { b // c }",
    "a { b // c\n}",
    "a /* c */",
    "a; /* c */ b",
    "/* a */ /* b */",
    "a / 1",
    // slashdash
    "/-a",
    "/- a",
    "/-\na",
    "/- // c\n a",
    "/-a\nb",
    "a /-1 2",
    "a /- 1 2",
    "a /-b=1 c=2",
    "a /-(t)1",
    "a /- {}",
    "a /-{} {}",
    "a {} /-{}",
    "a /-{} 1",
    "a /-{} /-{}",
    "a {} {}",
    "a {} /-{} /-{}",
    "/-a {b}",
    "a { b /-{ c } }",
    "a /-",
    "/-",
    "/-/-a",
    "a /-/-1",
    "a b=/-1",
    "a /-b = 1",
    "/-(t)a",
    "/- kdl-version 2\na",
    "a { /-b }",
    "/-a /-1 {}",
    "a /-\n1",
    "a /- /* c */ 1",
    "a { /-b {} }",
    "/-a { b { c } }\nd",
    "a /-{ b { c } } {d}",
    "a { b; /-c }",
    "a /-\"x\" 1",
    "a /-b={} 1",
    // quoted strings and escapes
    "a \"b\\nc\"",
    "a \"\\n\\r\\t\\\\\\\"\\b\\f\\s\"",
    "a \"\\u{0}\"",
    "a \"\\u{41}\\u{10FFFF}\"",
    "a \"\\u{110000}\"",
    "a \"\\u{D800}\"",
    "a \"\\u{DFFF}\"",
    "a \"\\u{}\"",
    "a \"\\u{1234567}\"",
    "a \"\\u{000041}\"",
    "a \"\\u41\"",
    "a \"\\u{41\"",
    "a \"\\x\"",
    "a \"\\ \"",
    "a \"a\\   b\"",
    "a \"a\\\n  b\"",
    "a \"a\\\r\n\t b\"",
    "a \"a\nb\"",
    "a \"a\rb\"",
    "a \"a\u{2028}b\"",
    "a \"unclosed",
    "a \"\\\"",
    "a \"\"",
    "a \"\t\"",
    "a \"é日本\"",
    "a \"\\u{e9}\"",
    "a \"\\/\"",
    "a \"x\\\u{3000}y\"",
    "a \"#\" \"=\" \"{\"",
    // raw strings
    "a #\"b\"#",
    "a #\"\"#",
    "a ##\"a\"#b\"##",
    "a #\"a\\nb\"#",
    "a #\"a\"",
    "a #\"a\"##",
    "a #\"\"\"#",
    "a #\"\"a\"#",
    "a #\"\na\"#",
    "a ###\"x\"###",
    "a #a",
    "a ##",
    "a #\"x\"#=1",
    "a # \"x\"#",
    // multi-line strings
    "a \"\"\"\n  x\n  \"\"\"",
    "a \"\"\"\n  x\n    y\n  \"\"\"",
    "a \"\"\"\n  x\n\n  y\n  \"\"\"",
    "a \"\"\"\n  x\n   \n  y\n  \"\"\"",
    "a \"\"\"\n x\n  \"\"\"",
    "a \"\"\"x\"\"\"",
    "a \"\"\"\nx\"\"\"",
    "a \"\"\"\n\"\"\"",
    "a \"\"\"\n\n\"\"\"",
    "a \"\"\"\n  \\t x\n  \"\"\"",
    "a \"\"\"\n  a\\\n  b\n  \"\"\"",
    "a \"\"\"\n  a\n  \\  \"\"\"",
    "a \"\"\"\n  foo \\\nbar\n  baz\n  \\   \"\"\"",
    "a \"\"\"\n  foo\n  bar\\\n  \"\"\"",
    "a \"\"\"\n\tx\n\t\"\"\"",
    "a \"\"\"\n\tx\n  \"\"\"",
    "a \"\"\"\n  x\r\n  \"\"\"",
    "a \"\"\"\r\n  x\r\n  y\r\n  \"\"\"",
    "a \"\"\"\n  \\\"\"\"\n  \"\"\"",
    "a \"\"\"\n  \"\"\n  \"\"\"",
    "a \"\"\"\n  x \"\"\"",
    "a \"\"\" \n  x\n  \"\"\"",
    "a \"\"\"\n  x\n  \"\"\" 1",
    "\"\"\"\n  name\n  \"\"\" 1",
    "a \"\"\"\n  \\n\n  \"\"\"",
    "a \"\"\"\n  \\s x\n  \"\"\"",
    "a \"\"\"\n  x\n \t\"\"\"",
    "a \"\"\"\n  unclosed",
    "a \"\"\"\n  x\u{85}  y\n  \"\"\"",
    "a #\"\"\"\n  x\n  \"\"\"#",
    "a #\"\"\"\n  \\n\n  \"\"\"#",
    "a #\"\"\"\n  \"\"\"\n  \"\"\"#",
    "a #\"\"\"\n  x\n \"\"\"#",
    "a ##\"\"\"\n  \"\"\"#\n  \"\"\"##",
    // numbers
    "a 0",
    "a -0",
    "a +1",
    "a 1_000",
    "a 1__",
    "a _1",
    "a 1.5",
    "a 1.",
    "a .5",
    "a -.5",
    "a 1.5e10",
    "a 1e10",
    "a 1E10",
    "a 1e+10",
    "a 1e-10",
    "a 1e",
    "a 1e_1",
    "a 1e1_",
    "a 1.5.5",
    "a 1._5",
    "a 1_.5",
    "a 0x1f",
    "a 0xFF_ff",
    "a 0x_1",
    "a 0x",
    "a -0x10",
    "a +0x10",
    "a 0o17",
    "a 0o8",
    "a 0o_1",
    "a 0b101",
    "a 0b2",
    "a 0b_1",
    "a 0b1_0_",
    "a 1a",
    "a 1-2",
    "a 170141183460469231731687303715884105727",
    "a 170141183460469231731687303715884105728",
    "a -170141183460469231731687303715884105727",
    "a 0x7fffffffffffffffffffffffffffffff",
    "a 0x80000000000000000000000000000000",
    "a 1e400",
    "a -1e400",
    "a 1e-400",
    "a 0.1e1_0",
    "a 1.0E+5",
    "a 00012",
    "a 1_000.000_1",
    "a 1.0v2",
    "a -1em",
    "a 1/2",
    "a 1,2",
    "a 1 -1 +1",
    "a 12.5e-3",
    // keywords
    "a #true #false #null",
    "a #inf #-inf #nan",
    "a true",
    "a false",
    "a null",
    "a inf",
    "a nan",
    "a +inf",
    "a #True",
    "a #truex",
    "a #",
    "a #1",
    "a b=#true",
    "#true",
    "a #true=1",
    "true 1",
    "a ##true",
    // identifiers
    "a -",
    "a +",
    "a --1",
    "a -a",
    "a .",
    "a .a",
    "a ..1",
    "a -.",
    "a -.a",
    "a -.1",
    "a +.1",
    "a .1",
    "a a.b",
    "a a,b",
    "a <>",
    "a [b]",
    "a b]",
    "a é",
    "a 日本",
    "-1a",
    "a ~!@$%^&*.:'|?+<>,",
    "a a'b",
    // whitespace, newlines, code points
    "a\t1",
    "a\u{A0}1",
    "a\u{1680}1",
    "a\u{2000}1\u{200A}2",
    "a\u{202F}1\u{205F}2\u{3000}3",
    "a 1\r\nb 2",
    "a 1\rb 2",
    "a 1\u{85}b",
    "a 1\u{2028}b",
    "a 1\u{2029}b",
    "a 1\u{B}b",
    "a 1\u{C}b",
    "\u{FEFF}a",
    "\u{FEFF}",
    "a\u{FEFF}",
    "a \u{200E}",
    "a \"\u{1}\"",
    "a\u{0}",
    "a \u{202A}",
    "a \u{2066}",
    "a\u{1F}",
    "a\r",
    "\r\n\r\n",
    "a 1 \t \r\n",
    // type annotations
    "a (u8)1",
    "a (t)\"s\"",
    "a ( t )1",
    "a (t) 1",
    "a (t)",
    "a (t)(u)1",
    "a (1)1",
    "a b=(t)c",
    "a (\"t t\")1",
    "a (t",
    "a (\\\n t)1",
    "a (t)#true",
    "a (/*c*/t/*c*/)1",
    "a (t)/*c*/1",
    "(t)",
    "a ()1",
    "a (t)/-1",
    // scene-like
    "sphere { center 0 1 0; radius 2 }\nsphere radius=1 material=\"gold\"",
    "instance \"a\" { scale 0.5; rotate-y 30; translate 1 2 3 }",
    "camera {\n  position 0 1 -5 // eye\n  look-at 0 0 0\n}\n/-camera { fov 30 }",
];

#[test]
fn corpus_agrees() {
    assert_agree(CORPUS.iter().map(|s| s.to_string()));
}

/// Inputs where the `kdl` crate (6.7) departs from the KDL v2 grammar (the
/// current text of the specification, whose compliance suite our reader
/// passes), with whether the grammar accepts them, which is what we do.
const KDL_CRATE_DEPARTS: &[(&str, bool, &str)] = &[
    (
        "a/-1",
        true,
        "`(node-space | slashdash) node-prop-or-arg`: no whitespace is needed before `/-` \
         (spec tests zero_space_before_slashdash_*)",
    ),
    ("a 1/-2", true, "no whitespace is needed before `/-`"),
    ("a \"s\"/-b=1", true, "no whitespace is needed before `/-`"),
    ("a \"s\"/-{}", true, "no whitespace is needed before `/-`"),
    (
        "a { /-b; c }",
        true,
        "`node := base-node node-terminator` with `base-node := slashdash? ...`: \
         a slashdashed node may end with `;`",
    ),
    ("/-a; b", true, "a slashdashed node may end with `;`"),
    (
        "a {} /-b",
        false,
        "after a children block only `(node-space* slashdash node-children)*` and a \
         node-terminator may follow, not a slashdashed node",
    ),
    (
        "a {}/-b",
        false,
        "a slashdashed node needs a terminator before it",
    ),
    (
        "a 1 /-{} /-b",
        false,
        "no entries after a slashdashed children block",
    ),
    (
        "a #\"\"\"x\"\"\"#",
        false,
        "a raw `#\"\"\"` must be followed by a newline (spec test \
         multiline_raw_string_single_line_err_fail)",
    ),
    (
        "a -inf",
        false,
        "`-inf` is one of the disallowed-keyword-identifiers",
    ),
    (
        "a \u{7F}",
        false,
        "U+007F is a disallowed literal code point (spec test unicode_delete_fail)",
    ),
];

#[test]
fn departures_of_the_kdl_crate_follow_the_grammar() {
    for &(text, accepted, why) in KDL_CRATE_DEPARTS {
        let (theirs, mine) = (reference(text), ours(text));
        assert_eq!(mine.is_some(), accepted, "{text:?}: {why}");
        assert_ne!(
            theirs.is_some(),
            accepted,
            "{text:?}: the kdl crate now agrees: {why}"
        );
    }
}

/// A space before every `/-` (node space there means nothing to the
/// grammar), for the departure "whitespace before a slashdash".
fn spaced_slashdashes(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 16);
    let mut prev = ' ';
    for (i, c) in text.char_indices() {
        if text[i..].starts_with("/-") && !prev.is_whitespace() {
            out.push(' ');
        }
        out.push(c);
        prev = c;
    }
    out
}

/// A newline for every `;` (both end a node), for the departure "`;` after
/// a slashdashed node".
fn newline_terminators(text: &str) -> String {
    text.replace(';', "\n")
}

/// A tree without its spans (which the rewrite moves).
fn shape(trees: &Option<Vec<Tree>>) -> Option<Vec<String>> {
    fn one(t: &Tree) -> String {
        let entries: Vec<String> = t
            .entries
            .iter()
            .map(|e| format!("{:?}={:?}", e.key, e.value))
            .collect();
        let children = t
            .children
            .as_ref()
            .map(|c| c.iter().map(one).collect::<Vec<_>>().join("; "));
        format!("{:?} {} {{{children:?}}}", t.name, entries.join(" "))
    }
    trees.as_ref().map(|t| t.iter().map(one).collect())
}

/// Whether a disagreement on `text` is one of the departures: rewritten
/// without them, the text means the same to us and both parsers agree.
fn is_departure(text: &str) -> bool {
    if let Err(e) = ours::parse(text, usize::MAX) {
        // "a {} /-b": the kdl crate reads a slashdashed node there.
        let slashdash_after_block = text[e.offset..].starts_with("/-")
            && e.message.starts_with("after a children block, `/-`");
        return slashdash_after_block && reference(text).is_some();
    }
    let rewrites = [
        spaced_slashdashes(text),
        newline_terminators(text),
        newline_terminators(&spaced_slashdashes(text)),
    ];
    let ours_now = shape(&ours(text));
    rewrites
        .iter()
        .any(|r| shape(&ours(r)) == ours_now && disagreement(r).is_none())
}

// --- mutants -----------------------------------------------------------------

/// splitmix64: the same stream on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Fragments the mutator inserts: the punctuation of the syntax and the
/// starts of its harder tokens.
const FRAGMENTS: &[&str] = &[
    "{", "}", ";", "\"", "\"\"\"", "#", "#\"", "\"#", "=", "(t)", "(", ")", "/*", "*/", "//", "/-",
    "\\", "\n", "\r\n", " ", "\t", "0x", "0b", "0o", "_", ".", "e", "-", "+", "1", "#true", "#nan",
    "#-inf", "#null", "é", "\u{A0}", "\u{85}", "\u{2028}", "\\u{41}", "\\n", "[", ",",
];

/// Byte position at or before `at` on a character boundary.
fn boundary(text: &str, mut at: usize) -> usize {
    at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

/// One random edit: delete, duplicate, swap two tokens, insert or replace
/// with a fragment.
fn mutate(text: &str, rng: &mut Rng) -> String {
    let at = boundary(text, rng.below(text.len() + 1));
    let end = boundary(text, at + 1 + rng.below(8));
    let fragment = FRAGMENTS[rng.below(FRAGMENTS.len())];
    match rng.below(5) {
        0 => format!("{}{}", &text[..at], &text[end..]),
        1 => format!("{}{}", &text[..end], &text[at..]),
        2 => swap_tokens(text, rng),
        3 => format!("{}{fragment}{}", &text[..at], &text[at..]),
        _ => format!("{}{fragment}{}", &text[..at], &text[end..]),
    }
}

/// Swaps two neighbouring whitespace-separated tokens.
fn swap_tokens(text: &str, rng: &mut Rng) -> String {
    let tokens: Vec<&str> = text.split_inclusive(char::is_whitespace).collect();
    if tokens.len() < 2 {
        return text.to_string();
    }
    let i = rng.below(tokens.len() - 1);
    let mut out = String::with_capacity(text.len());
    for (k, t) in tokens.iter().enumerate() {
        let t = match k {
            k if k == i => tokens[i + 1],
            k if k == i + 1 => tokens[i],
            _ => t,
        };
        out.push_str(t);
    }
    out
}

/// A run of whole lines of `text`, about `len` bytes, starting at a random
/// line: small inputs keep the reference parser fast.
fn window(text: &str, len: usize, rng: &mut Rng) -> String {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let first = rng.below(lines.len());
    let mut out = String::new();
    for line in &lines[first..] {
        if out.len() >= len {
            break;
        }
        out.push_str(line);
    }
    out
}

const MUTANTS: usize = 5000;

#[test]
fn mutated_scenes_agree() {
    let scenes = shipped_scenes();
    let mut rng = Rng(0x5eed);
    let mutants = (0..MUTANTS).map(|_| {
        let (_, text) = &scenes[rng.below(scenes.len())];
        let mut text = window(text, 1200, &mut rng);
        for _ in 0..1 + rng.below(6) {
            text = mutate(&text, &mut rng);
        }
        text
    });
    let (count, departures) = assert_agree_unless(mutants, is_departure);
    assert_eq!(count, MUTANTS);
    // A few mutants meet the departures; far more would mean the rewrite
    // hides real differences.
    assert!(departures < MUTANTS / 50, "{departures} departures");
    eprintln!("{MUTANTS} mutants, {departures} of them on a departure of the kdl crate");
}

#[test]
fn no_input_panics_or_nests_too_deep() {
    let deep = "a {".repeat(100_000);
    let e = ours::parse(&deep, 256).unwrap_err();
    assert_eq!(e.offset, 3 * 256 + 2);
    assert!(e.message.contains("nesting"), "{e}");
    let dropped = format!("/-{}", "a {".repeat(100_000));
    assert!(ours::parse(&dropped, 256).is_err());
    let mut rng = Rng(7);
    for _ in 0..2000 {
        let len = rng.below(64);
        let text: String = (0..len)
            .map(|_| {
                let f = FRAGMENTS[rng.below(FRAGMENTS.len())];
                if rng.below(4) == 0 {
                    "a"
                } else {
                    f
                }
            })
            .collect();
        let _ = ours::parse(&text, 256);
    }
}
