//! Named values and expressions in scene values.
//!
//! Wherever a number goes, a string (or a bare word such as `r`) may stand:
//! it is an expression over the named values in scope (`let`, `repeat`
//! variables, `clock`), computed when the decoder reads the number, in the
//! grammar of `implicit` equations (`crate::implicit::parse::parse_value`).
//! A string that names a vector (`let p 1 2 3`) stands for its numbers. The
//! decoder decides what a string is: a material name stays a string even
//! if a value of that name exists.
//!
//! Scopes are frames of one binding each, in a table: an entry's
//! [`Entry::scope`] is its innermost frame, and a name is looked up through
//! the parents. The table is built by the expansion
//! ([`super::language`]); frame 0 is the document's own, where `clock`,
//! the scene time, is bound.

use std::borrow::Cow;
use std::cell::Cell;

use smallvec::SmallVec;

use crate::implicit::parse::parse_value;
use crate::scene::kdl::{Entry, Value};
use crate::scene::SceneError;

use super::source::Files;

/// The numbers a value stands for: one, or a vector's.
pub type Numbers = SmallVec<[f64; 4]>;

/// Names the scene language keeps for itself.
pub const RESERVED: &[&str] = &["clock", "pi", "e", "rand", "keys"];

struct Frame<'a> {
    parent: u32,
    name: Cow<'a, str>,
    value: Numbers,
}

/// The frames of every scope of a decode, and the scene time.
pub struct Scopes<'a> {
    frames: Vec<Frame<'a>>,
    clock: f64,
    /// Whether any expression read `clock` (the scene then differs from
    /// one time to another).
    clock_read: Cell<bool>,
}

impl<'a> Scopes<'a> {
    /// The document's scope alone, at scene time `clock` seconds.
    pub fn new(clock: f64) -> Self {
        Self {
            frames: vec![Frame {
                parent: 0,
                name: Cow::Borrowed(""),
                value: Numbers::new(),
            }],
            clock,
            clock_read: Cell::new(false),
        }
    }

    /// A new scope inside `parent` binding `name`; its index.
    pub fn bind(&mut self, parent: u32, name: Cow<'a, str>, value: Numbers) -> u32 {
        self.frames.push(Frame {
            parent,
            name,
            value,
        });
        (self.frames.len() - 1) as u32
    }

    pub fn clock_read(&self) -> bool {
        self.clock_read.get()
    }

    /// The value of `name` seen from `scope`.
    fn lookup(&self, scope: u32, name: &str) -> Option<&[f64]> {
        let mut i = scope as usize;
        while i != 0 {
            let f = self.frames.get(i)?;
            if f.name == name {
                return Some(&f.value);
            }
            i = f.parent as usize;
        }
        None
    }

    /// The names visible from `scope`, innermost first, each once.
    fn visible(&self, scope: u32) -> Vec<&str> {
        let mut names: Vec<&str> = Vec::new();
        let mut i = scope as usize;
        while i != 0 {
            let f = &self.frames[i];
            if !names.contains(&f.name.as_ref()) {
                names.push(&f.name);
            }
            i = f.parent as usize;
        }
        names
    }

    /// A single number for an expression.
    fn scalar(&self, scope: u32, name: &str) -> Result<f64, String> {
        if let Some(v) = self.lookup(scope, name) {
            return match v {
                [x] => Ok(*x),
                v => Err(format!(
                    "`{name}` is a vector of {} numbers; it stands alone (`center {name}`), not inside an expression",
                    v.len()
                )),
            };
        }
        if name == "clock" {
            self.clock_read.set(true);
            return Ok(self.clock);
        }
        let visible = self.visible(scope);
        let known = if visible.is_empty() {
            "none".to_string()
        } else {
            visible.join(", ")
        };
        Err(format!(
            "unknown name `{name}` (named values here: {known}; constants pi, e; the scene time clock)"
        ))
    }

    /// The numbers of the string `text` read in `scope`: a named vector or
    /// scalar, or an expression. Errors carry the byte offset in `text`.
    pub fn evaluate(&self, scope: u32, text: &str) -> Result<Numbers, (usize, String)> {
        let name = text.trim();
        if let Some(v) = self.lookup(scope, name) {
            return Ok(v.iter().copied().collect());
        }
        let resolve = |n: &str| self.scalar(scope, n);
        let v = parse_value(text, &resolve).map_err(|e| (e.pos, e.message))?;
        if !v.is_finite() {
            return Err((0, format!("`{text}` is undefined or infinite ({v})")));
        }
        Ok(smallvec::smallvec![v])
    }

    /// The numbers an entry stands for: a number, or a string read as by
    /// [`Scopes::evaluate`] (errors at the culprit in the file). `Ok(None)`
    /// for a boolean or `#null`.
    pub fn numbers(
        &self,
        files: &Files,
        e: &Entry,
        key: &str,
    ) -> Result<Option<Numbers>, SceneError> {
        Ok(Some(match &e.value {
            Value::Integer(i) => smallvec::smallvec![*i as f64],
            Value::Float(f) => smallvec::smallvec![*f],
            Value::String(s) => self.evaluate(e.scope, s).map_err(|(pos, message)| {
                files.error(string_start(files, e, s) + pos, key, message)
            })?,
            Value::Bool(_) | Value::Null => return Ok(None),
        }))
    }
}

/// Byte offset of the first character of the string value of `e` in the
/// source (the entry itself when escapes make the text differ from the
/// value).
pub fn string_start(files: &Files, e: &Entry, value: &str) -> usize {
    let start = e.span.start;
    let text = files.slice(start, e.span.end);
    // A property's span starts at its key: look after the `=`.
    let after_key = if e.name.is_some() {
        text.find('=').map_or(0, |i| i + 1)
    } else {
        0
    };
    match text[after_key..].find(value) {
        Some(i) if !value.is_empty() => start + after_key + i,
        _ => start,
    }
}
