//! The scene language: `include`, `let` and `repeat`, expanded before the
//! decoder reads the document, so every decoder sees plain nodes.
//!
//! - `include "file.kdl"` splices the nodes of another file (path relative
//!   to the including file) where it stands, at the top level or in any
//!   block. Its `let`s stay visible after it, as if its text were written
//!   there. A file that includes itself through any chain is refused with
//!   the chain.
//! - `let r=1.5 n=4` / `let p 1 2 3` binds named values (numbers or
//!   vectors, each written as a number or an expression) for the nodes after
//!   it in its block and inside them.
//! - `repeat i COUNT from=A step=S { ... }` writes its block COUNT times,
//!   with `i` bound to `A + k S` in the k-th copy (defaults 0 and 1).
//!
//! Expressions are not computed here but where a decoder reads a number
//! ([`super::names`]): each copied entry keeps the scope it was written
//! in, so `translate "rand(i)*100" 0 0` in a `repeat` is a different
//! number in each copy. Expansion is bounded: at most
//! [`MAX_EXPANDED_NODES`] nodes in all, includes at most
//! [`MAX_INCLUDE_DEPTH`] deep.

use std::borrow::Cow;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::scene::kdl::{Document, Entry, Node};
use crate::scene::SceneError;

use super::names::{Numbers, Scopes, RESERVED};
use super::source::{Files, MAX_NESTING};

type Result<T> = std::result::Result<T, SceneError>;

/// The language's own node names.
pub const KEYWORDS: &[&str] = &["include", "let", "repeat"];

/// Most nodes a document may expand to (copies made by `repeat` and
/// `include` counted with all their descendants): far beyond a hand-written
/// scene (bulk placements have `instance-array`), and a bound on the memory
/// a short loop can ask for.
pub const MAX_EXPANDED_NODES: usize = 1 << 22;

/// Deepest chain of includes.
pub const MAX_INCLUDE_DEPTH: usize = 64;

/// Whether any node of the tree is `include`, `let` or `repeat`.
fn uses_language(nodes: &[Node]) -> bool {
    let mut stack = vec![nodes];
    while let Some(level) = stack.pop() {
        for n in level {
            if KEYWORDS.contains(&n.name()) {
                return true;
            }
            stack.push(n.children());
        }
    }
    false
}

/// The path an `include` node names, against the directory of its file.
fn include_path(files: &Files, node: &Node) -> Result<PathBuf> {
    let at = node.span.start;
    let arg = match (node.entries.as_slice(), &node.children) {
        ([e], None) if e.name.is_none() => e.value.as_string(),
        _ => None,
    };
    let Some(rel) = arg.filter(|s| !s.is_empty()) else {
        return Err(files.error(
            at,
            "include",
            "`include` takes one argument, the path of a scene file (`include \"materials.kdl\"`)",
        ));
    };
    Ok(files.dir_at(at).join(rel))
}

/// The file an include resolves to, by its canonical path, so one file
/// reached by two spellings is one file.
fn identity(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Reads every file the scene includes, transitively (each once, in the
/// order first met): `(path as written from the including file, text)`.
pub fn gather(root: &Path, text: &str) -> Result<Vec<(PathBuf, String)>> {
    let mut out: Vec<(PathBuf, String)> = Vec::new();
    let mut seen = vec![identity(root)];
    // Texts whose includes are still to read: the root, then each new file.
    let mut next = 0usize;
    loop {
        let (path, text): (PathBuf, Cow<str>) = if next == 0 {
            (root.to_path_buf(), Cow::Borrowed(text))
        } else {
            match out.get(next - 1) {
                Some((p, t)) => (p.clone(), Cow::Owned(t.clone())),
                None => break,
            }
        };
        next += 1;
        if !text.contains("include") {
            continue;
        }
        let files = Files::one(&path, &text);
        let doc = files.parse(0)?;
        let mut found = Vec::new();
        let mut stack = vec![doc.nodes.as_slice()];
        while let Some(level) = stack.pop() {
            for n in level {
                if n.name() == "include" {
                    found.push((n.span.start, include_path(&files, n)?));
                }
                stack.push(n.children());
            }
        }
        found.sort_by_key(|(at, _)| *at);
        for (at, p) in found {
            let id = identity(&p);
            if seen.contains(&id) {
                continue;
            }
            if p.exists() && !p.is_file() {
                return Err(files.error(at, "include", format!("`{}` is not a file", p.display())));
            }
            let bytes = std::fs::read(&p).map_err(|e| {
                files.error(at, "include", format!("cannot read `{}`: {e}", p.display()))
            })?;
            let text = super::utf8_scene(bytes, &p)?;
            seen.push(id);
            out.push((p, text));
        }
    }
    Ok(out)
}

/// The document with the language expanded, and the scopes its entries
/// name. `docs[i]` is the parsed file `i` of `files` (0 the scene file).
pub fn expand<'a>(
    files: &Files<'a>,
    mut docs: Vec<Document<'a>>,
    clock: f64,
) -> Result<(Document<'a>, Scopes<'a>)> {
    let scopes = Scopes::new(clock);
    if docs.len() == 1 && !uses_language(&docs[0].nodes) {
        return Ok((docs.swap_remove(0), scopes));
    }
    let by_identity = files
        .texts()
        .iter()
        .enumerate()
        .map(|(i, t)| (identity(t.path), i))
        .collect();
    let mut x = Expander {
        files,
        docs: &docs,
        by_identity,
        scopes,
        chain: vec![0],
        produced: 0,
        depth: 0,
    };
    let mut nodes = Vec::new();
    x.block(&docs[0].nodes, 0, &mut nodes)?;
    let scopes = x.scopes;
    Ok((Document { nodes }, scopes))
}

struct Expander<'a, 'd> {
    files: &'d Files<'a>,
    docs: &'d [Document<'a>],
    by_identity: HashMap<PathBuf, usize>,
    scopes: Scopes<'a>,
    /// The files being expanded, outermost first (the include chain).
    chain: Vec<usize>,
    produced: usize,
    /// Blocks open around the node being copied.
    depth: usize,
}

