//! The scene texts and their paths: the scene file and the files it
//! includes share one range of byte offsets (each file from its own base),
//! so a KDL span names its file as well as its place. Offsets become 1-based
//! `line:col` of the right file here, and every [`SceneError`] of the
//! decoder is made here, so each one names a file and a position.

use std::path::Path;

use crate::scene::kdl::{self, Document, Node, SyntaxError};
use crate::scene::SceneError;

use super::names::Scopes;

/// Deepest `{` nesting accepted: the decoder recurses per level (CSG and
/// BlobTree trees), and a stack overflow aborts the process and cannot be
/// caught, so the parser refuses deeper input.
pub const MAX_NESTING: usize = 256;

/// One file's text at its base offset.
pub struct SourceText<'a> {
    pub path: &'a Path,
    pub text: &'a str,
    pub base: usize,
}

/// The texts of a scene: the scene file first, then the files it includes.
pub struct Files<'a> {
    texts: Vec<SourceText<'a>>,
}

impl<'a> Files<'a> {
    /// One file, at offset 0.
    pub fn one(path: &'a Path, text: &'a str) -> Self {
        Self {
            texts: vec![SourceText {
                path,
                text,
                base: 0,
            }],
        }
    }

    /// Adds a file after the others (one byte apart, so no offset is in
    /// two files); its index.
    pub fn add(&mut self, path: &'a Path, text: &'a str) -> usize {
        let last = self.texts.last().map_or(0, |t| t.base + t.text.len() + 1);
        self.texts.push(SourceText {
            path,
            text,
            base: last,
        });
        self.texts.len() - 1
    }

    pub fn texts(&self) -> &[SourceText<'a>] {
        &self.texts
    }

    /// The file holding `offset`.
    pub fn file_at(&self, offset: usize) -> &SourceText<'a> {
        let i = self.texts.partition_point(|t| t.base <= offset);
        &self.texts[i.saturating_sub(1)]
    }

    /// The directory relative paths written at `offset` resolve against
    /// (meshes, images, transform files, includes): that of the file
    /// holding it.
    pub fn dir_at(&self, offset: usize) -> &'a Path {
        self.file_at(offset).path.parent().unwrap_or(Path::new(""))
    }

    /// The source text of a span (empty if it is not one).
    pub fn slice(&self, start: usize, end: usize) -> &'a str {
        let t = self.file_at(start);
        let (a, b) = (start - t.base, end.saturating_sub(t.base));
        t.text.get(a..b).unwrap_or("")
    }

    /// The file, 1-based line and column (in characters) of an offset.
    pub fn position(&self, offset: usize) -> (&'a Path, usize, usize) {
        let t = self.file_at(offset);
        let mut offset = (offset - t.base).min(t.text.len());
        while !t.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &t.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        (t.path, line, before[line_start..].chars().count() + 1)
    }

    /// An error at byte `offset` (a span's start) about `key`.
    pub fn error(&self, offset: usize, key: &str, message: impl Into<String>) -> SceneError {
        let (file, line, col) = self.position(offset);
        SceneError {
            file: file.to_path_buf(),
            line,
            col,
            key: Some(key.to_string()),
            message: message.into(),
        }
    }

    /// Parses file `i` as KDL v2, its spans moved to its base.
    pub fn parse(&self, i: usize) -> Result<Document<'a>, SceneError> {
        let t = &self.texts[i];
        let mut doc = kdl::parse(t.text, MAX_NESTING).map_err(|e| self.syntax_error(t, e))?;
        if t.base != 0 {
            shift(&mut doc.nodes, t.base);
        }
        Ok(doc)
    }

    fn syntax_error(&self, t: &SourceText, e: SyntaxError) -> SceneError {
        let (file, line, col) = self.position(t.base + e.offset);
        SceneError {
            file: file.to_path_buf(),
            line,
            col,
            key: None,
            message: format!("KDL syntax error: {}", e.message),
        }
    }
}

/// Moves every span by `base` (iteratively: the tree may be deep).
fn shift(nodes: &mut [Node], base: usize) {
    let mut stack: Vec<&mut [Node]> = vec![nodes];
    while let Some(level) = stack.pop() {
        for n in level {
            n.span.start += base;
            n.span.end += base;
            for e in &mut n.entries {
                e.span.start += base;
                e.span.end += base;
            }
            if let Some(children) = n.children.as_deref_mut() {
                stack.push(children);
            }
        }
    }
}

/// What the decoders read: the texts (positions, errors) and the named
/// values of the scene language (entries written as expressions).
pub struct Source<'a> {
    /// The scene file's path.
    pub path: &'a Path,
    pub files: Files<'a>,
    pub scopes: Scopes<'a>,
}

impl<'a> Source<'a> {
    /// One text without includes or named values (time 0).
    pub fn new(path: &'a Path, text: &'a str) -> Self {
        Self::with(Files::one(path, text), Scopes::new(0.0))
    }

    pub fn with(files: Files<'a>, scopes: Scopes<'a>) -> Self {
        Self {
            path: files.texts()[0].path,
            files,
            scopes,
        }
    }

    /// 1-based line and column of an offset (in its file).
    pub fn position(&self, offset: usize) -> (usize, usize) {
        let (_, line, col) = self.files.position(offset);
        (line, col)
    }

    /// An error at byte `offset` (a span's start) about `key`.
    pub fn error(&self, offset: usize, key: &str, message: impl Into<String>) -> SceneError {
        self.files.error(offset, key, message)
    }

    /// See [`Files::dir_at`].
    pub fn dir_at(&self, offset: usize) -> &'a Path {
        self.files.dir_at(offset)
    }
}
