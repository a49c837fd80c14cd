//! Typed reading of KDL values, with the checks every scene number needs.
//!
//! The one syntax rule of the format: a value is written either as a child
//! node whose arguments are the value (`center 0 1 0`, `radius 1`) or, for
//! single numbers, strings and booleans, as a property of the node
//! (`radius=1`). Vectors and colors are always child nodes. [`Field`] is one
//! such value wherever it was written, and [`Fields`] is the set of values of a
//! node. The keys a decoder reads are the keys its node accepts: [`Fields`]
//! refuses unknown, repeated and (on request) missing keys, so every decoder
//! gets those errors for free.

use std::cell::{Cell, RefCell};

use smallvec::SmallVec;

use crate::scene::kdl::{Entry, Node, Value};

use super::source::Source;
use super::Result;
use crate::math::DVec3;

/// Largest coordinate magnitude accepted anywhere: far beyond any real scene,
/// and small enough that squares and products stay finite in f64.
pub const MAX_COORD: f64 = 1e30;

/// A value as written: a property `key=value` or a child node `key v1 v2 ..`.
#[derive(Clone, Copy)]
pub enum Field<'a> {
    Prop(&'a Entry<'a>),
    Child(&'a Node<'a>),
}

impl<'a> Field<'a> {
    /// The key the value is written under.
    pub fn key(&self) -> &'a str {
        match self {
            Field::Prop(e) => e.name().unwrap_or(""),
            Field::Child(n) => n.name(),
        }
    }

    pub fn offset(&self) -> usize {
        match self {
            Field::Prop(e) => e.span.start,
            Field::Child(n) => n.span.start,
        }
    }

    /// The value as a node of its own (a member with a body, such as a CSG
    /// operand), which cannot be written as a property.
    pub fn node(&self, src: &Source) -> Result<&'a Node<'a>> {
        match self {
            Field::Child(n) => Ok(n),
            Field::Prop(e) => {
                let key = self.key();
                Err(src.error(
                    e.span.start,
                    key,
                    format!("`{key}` is a node of its own (`{key} {{ ... }}`), not a property"),
                ))
            }
        }
    }

    /// The value's entries. A child node used as a value must be plain
    /// arguments: no properties, no children.
    pub fn entries(&self, src: &Source, key: &str) -> Result<&'a [Entry<'a>]> {
        match self {
            Field::Prop(e) => Ok(std::slice::from_ref(*e)),
            Field::Child(n) => {
                if let Some(p) = n.entries.iter().find(|e| e.name().is_some()) {
                    return Err(src.error(
                        p.span.start,
                        key,
                        format!("`{key}` takes plain arguments, not properties"),
                    ));
                }
                if n.children.is_some() {
                    return Err(src.error(
                        n.span.start,
                        key,
                        format!("`{key}` takes arguments, not a `{{ }}` block"),
                    ));
                }
                Ok(&n.entries)
            }
        }
    }

    /// Any count of numbers, each finite and within [`MAX_COORD`]; an
    /// expression entry gives one, a named vector its numbers.
    pub fn numbers(&self, src: &Source, key: &str) -> Result<Vec<f64>> {
        let mut out = Vec::new();
        for e in self.entries(src, key)? {
            out.extend(numbers(src, e, key)?);
        }
        Ok(out)
    }

    /// Exactly `N` numbers (each checked as by [`Field::numbers`] before the
    /// count).
    pub fn array<const N: usize>(&self, src: &Source, key: &str) -> Result<[f64; N]> {
        let v = self.numbers(src, key)?;
        let out: [f64; N] = v.as_slice().try_into().map_err(|_| {
            let noun = if N == 1 { "number" } else { "numbers" };
            src.error(
                self.offset(),
                key,
                format!("`{key}` takes {N} {noun}, found {}", v.len()),
            )
        })?;
        Ok(out)
    }

    fn single(&self, src: &Source, key: &str) -> Result<&'a Entry<'a>> {
        let entries = self.entries(src, key)?;
        match entries {
            [e] => Ok(e),
            _ => Err(src.error(
                self.offset(),
                key,
                format!("`{key}` takes one value, found {}", entries.len()),
            )),
        }
    }

    pub fn string(&self, src: &Source, key: &str) -> Result<&'a str> {
        let e = self.single(src, key)?;
        e.value
            .as_string()
            .ok_or_else(|| type_error(src, e, key, "a string"))
    }

    pub fn boolean(&self, src: &Source, key: &str) -> Result<bool> {
        let e = self.single(src, key)?;
        e.value
            .as_bool()
            .ok_or_else(|| type_error(src, e, key, "#true or #false"))
    }

    /// An integer in `lo..=hi` (an expression must give a whole number).
    pub fn integer(&self, src: &Source, key: &str, lo: u32, hi: u32) -> Result<u32> {
        let e = self.single(src, key)?;
        let v = match &e.value {
            Value::Integer(i) => *i,
            Value::String(_) => match numbers(src, e, key)?[..] {
                [v] if v.fract() == 0.0 => v as i128,
                _ => return Err(type_error(src, e, key, "an integer")),
            },
            _ => return Err(type_error(src, e, key, "an integer")),
        };
        if v < lo as i128 || v > hi as i128 {
            return Err(src.error(
                e.span.start,
                key,
                format!("`{key}` must be in {lo}..={hi}, found {v}"),
            ));
        }
        Ok(v as u32)
    }
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) | Value::Float(_) => "a number",
        Value::Bool(_) => "a boolean",
        Value::Null => "#null",
    }
}