impl<'a> Expander<'a, '_> {
    fn error(&self, node: &Node, message: impl Into<String>) -> SceneError {
        self.files.error(node.span.start, node.name(), message)
    }

    /// The nodes of a block read in `scope`, appended to `out`; the scope
    /// after them (with their `let`s).
    fn block(
        &mut self,
        nodes: &[Node<'a>],
        mut scope: u32,
        out: &mut Vec<Node<'a>>,
    ) -> Result<u32> {
        for n in nodes {
            match n.name() {
                "let" => scope = self.bind(n, scope)?,
                "include" => scope = self.include(n, scope, out)?,
                "repeat" => self.repeat(n, scope, out)?,
                _ => {
                    let copy = self.copy(n, scope)?;
                    out.push(copy);
                }
            }
        }
        Ok(scope)
    }

    fn count(&mut self, node: &Node) -> Result<()> {
        self.produced += 1;
        if self.produced > MAX_EXPANDED_NODES {
            return Err(self.error(
                node,
                format!("the scene expands to more than {MAX_EXPANDED_NODES} nodes"),
            ));
        }
        Ok(())
    }

    /// A plain node read in `scope`: its entries keep the scope, its block is
    /// expanded (its `let`s end with it).
    fn copy(&mut self, n: &Node<'a>, scope: u32) -> Result<Node<'a>> {
        self.count(n)?;
        let entries = n
            .entries
            .iter()
            .map(|e| Entry { scope, ..e.clone() })
            .collect();
        let children = match &n.children {
            None => None,
            Some(c) => {
                // Blocks of included files nest inside the including block:
                // the expanded tree must stay within the decoder's depth.
                self.depth += 1;
                if self.depth > MAX_NESTING {
                    return Err(self.error(
                        n,
                        format!("nesting deeper than {MAX_NESTING} levels (included files count where they are included)"),
                    ));
                }
                let mut out = Vec::with_capacity(c.len());
                let done = self.block(c, scope, &mut out);
                self.depth -= 1;
                done?;
                Some(out)
            }
        };
        Ok(Node {
            name: n.name.clone(),
            span: n.span,
            entries,
            children,
        })
    }

    /// The numbers of an entry read in `scope`.
    fn numbers(&self, e: &Entry, key: &str, scope: u32) -> Result<Numbers> {
        let e = Entry { scope, ..e.clone() };
        self.scopes.numbers(self.files, &e, key)?.ok_or_else(|| {
            self.files
                .error(e.span.start, key, format!("`{key}` takes numbers"))
        })
    }

    fn check_name(&self, at: usize, name: &str) -> Result<()> {
        let valid = name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !valid {
            return Err(self.files.error(
                at,
                "let",
                format!(
                    "`{name}` cannot be a name: letters, digits and `_`, not starting with a digit"
                ),
            ));
        }
        if RESERVED.contains(&name) || crate::implicit::parse::is_function(name) {
            return Err(self.files.error(
                at,
                "let",
                format!("`{name}` is a built-in name of the scene language"),
            ));
        }
        Ok(())
    }

    /// `let a=1 b=2` or `let p 1 2 3`: the scope after the bindings.
    fn bind(&mut self, n: &Node<'a>, mut scope: u32) -> Result<u32> {
        if n.children.is_some() {
            return Err(self.error(n, "`let` takes no `{ }` block"));
        }
        let positional: Vec<&Entry<'a>> = n.entries.iter().filter(|e| e.name.is_none()).collect();
        let named = n.entries.iter().filter(|e| e.name.is_some());
        if let Some((first, values)) = positional.split_first() {
            if n.entries.iter().any(|e| e.name.is_some()) {
                return Err(self.error(
                    n,
                    "`let` is either `let name v1 v2 ..` or `let a=1 b=2`, not both",
                ));
            }
            let Some(name) = first.value.as_string() else {
                return Err(self.files.error(
                    first.span.start,
                    "let",
                    "`let` starts with the name (`let p 1 2 3`)",
                ));
            };
            self.check_name(first.span.start, name)?;
            if values.is_empty() {
                return Err(self.error(n, format!("`let {name}` needs a value")));
            }
            let mut v = Numbers::new();
            for e in values {
                v.extend(self.numbers(e, name, scope)?);
            }
            let name = match &first.value {
                crate::scene::kdl::Value::String(s) => s.clone(),
                _ => Cow::Borrowed(""),
            };
            return Ok(self.scopes.bind(scope, name, v));
        }
        let mut any = false;
        for e in named {
            any = true;
            let name = e.name.clone().unwrap_or_default();
            self.check_name(e.span.start, &name)?;
            let v = self.numbers(e, &name, scope)?;
            scope = self.scopes.bind(scope, name, v);
        }
        if !any {
            return Err(self.error(n, "`let` needs a name and a value (`let r=1.5`)"));
        }
        Ok(scope)
    }

    /// `include "path"`: the file's nodes in place.
    fn include(&mut self, n: &Node<'a>, scope: u32, out: &mut Vec<Node<'a>>) -> Result<u32> {
        let path = include_path(self.files, n)?;
        let Some(&file) = self.by_identity.get(&identity(&path)) else {
            return Err(self.error(n, format!("`{}` was not read", path.display())));
        };
        if self.chain.contains(&file) {
            let names: Vec<String> = self
                .chain
                .iter()
                .chain([&file])
                .map(|&i| self.files.texts()[i].path.display().to_string())
                .collect();
            return Err(self.error(n, format!("include cycle: {}", names.join(" -> "))));
        }
        if self.chain.len() >= MAX_INCLUDE_DEPTH {
            return Err(self.error(
                n,
                format!("includes nest deeper than {MAX_INCLUDE_DEPTH} files"),
            ));
        }
        self.chain.push(file);
        let docs = self.docs;
        let after = self.block(&docs[file].nodes, scope, out);
        self.chain.pop();
        after
    }

    /// `repeat i COUNT from=A step=S { ... }`.
    fn repeat(&mut self, n: &Node<'a>, scope: u32, out: &mut Vec<Node<'a>>) -> Result<()> {
        let usage = "`repeat` is `repeat NAME COUNT [from=A] [step=S] { ... }`";
        let positional: Vec<&Entry<'a>> = n.entries.iter().filter(|e| e.name.is_none()).collect();
        let [name_entry, count_entry] = positional[..] else {
            return Err(self.error(n, usage));
        };
        let Some(name) = name_entry.value.as_string() else {
            return Err(self.error(n, usage));
        };
        self.check_name(name_entry.span.start, name)?;
        let (mut from, mut step) = (0.0, 1.0);
        for e in n.entries.iter().filter(|e| e.name.is_some()) {
            let key = e.name.as_deref().unwrap_or("");
            let slot = match key {
                "from" => &mut from,
                "step" => &mut step,
                other => {
                    return Err(self.files.error(
                        e.span.start,
                        other,
                        format!("unknown key `{other}` in `repeat`; expected one of: from, step"),
                    ))
                }
            };
            *slot = match self.numbers(e, key, scope)?[..] {
                [v] => v,
                _ => {
                    return Err(self.files.error(
                        e.span.start,
                        key,
                        format!("`{key}` takes one number"),
                    ))
                }
            };
        }
        let count = match self.numbers(count_entry, "repeat", scope)?[..] {
            [c] if c >= 0.0 && c.fract() == 0.0 && c <= MAX_EXPANDED_NODES as f64 => c as usize,
            _ => {
                return Err(self.files.error(
                    count_entry.span.start,
                    "repeat",
                    format!(
                        "the count of `repeat` must be a whole number in 0..={MAX_EXPANDED_NODES}"
                    ),
                ))
            }
        };
        let Some(body) = &n.children else {
            return Err(self.error(n, format!("{usage}: the block is missing")));
        };
        let name: Cow<'a, str> = match &name_entry.value {
            crate::scene::kdl::Value::String(s) => s.clone(),
            _ => Cow::Borrowed(""),
        };
        for k in 0..count {
            self.count(n)?;
            let v = from + k as f64 * step;
            let inner = self
                .scopes
                .bind(scope, name.clone(), smallvec::smallvec![v]);
            self.block(body, inner, out)?;
        }
        Ok(())
    }
}
