//! A position in the source text, always on a character boundary, and the
//! syntax error made at one.

use std::fmt;

use super::chars;

/// A syntax error: where, and what was expected there.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SyntaxError {
    /// Byte offset into the source text.
    pub offset: usize,
    pub message: String,
}

impl fmt::Display for SyntaxError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at byte {})", self.message, self.offset)
    }
}

impl std::error::Error for SyntaxError {}

pub type Result<T> = std::result::Result<T, SyntaxError>;

pub struct Cursor<'a> {
    pub text: &'a str,
    /// Byte offset of the next character; a character boundary.
    pub pos: usize,
}

impl<'a> Cursor<'a> {
    pub fn new(text: &'a str) -> Self {
        Self { text, pos: 0 }
    }

    pub fn rest(&self) -> &'a str {
        &self.text[self.pos..]
    }

    pub fn peek_byte(&self) -> Option<u8> {
        self.text.as_bytes().get(self.pos).copied()
    }

    /// The byte `n` bytes ahead of the next one.
    pub fn byte_at(&self, n: usize) -> Option<u8> {
        self.text.as_bytes().get(self.pos + n).copied()
    }

    pub fn peek(&self) -> Option<char> {
        match self.peek_byte() {
            Some(b) if b.is_ascii() => Some(b as char),
            Some(_) => self.rest().chars().next(),
            None => None,
        }
    }

    pub fn at_end(&self) -> bool {
        self.pos >= self.text.len()
    }

    pub fn starts_with(&self, s: &str) -> bool {
        self.rest().starts_with(s)
    }

    /// Moves past `s` if the text continues with it.
    pub fn eat(&mut self, s: &str) -> bool {
        let found = self.starts_with(s);
        if found {
            self.pos += s.len();
        }
        found
    }

    /// Moves past the next character, if any.
    pub fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += c.len_utf8();
        Some(c)
    }

    /// Moves past one newline (CRLF counts as one) if the text continues
    /// with one.
    pub fn eat_newline(&mut self) -> bool {
        match self.peek() {
            Some('\r') => {
                self.pos += 1;
                self.eat("\n");
                true
            }
            Some(c) if chars::is_newline(c) => {
                self.pos += c.len_utf8();
                true
            }
            _ => false,
        }
    }

    /// Moves past characters while `keep` holds; returns what it passed.
    pub fn take_while(&mut self, keep: impl Fn(char) -> bool) -> &'a str {
        let start = self.pos;
        while let Some(c) = self.peek().filter(|&c| keep(c)) {
            self.pos += c.len_utf8();
        }
        &self.text[start..self.pos]
    }

    /// Moves past a run of identifier characters; returns it. (The
    /// characters of bare tokens, most of a scene, so ASCII is looked up
    /// byte by byte.)
    pub fn take_identifier(&mut self) -> &'a str {
        let start = self.pos;
        let bytes = self.text.as_bytes();
        while let Some(&b) = bytes.get(self.pos) {
            if chars::is_identifier_byte(b) {
                self.pos += 1;
                continue;
            }
            match self.peek() {
                Some(c) if !c.is_ascii() && chars::is_identifier_char(c) => {
                    self.pos += c.len_utf8()
                }
                _ => break,
            }
        }
        &self.text[start..self.pos]
    }

    /// An error at `offset`.
    pub fn error_at(&self, offset: usize, message: impl Into<String>) -> SyntaxError {
        SyntaxError {
            offset,
            message: message.into(),
        }
    }

    /// "expected X, found Y" at the next character.
    pub fn expected(&self, what: &str) -> SyntaxError {
        self.error_at(
            self.pos,
            format!("expected {what}, found {}", chars::describe(self.peek())),
        )
    }
}
