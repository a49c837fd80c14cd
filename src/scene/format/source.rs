//! The scene text and its path: byte offsets from KDL spans become 1-based
//! `line:col` here, and every [`SceneError`] of the decoder is made here, so
//! each one names a position.

use std::path::Path;

use crate::scene::SceneError;
use kdl::{KdlDocument, KdlError};

/// Deepest `{` nesting accepted. The KDL parser (and any recursive decoder,
/// e.g. CSG trees later) recurses per level; a stack overflow aborts the
/// process and cannot be caught, so depth is refused before parsing.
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

    /// An error at byte `offset` (a KDL span's start) about `key`.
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

    /// Parses the text as KDL v2 after the nesting check.
    pub fn parse(&self) -> Result<KdlDocument, SceneError> {
        self.check_nesting()?;
        KdlDocument::parse_v2(self.text).map_err(|e| self.syntax_error(&e))
    }

    /// Counts braces without understanding strings or comments: that can only
    /// over-count, and no real scene is 256 levels deep.
    fn check_nesting(&self) -> Result<(), SceneError> {
        let mut depth = 0usize;
        for (i, b) in self.text.bytes().enumerate() {
            match b {
                b'{' => {
                    depth += 1;
                    if depth > MAX_NESTING {
                        let (line, col) = self.position(i);
                        return Err(SceneError {
                            file: self.path.to_path_buf(),
                            line,
                            col,
                            key: None,
                            message: format!("nesting deeper than {MAX_NESTING} levels"),
                        });
                    }
                }
                b'}' => depth = depth.saturating_sub(1),
                _ => {}
            }
        }
        Ok(())
    }

    fn syntax_error(&self, e: &KdlError) -> SceneError {
        let Some(d) = e.diagnostics.first() else {
            return SceneError {
                file: self.path.to_path_buf(),
                line: 1,
                col: 1,
                key: None,
                message: "KDL syntax error".into(),
            };
        };
        let (line, col) = self.position(d.span.offset());
        let mut message = format!(
            "KDL syntax error: {}",
            d.message.as_deref().unwrap_or("unexpected input")
        );
        if let Some(help) = &d.help {
            message.push_str(&format!(" ({help})"));
        }
        SceneError {
            file: self.path.to_path_buf(),
            line,
            col,
            key: None,
            message,
        }
    }
}