fn type_error(src: &Source, e: &Entry, key: &str, expected: &str) -> crate::scene::SceneError {
    src.error(
        e.span.start,
        key,
        format!("`{key}` must be {expected}, found {}", kind_of(&e.value)),
    )
}

/// The numbers of an entry (one, or a named vector's), each finite and of
/// magnitude at most [`MAX_COORD`].
fn numbers(src: &Source, e: &Entry, key: &str) -> Result<super::names::Numbers> {
    let Some(v) = src.scopes.numbers(&src.files, e, key)? else {
        return Err(type_error(src, e, key, "a number"));
    };
    for &v in &v {
        if !v.is_finite() {
            return Err(src.error(
                e.span.start,
                key,
                format!("`{key}` must be finite, found {v}"),
            ));
        }
        if v.abs() > MAX_COORD {
            return Err(src.error(
                e.span.start,
                key,
                format!("`{key}` is too large: |{v:e}| > {MAX_COORD:e}"),
            ));
        }
    }
    Ok(v)
}

/// "no arguments", "one argument", "n arguments": what a node takes.
fn arguments(n: usize) -> String {
    match n {
        0 => "no arguments (write values as children, e.g. `radius 1`)".to_string(),
        1 => "one argument".to_string(),
        n => format!("{n} arguments"),
    }
}

/// The values of one node, by key, and the keys its decoder asked for.
///
/// A decoder states what a node accepts by reading it: every getter records
/// its key, and [`Fields::decode`] refuses, after the decoder has returned,
/// every key of the node that no getter asked for and every positional
/// argument no [`Fields::argument`] call read. So a node's key names are
/// written once, where they are read. The single-value getters refuse a key
/// written twice; [`Fields::all`], [`Fields::nodes`] and [`Fields::lines`]
/// read keys that may repeat.
pub struct Fields<'a> {
    pub src: &'a Source<'a>,
    pub node: &'a Node<'a>,
    /// The keys the decoder asked for, in the order first asked: the keys
    /// this node accepts, as listed in the "unknown key" error.
    asked: RefCell<SmallVec<[&'static str; 8]>>,
    /// How many leading positional arguments the decoder read.
    arguments_read: Cell<usize>,
}

