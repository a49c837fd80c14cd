//! Quoted strings (`"..."` with escapes), multi-line strings (`"""` on lines
//! of their own, dedented) and their raw forms (`#"..."#`, no escapes). A
//! string without escapes or dedenting borrows the source text.

use std::borrow::Cow;

use super::chars;
use super::cursor::{Cursor, Result, SyntaxError};

impl<'a> Cursor<'a> {
    /// A quoted or multi-line string; the cursor is at its first `"`.
    pub fn quoted_string(&mut self) -> Result<Cow<'a, str>> {
        let open = self.pos;
        if self.eat("\"\"\"") {
            return self.multi_line_string(open).map(Cow::Owned);
        }
        self.pos += 1;
        self.single_line_string(open)
    }

    /// A raw string; the cursor is at its first `#`.
    pub fn raw_string(&mut self) -> Result<Cow<'a, str>> {
        let open = self.pos;
        let hashes = self.take_while(|c| c == '#').len();
        if self.eat("\"\"\"") {
            let close = format!("\"\"\"{}", "#".repeat(hashes));
            return self.multi_line_raw_string(open, &close).map(Cow::Owned);
        }
        if !self.eat("\"") {
            return Err(self.expected("`\"` after the `#` of a raw string"));
        }
        let close = format!("\"{}", "#".repeat(hashes));
        let Some(len) = self.rest().find(&close) else {
            return Err(unclosed(open, &close));
        };
        let body = &self.rest()[..len];
        if let Some(i) = body.find(chars::is_newline) {
            return Err(self.error_at(self.pos + i, SINGLE_LINE));
        }
        self.pos += len + close.len();
        Ok(Cow::Borrowed(body))
    }

    /// After the opening `"`: borrowed up to the first escape, decoded from
    /// there on.
    fn single_line_string(&mut self, open: usize) -> Result<Cow<'a, str>> {
        let body = self.pos;
        loop {
            match self.peek() {
                None => return Err(unclosed(open, "\"")),
                Some('"') => {
                    self.pos += 1;
                    return Ok(Cow::Borrowed(&self.text[body..self.pos - 1]));
                }
                Some('\\') => break,
                Some(c) if chars::is_newline(c) => return Err(self.error_at(self.pos, SINGLE_LINE)),
                Some(c) => self.pos += c.len_utf8(),
            }
        }
        let mut out = self.text[body..self.pos].to_string();
        loop {
            match self.bump() {
                None => return Err(unclosed(open, "\"")),
                Some('"') => return Ok(Cow::Owned(out)),
                Some('\\') => self.escape(&mut out)?,
                Some(c) if chars::is_newline(c) => {
                    return Err(self.error_at(self.pos - c.len_utf8(), SINGLE_LINE))
                }
                Some(c) => out.push(c),
            }
        }
    }

    /// After a `\`: pushes the character it stands for (nothing for escaped
    /// whitespace).
    fn escape(&mut self, out: &mut String) -> Result<()> {
        let at = self.pos - 1;
        let c = match self.bump() {
            Some('n') => '\n',
            Some('r') => '\r',
            Some('t') => '\t',
            Some('\\') => '\\',
            Some('"') => '"',
            Some('b') => '\u{8}',
            Some('f') => '\u{C}',
            Some('s') => ' ',
            Some('u') => self.unicode_escape(at)?,
            Some(c) if chars::is_space(c) || chars::is_newline(c) => {
                self.take_while(|c| chars::is_space(c) || chars::is_newline(c));
                return Ok(());
            }
            c => {
                return Err(self.error_at(
                    at,
                    format!(
                        "invalid escape: expected one of `\\n \\r \\t \\\\ \\\" \\b \\f \\s \\u{{...}}` or whitespace after `\\`, found {}",
                        chars::describe(c)
                    ),
                ))
            }
        };
        out.push(c);
        Ok(())
    }

    /// `{1-6 hex digits}` after `\u`, a Unicode scalar value.
    fn unicode_escape(&mut self, at: usize) -> Result<char> {
        let bad = |cur: &Self| {
            cur.error_at(
                at,
                "invalid escape: `\\u{...}` takes 1 to 6 hex digits naming a Unicode scalar value",
            )
        };
        if !self.eat("{") {
            return Err(bad(self));
        }
        let digits = self.take_while(|c| c.is_ascii_hexdigit());
        if digits.is_empty() || digits.len() > 6 || !self.eat("}") {
            return Err(bad(self));
        }
        u32::from_str_radix(digits, 16)
            .ok()
            .and_then(char::from_u32)
            .ok_or_else(|| bad(self))
    }

    /// After the opening `"""`: the body with escaped whitespace removed and
    /// other escapes kept as written (dedenting comes between the two), then
    /// dedented, then unescaped.
    fn multi_line_string(&mut self, open: usize) -> Result<String> {
        self.multi_line_start()?;
        let mut body = String::new();
        loop {
            match self.bump() {
                None => return Err(unclosed(open, "\"\"\"")),
                Some('"') if self.eat("\"\"") => break,
                Some('\\') => {
                    let from = self.pos - 1;
                    let mut decoded = String::new();
                    self.escape(&mut decoded)?;
                    let written = &self.text[from..self.pos];
                    if !written.ends_with(|c| chars::is_space(c) || chars::is_newline(c)) {
                        body.push_str(written);
                    }
                }
                Some(c) => body.push(c),
            }
        }
        let dedented = dedent(&body).map_err(|m| self.error_at(open, m))?;
        let mut decoder = Cursor::new(&dedented);
        let mut out = String::with_capacity(dedented.len());
        while let Some(c) = decoder.bump() {
            match c {
                '\\' => decoder
                    .escape(&mut out)
                    .map_err(|e| self.error_at(open, e.message))?,
                c => out.push(c),
            }
        }
        Ok(out)
    }

    /// After the opening `#"""`: the body up to `close`, dedented.
    fn multi_line_raw_string(&mut self, open: usize, close: &str) -> Result<String> {
        self.multi_line_start()?;
        let Some(len) = self.rest().find(close) else {
            return Err(unclosed(open, close));
        };
        let body = &self.rest()[..len];
        self.pos += len + close.len();
        dedent(body).map_err(|m| self.error_at(open, m))
    }

    fn multi_line_start(&mut self) -> Result<()> {
        if self.eat_newline() {
            Ok(())
        } else {
            Err(self.expected("a newline right after the opening `\"\"\"` of a multi-line string"))
        }
    }
}

