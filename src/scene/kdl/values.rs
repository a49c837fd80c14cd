//! Values by their first character: quoted and raw strings, `#` keywords,
//! and bare tokens (identifier strings and numbers).

use std::borrow::Cow;

use super::ast::Value;
use super::chars;
use super::cursor::{Cursor, Result};
use super::numbers;

/// Bare words that would read as keywords; they must be written with `#`
/// or quoted.
const RESERVED: &[&str] = &["true", "false", "null", "inf", "-inf", "nan"];

impl<'a> Cursor<'a> {
    /// A string, number or keyword.
    pub fn value(&mut self) -> Result<Value<'a>> {
        match self.peek() {
            Some('"') => self.quoted_string().map(Value::String),
            Some('#') if matches!(self.byte_at(1), Some(b'"' | b'#')) => {
                self.raw_string().map(Value::String)
            }
            Some('#') => self.keyword(),
            Some(c) if chars::is_identifier_char(c) => self.bare(),
            _ => Err(self.expected("a value (a string, a number or a `#` keyword)")),
        }
    }

    /// A string where only a string may be: a node name, a property key, a
    /// type annotation.
    pub fn string(&mut self, what: &str) -> Result<Cow<'a, str>> {
        let start = self.pos;
        let value = match self.peek() {
            Some('"') => return self.quoted_string(),
            Some('#') if matches!(self.byte_at(1), Some(b'"' | b'#')) => return self.raw_string(),
            Some('#') => self.keyword()?,
            Some(c) if chars::is_identifier_char(c) => self.bare()?,
            _ => return Err(self.expected(what)),
        };
        match value {
            Value::String(s) => Ok(s),
            _ => Err(self.error_at(
                start,
                format!(
                    "expected {what}, found `{}` (a string starts with a letter or is quoted)",
                    &self.text[start..self.pos]
                ),
            )),
        }
    }

    /// `#true`, `#false`, `#null`, `#inf`, `#-inf`, `#nan`.
    fn keyword(&mut self) -> Result<Value<'a>> {
        let start = self.pos;
        self.pos += 1;
        let value = match self.take_identifier() {
            "true" => Value::Bool(true),
            "false" => Value::Bool(false),
            "null" => Value::Null,
            "inf" => Value::Float(f64::INFINITY),
            "-inf" => Value::Float(f64::NEG_INFINITY),
            "nan" => Value::Float(f64::NAN),
            word => {
                return Err(self.error_at(
                    start,
                    format!(
                    "unknown keyword `#{word}`: expected #true, #false, #null, #inf, #-inf or #nan"
                ),
                ))
            }
        };
        Ok(value)
    }

    /// An identifier string or a number: the run of identifier characters,
    /// a number if it starts like one.
    fn bare(&mut self) -> Result<Value<'a>> {
        let start = self.pos;
        let token = self.take_identifier();
        let unsigned = token.strip_prefix(['+', '-']).unwrap_or(token);
        let mut rest = unsigned.bytes();
        match (rest.next(), rest.next()) {
            (Some(b'0'..=b'9'), _) => numbers::number(token).map_err(|m| self.error_at(start, m)),
            (Some(b'.'), Some(b'0'..=b'9')) => Err(self.error_at(
                start,
                format!("`{token}` is not a number: write a digit before the `.` (`0.5`), or quote it as a string"),
            )),
            _ if RESERVED.contains(&token) => Err(self.error_at(
                start,
                format!("`{token}` is reserved: write the keyword `#{token}` (scenes are KDL v2, where v1's bare `{token}` is `#{token}`), or quote it as a string"),
            )),
            _ => Ok(Value::String(Cow::Borrowed(token))),
        }
    }
}
