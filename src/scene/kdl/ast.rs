//! The document a scene reader needs: nodes with their names, entries and
//! children, every value decoded, and every node and entry with its byte span
//! so errors can name a position. Names and strings borrow the source text
//! unless escapes or dedenting made them differ from it.

use std::borrow::Cow;
use std::fmt;

use super::chars;

/// A byte range of the source text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

#[derive(Debug, Default, Clone)]
pub struct Document<'a> {
    pub nodes: Vec<Node<'a>>,
}

#[derive(Debug, Clone)]
pub struct Node<'a> {
    pub name: Cow<'a, str>,
    /// From the type annotation or name to the last entry or `}`.
    pub span: Span,
    /// Arguments and properties in the order written.
    pub entries: Vec<Entry<'a>>,
    /// `None` without a children block, `Some` (maybe empty) with one.
    pub children: Option<Vec<Node<'a>>>,
}

/// An argument (`name` is `None`) or a property `name=value`.
#[derive(Debug, Clone)]
pub struct Entry<'a> {
    pub name: Option<Cow<'a, str>>,
    pub value: Value<'a>,
    /// From the key (a property), type annotation or value to the value's
    /// end.
    pub span: Span,
    /// The name scope the entry is read in: the scene language
    /// (`scene::format::language`) numbers the scopes of its named values
    /// and loop variables; the reader leaves 0, the document's own.
    pub scope: u32,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Value<'a> {
    String(Cow<'a, str>),
    /// Integers are what a 128-bit integer holds (wider ones are refused).
    Integer(i128),
    Float(f64),
    Bool(bool),
    Null,
}

impl<'a> Node<'a> {
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The children, or none without a children block.
    pub fn children(&self) -> &[Node<'a>] {
        self.children.as_deref().unwrap_or_default()
    }
}

impl Entry<'_> {
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
}

impl Value<'_> {
    pub fn as_string(&self) -> Option<&str> {
        match self {
            Value::String(s) => Some(s),
            _ => None,
        }
    }

    pub fn as_bool(&self) -> Option<bool> {
        match self {
            Value::Bool(b) => Some(*b),
            _ => None,
        }
    }

    pub fn as_integer(&self) -> Option<i128> {
        match self {
            Value::Integer(i) => Some(*i),
            _ => None,
        }
    }
}

/// The value as KDL would write it (quoted only when it has to be).
impl fmt::Display for Value<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::String(s) if is_plain_identifier(s) => write!(f, "{s}"),
            Value::String(s) => write_quoted(f, s),
            Value::Integer(i) => write!(f, "{i}"),
            Value::Float(v) if v.is_nan() => write!(f, "#nan"),
            Value::Float(v) if v.is_infinite() => {
                write!(f, "{}", if *v > 0.0 { "#inf" } else { "#-inf" })
            }
            Value::Float(v) => write!(f, "{v:?}"),
            Value::Bool(b) => write!(f, "#{b}"),
            Value::Null => write!(f, "#null"),
        }
    }
}

/// Whether a string reads back as itself written bare.
fn is_plain_identifier(s: &str) -> bool {
    let b = s.as_bytes();
    let digit_at = |i: usize| b.get(i).is_some_and(u8::is_ascii_digit);
    let starts_like_number =
        digit_at(0) || (matches!(b.first(), Some(b'.' | b'-' | b'+')) && digit_at(1));
    !s.is_empty()
        && s.chars().all(chars::is_identifier_char)
        && !starts_like_number
        && !["true", "false", "null", "inf", "-inf", "nan"].contains(&s)
}

fn write_quoted(f: &mut fmt::Formatter<'_>, s: &str) -> fmt::Result {
    write!(f, "\"")?;
    for c in s.chars() {
        match c {
            '\\' | '"' => write!(f, "\\{c}")?,
            '\n' => write!(f, "\\n")?,
            '\r' => write!(f, "\\r")?,
            '\t' => write!(f, "\\t")?,
            '\u{8}' => write!(f, "\\b")?,
            '\u{C}' => write!(f, "\\f")?,
            c => write!(f, "{c}")?,
        }
    }
    write!(f, "\"")
}