impl<'a> Fields<'a> {
    /// Runs `decoder` on the values of `node`, then refuses what it left
    /// unread: keys it never asked for and surplus positional arguments.
    pub fn decode<T>(
        src: &'a Source<'a>,
        node: &'a Node<'a>,
        decoder: impl FnOnce(&Fields<'a>) -> Result<T>,
    ) -> Result<T> {
        let fields = Self::new(src, node);
        let value = decoder(&fields)?;
        fields.refuse_unread_arguments()?;
        fields.refuse_unasked_keys()?;
        Ok(value)
    }

    fn new(src: &'a Source<'a>, node: &'a Node<'a>) -> Self {
        Self {
            src,
            node,
            asked: RefCell::new(SmallVec::new()),
            arguments_read: Cell::new(0),
        }
    }

    /// The node's keyed values as written: properties, then children.
    fn written(&self) -> impl Iterator<Item = Field<'a>> {
        let node = self.node;
        let props = node.entries.iter().filter(|e| e.name().is_some());
        props
            .map(Field::Prop)
            .chain(node.children().iter().map(Field::Child))
    }

    pub fn kind(&self) -> &'a str {
        self.node.name()
    }

    fn ask(&self, key: &'static str) {
        let mut asked = self.asked.borrow_mut();
        if !asked.contains(&key) {
            asked.push(key);
        }
    }

    /// The first value written under `key`, without asking for it (for
    /// positions in errors).
    fn first(&self, key: &str) -> Option<Field<'a>> {
        self.written().find(|f| f.key() == key)
    }

    /// The value of a key that may be written once; a second one is an error.
    pub fn field(&self, key: &'static str) -> Result<Option<Field<'a>>> {
        self.ask(key);
        let mut written = self.written().filter(|f| f.key() == key);
        let first = written.next();
        if let Some(second) = written.next() {
            return Err(self.src.error(
                second.offset(),
                key,
                format!("`{key}` is given twice in `{}`", self.kind()),
            ));
        }
        Ok(first)
    }

    /// Whether a key that may be written once is given.
    pub fn has(&self, key: &'static str) -> Result<bool> {
        Ok(self.field(key)?.is_some())
    }

    /// Every value written under any of `keys`, which may repeat, in the
    /// order written (transform lines, whose order is their meaning).
    pub fn all(&self, keys: impl IntoIterator<Item = &'static str>) -> SmallVec<[Field<'a>; 8]> {
        let keys: SmallVec<[&'static str; 32]> = keys.into_iter().collect();
        for &key in &keys {
            self.ask(key);
        }
        self.written().filter(|f| keys.contains(&f.key())).collect()
    }

    /// As [`Fields::all`], for members that are nodes of their own (the
    /// operands of a composite, the contents of an object).
    pub fn nodes(&self, keys: impl IntoIterator<Item = &'static str>) -> Result<Vec<&'a Node<'a>>> {
        self.all(keys)
            .into_iter()
            .map(|field| field.node(self.src))
            .collect()
    }

    /// As [`Fields::all`] for the keys of `table`, each value with its
    /// key's row: lines whose meaning is looked up by key.
    pub fn lines<T: Copy>(&self, table: &[(&'static str, T)]) -> Vec<(Field<'a>, T)> {
        for &(key, _) in table {
            self.ask(key);
        }
        self.written()
            .filter_map(|field| {
                let &(_, row) = table.iter().find(|(key, _)| *key == field.key())?;
                Some((field, row))
            })
            .collect()
    }

    fn positional(&self) -> impl Iterator<Item = &'a Entry<'a>> {
        self.node.entries.iter().filter(|e| e.name().is_none())
    }

    /// The node's `i`-th positional argument as a string (names and paths).
    pub fn argument(&self, i: usize, what: &str) -> Result<&'a str> {
        let kind = self.kind();
        self.arguments_read
            .set(self.arguments_read.get().max(i + 1));
        let e = self.positional().nth(i).ok_or_else(|| {
            self.src.error(
                self.node.span.start,
                kind,
                format!(
                    "`{kind}` takes {}, found {} (the {what})",
                    arguments(i + 1),
                    self.positional().count()
                ),
            )
        })?;
        let s = e.value.as_string().ok_or_else(|| {
            type_error(self.src, e, kind, &format!("followed by a {what} string"))
        })?;
        if s.is_empty() {
            return Err(self.src.error(
                e.span.start,
                kind,
                format!("the {what} of `{kind}` is empty"),
            ));
        }
        Ok(s)
    }

    fn refuse_unread_arguments(&self) -> Result<()> {
        let read = self.arguments_read.get();
        let Some(surplus) = self.positional().nth(read) else {
            return Ok(());
        };
        let kind = self.kind();
        Err(self.src.error(
            surplus.span.start,
            kind,
            format!(
                "`{kind}` takes {}, found {}",
                arguments(read),
                self.positional().count()
            ),
        ))
    }

    fn refuse_unasked_keys(&self) -> Result<()> {
        let asked = self.asked.borrow();
        let Some(unknown) = self.written().find(|f| !asked.contains(&f.key())) else {
            return Ok(());
        };
        let (key, kind) = (unknown.key(), self.kind());
        let expected = if asked.is_empty() {
            format!("`{kind}` takes no keys")
        } else {
            let hint = crate::scene::error::did_you_mean(key, &asked)
                .map_or(String::new(), |k| format!("; did you mean `{k}`?"));
            format!("expected one of: {}{hint}", asked.join(", "))
        };
        Err(self.src.error(
            unknown.offset(),
            key,
            format!("unknown key `{key}` in `{kind}`; {expected}"),
        ))
    }

    /// An error about `key`, at its value if present, else at the node.
    pub fn error(&self, key: &str, message: impl Into<String>) -> crate::scene::SceneError {
        let at = self.first(key).map_or(self.node.span.start, |f| f.offset());
        self.src.error(at, key, message)
    }

    /// `Some(value)` or the "missing key" error.
    /// A written key that is a misspelling of the missing one is named
    /// (and pointed at): the missing key is reported before unknown keys.
    pub fn required<T>(&self, key: &str, v: Option<T>) -> Result<T> {
        v.ok_or_else(|| {
            let near = self
                .written()
                .find(|f| crate::scene::error::did_you_mean(f.key(), &[key]).is_some());
            match near {
                Some(f) => self.src.error(
                    f.offset(),
                    f.key(),
                    format!(
                        "`{}` needs `{key}`; found `{}`: did you mean `{key}`?",
                        self.kind(),
                        f.key()
                    ),
                ),
                None => self.src.error(
                    self.node.span.start,
                    key,
                    format!("`{}` needs `{key}`", self.kind()),
                ),
            }
        })
    }

    /// Checks a decoded value, with `what` completing "`key` must be ...".
    pub fn check(&self, key: &str, ok: bool, what: &str) -> Result<()> {
        if ok {
            Ok(())
        } else {
            Err(self.error(key, format!("`{key}` must be {what}")))
        }
    }

    pub fn number(&self, key: &'static str) -> Result<Option<f64>> {
        Ok(self.array::<1>(key)?.map(|[v]| v))
    }

    pub fn array<const N: usize>(&self, key: &'static str) -> Result<Option<[f64; N]>> {
        self.field(key)?
            .map(|f| f.array::<N>(self.src, key))
            .transpose()
    }

    pub fn vec3(&self, key: &'static str) -> Result<Option<DVec3>> {
        Ok(self.array::<3>(key)?.map(DVec3::from_array))
    }

    pub fn string(&self, key: &'static str) -> Result<Option<&'a str>> {
        self.field(key)?
            .map(|f| f.string(self.src, key))
            .transpose()
    }

    /// One or more strings (`key "a" "b" "c"`).
    pub fn strings(&self, key: &'static str) -> Result<Option<Vec<&'a str>>> {
        let Some(f) = self.field(key)? else {
            return Ok(None);
        };
        let entries = f.entries(self.src, key)?;
        if entries.is_empty() {
            return Err(self.error(key, format!("`{key}` needs at least one string")));
        }
        entries
            .iter()
            .map(|e| {
                e.value.as_string().ok_or_else(|| {
                    self.src
                        .error(e.span.start, key, format!("`{key}` takes strings"))
                })
            })
            .collect::<Result<Vec<_>>>()
            .map(Some)
    }

    pub fn boolean(&self, key: &'static str) -> Result<Option<bool>> {
        self.field(key)?
            .map(|f| f.boolean(self.src, key))
            .transpose()
    }

    pub fn integer(&self, key: &'static str, lo: u32, hi: u32) -> Result<Option<u32>> {
        self.field(key)?
            .map(|f| f.integer(self.src, key, lo, hi))
            .transpose()
    }

    /// A number that must be `>= 0`, or the default.
    pub fn non_negative(&self, key: &'static str, default: f64) -> Result<f64> {
        let v = self.number(key)?.unwrap_or(default);
        self.check(key, v >= 0.0, "non-negative")?;
        Ok(v)
    }

    /// A color: three non-negative numbers.
    pub fn color(&self, key: &'static str) -> Result<Option<DVec3>> {
        let c = self.vec3(key)?;
        if let Some(c) = c {
            self.check(
                key,
                c.min_element() >= 0.0,
                "a color with non-negative components",
            )?;
        }
        Ok(c)
    }

    /// A non-zero direction vector.
    pub fn direction(&self, key: &'static str) -> Result<Option<DVec3>> {
        let d = self.vec3(key)?;
        if let Some(d) = d {
            self.check(key, d.try_normalize().is_some(), "a non-zero vector")?;
        }
        Ok(d)
    }

    /// `params a=1 b=0.5 ...`: named numbers for the equation.
    pub fn params(&self) -> Result<std::collections::HashMap<String, f64>> {
        let f = self;
        let mut out = std::collections::HashMap::new();
        let Some(field) = f.field("params")? else {
            return Ok(out);
        };
        let Field::Child(node) = field else {
            return Err(f.error("params", "write `params a=1 b=2` as a child node"));
        };
        for e in &node.entries {
            let at = e.span.start;
            let Some(name) = e.name() else {
                return Err(f.src.error(
                    at,
                    "params",
                    "`params` takes named numbers, e.g. `params a=1 k=0.5`",
                ));
            };
            let valid = name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
                && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !valid {
                return Err(f.src.error(
                    at,
                    "params",
                    format!("`{name}` cannot be a parameter name"),
                ));
            }
            let v = match f.src.scopes.numbers(&f.src.files, e, "params")?.as_deref() {
                Some(&[v]) => v,
                _ => {
                    return Err(f.src.error(
                        at,
                        "params",
                        format!("parameter `{name}` must be a number"),
                    ))
                }
            };
            if !v.is_finite() || v.abs() > MAX_COORD {
                return Err(f.src.error(
                    at,
                    "params",
                    format!("parameter `{name}` must be finite and at most 1e30"),
                ));
            }
            if out.insert(name.to_string(), v).is_some() {
                return Err(f.src.error(
                    at,
                    "params",
                    format!("parameter `{name}` is given twice"),
                ));
            }
        }
        Ok(out)
    }

    /// Byte offset of the first character of the string value of `key`, so a
    /// parse error points into the equation (the entry itself when escapes make
    /// the source text differ from the value).
    pub fn string_start(&self, key: &str, value: &str) -> usize {
        let f = self;
        let Some(field) = f.first(key) else {
            return f.node.span.start;
        };
        let entry = match field {
            Field::Prop(e) => Some(e),
            Field::Child(n) => n.entries.first(),
        };
        let Some(e) = entry else {
            return field.offset();
        };
        super::names::string_start(&f.src.files, e, value)
    }

    /// `key x0 y0 z0 x1 y1 z1`: a box with min < max on every axis.
    pub fn aabb(&self, key: &'static str) -> Result<Option<crate::math::Aabb>> {
        let Some(v) = self.array::<6>(key)? else {
            return Ok(None);
        };
        let (lo, hi) = (DVec3::new(v[0], v[1], v[2]), DVec3::new(v[3], v[4], v[5]));
        self.check(
            key,
            lo.cmplt(hi).all(),
            "`min.x min.y min.z max.x max.y max.z` with min < max",
        )?;
        Ok(Some(crate::math::Aabb::new(lo, hi)))
    }
}