const SINGLE_LINE: &str = "a quoted string ends on its line: write `\\n` for a newline, \
    or use a multi-line string (`\"\"\"` on lines of their own)";

fn unclosed(open: usize, close: &str) -> SyntaxError {
    SyntaxError {
        offset: open,
        message: format!("unclosed string: expected `{close}` before the end of the input"),
    }
}

/// The lines of a multi-line body (after the opening newline, up to the
/// closing quotes) without the closing line's indentation: that line must
/// be whitespace only, and every other line that is not must start with it.
fn dedent(body: &str) -> std::result::Result<String, &'static str> {
    let lines = split_lines(body);
    let (prefix, lines) = lines.split_last().unwrap_or((&"", &[]));
    if !prefix.chars().all(chars::is_space) {
        return Err(
            "the closing `\"\"\"` of a multi-line string must be on a line of its own, \
            after whitespace only",
        );
    }
    let mut out = String::with_capacity(body.len());
    for (i, line) in lines.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        if line.chars().all(chars::is_space) {
            continue;
        }
        let Some(rest) = line.strip_prefix(prefix) else {
            return Err("every line of a multi-line string must start with the \
                whitespace before its closing `\"\"\"`");
        };
        out.push_str(rest);
    }
    Ok(out)
}

/// Splits at every newline (CRLF counts as one).
fn split_lines(text: &str) -> Vec<&str> {
    let mut lines = Vec::new();
    let mut cur = Cursor::new(text);
    let mut start = 0;
    while !cur.at_end() {
        let at = cur.pos;
        if cur.eat_newline() {
            lines.push(&text[start..at]);
            start = cur.pos;
        } else {
            cur.bump();
        }
    }
    lines.push(&text[start..]);
    lines
}
