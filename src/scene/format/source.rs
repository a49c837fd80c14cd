//! The scene text and its path: byte offsets from KDL spans become 1-based
//! `line:col` here, and every [`SceneError`] of the decoder is made here, so
//! each one names a position.

use std::path::Path;

use crate::scene::kdl::{self, Document, SyntaxError};
use crate::scene::SceneError;

/// Deepest `{` nesting accepted: the decoder recurses per level (CSG and
/// BlobTree trees), and a stack overflow aborts the process and cannot be
/// caught, so the parser refuses deeper input.
pub const MAX_NESTING: usize = 256;

pub struct Source<'a> {
    pub path: &'a Path,
    pub text: &'a str,
}

impl<'a> Source<'a> {
    pub fn new(path: &'a Path, text: &'a str) -> Self {
        Self { path, text }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn position(&self, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        (line, before[line_start..].chars().count() + 1)
    }

    /// An error at byte `offset` (a span's start) about `key`.
    pub fn error(&self, offset: usize, key: &str, message: impl Into<String>) -> SceneError {
        let (line, col) = self.position(offset);
        SceneError {
            file: self.path.to_path_buf(),
            line,
            col,
            key: Some(key.to_string()),
            message: message.into(),
        }
    }

    /// Parses the text as KDL v2.
    pub fn parse(&self) -> Result<Document<'a>, SceneError> {
        kdl::parse(self.text, MAX_NESTING).map_err(|e| self.syntax_error(e))
    }

    fn syntax_error(&self, e: SyntaxError) -> SceneError {
        let (line, col) = self.position(e.offset);
        SceneError {
            file: self.path.to_path_buf(),
            line,
            col,
            key: None,
            message: format!("KDL syntax error: {}", e.message),
        }
    }
}
