//! Whitespace in its three grammar forms: `ws` (spaces and `/* */`
//! comments), `node-space` (`ws` and `\` line continuations, allowed between
//! a node's entries) and `line-space` (also newlines and `//` comments,
//! allowed between nodes).

use super::chars;
use super::cursor::{Cursor, Result};

impl Cursor<'_> {
    /// `ws*`; whether it skipped anything.
    pub fn skip_ws(&mut self) -> Result<bool> {
        let start = self.pos;
        loop {
            match self.peek_byte() {
                Some(b' ' | b'\t') => self.pos += 1,
                Some(b'/') if self.byte_at(1) == Some(b'*') => self.skip_block_comment()?,
                Some(b) if b >= 0x80 => match self.peek() {
                    Some(c) if chars::is_space(c) => self.pos += c.len_utf8(),
                    _ => break,
                },
                _ => break,
            }
        }
        Ok(self.pos > start)
    }

    /// `node-space*`: `ws` and line continuations; whether it skipped
    /// anything.
    pub fn skip_node_space(&mut self) -> Result<bool> {
        let start = self.pos;
        loop {
            self.skip_ws()?;
            if self.peek_byte() != Some(b'\\') {
                break;
            }
            self.skip_line_continuation()?;
        }
        Ok(self.pos > start)
    }

    /// `line-space*`: node space, newlines and `//` comments.
    pub fn skip_line_space(&mut self) -> Result<()> {
        loop {
            self.skip_node_space()?;
            if !(self.eat_newline() || self.skip_line_comment()) {
                return Ok(());
            }
        }
    }

    /// `// ...` up to and including the newline (or the end); whether there
    /// was one.
    pub fn skip_line_comment(&mut self) -> bool {
        if !self.starts_with("//") {
            return false;
        }
        self.pos += 2;
        self.take_while(|c| !chars::is_newline(c));
        self.eat_newline();
        true
    }

    /// `/* ... */`, nested ones included.
    fn skip_block_comment(&mut self) -> Result<()> {
        let start = self.pos;
        let bytes = self.text.as_bytes();
        // `*` and `/` are ASCII, so a byte scan never stops inside a
        // character.
        let mut i = start + 2;
        let mut depth = 1usize;
        while i < bytes.len() {
            match (bytes[i], bytes.get(i + 1)) {
                (b'*', Some(b'/')) => {
                    i += 2;
                    depth -= 1;
                    if depth == 0 {
                        self.pos = i;
                        return Ok(());
                    }
                }
                (b'/', Some(b'*')) => {
                    i += 2;
                    depth += 1;
                }
                _ => i += 1,
            }
        }
        Err(self.error_at(
            start,
            "unclosed comment: expected `*/` before the end of the input",
        ))
    }

    /// `\` then `ws*` and a newline, a `//` comment or the end.
    fn skip_line_continuation(&mut self) -> Result<()> {
        let start = self.pos;
        self.pos += 1;
        self.skip_ws()?;
        if self.eat_newline() || self.skip_line_comment() || self.at_end() {
            return Ok(());
        }
        let found = chars::describe(self.peek());
        Err(self.error_at(
            start,
            format!("a line continuation `\\` must end its line, but {found} follows it"),
        ))
    }
}
