//! Typed reading of KDL values, with the checks every scene number needs.
//!
//! The one syntax rule of the format: a value is written either as a child
//! node whose arguments are the value (`center 0 1 0`, `radius 1`) or, for
//! single numbers, strings and booleans, as a property of the node
//! (`radius=1`). Vectors and colors are always child nodes. [`Field`] is one
//! such value wherever it was written, and [`Fields`] is the set of values of a
//! node whose keys are known: it refuses unknown, repeated and (on request)
//! missing keys, so every decoder gets those errors for free.

use kdl::{KdlEntry, KdlNode, KdlValue};

use super::source::Source;
use super::Result;
use crate::math::DVec3;

/// Largest coordinate magnitude accepted anywhere: far beyond any real scene,
/// and small enough that squares and products stay finite in f64.
pub const MAX_COORD: f64 = 1e30;

/// A value as written: a property `key=value` or a child node `key v1 v2 ..`.
#[derive(Clone, Copy)]
pub enum Field<'a> {
    Prop(&'a KdlEntry),
    Child(&'a KdlNode),
}

impl<'a> Field<'a> {
    pub fn offset(&self) -> usize {
        match self {
            Field::Prop(e) => e.span().offset(),
            Field::Child(n) => n.span().offset(),
        }
    }

    /// The value's entries. A child node used as a value must be plain
    /// arguments: no properties, no children.
    pub fn entries(&self, src: &Source, key: &str) -> Result<Vec<&'a KdlEntry>> {
        match self {
            Field::Prop(e) => Ok(vec![*e]),
            Field::Child(n) => {
                if let Some(p) = n.entries().iter().find(|e| e.name().is_some()) {
                    return Err(src.error(
                        p.span().offset(),
                        key,
                        format!("`{key}` takes plain arguments, not properties"),
                    ));
                }
                if n.children().is_some() {
                    return Err(src.error(
                        n.span().offset(),
                        key,
                        format!("`{key}` takes arguments, not a `{{ }}` block"),
                    ));
                }
                Ok(n.entries().iter().collect())
            }
        }
    }

    /// Any count of numbers, each finite and within [`MAX_COORD`].
    pub fn numbers(&self, src: &Source, key: &str) -> Result<Vec<f64>> {
        self.entries(src, key)?
            .into_iter()
            .map(|e| number(src, e, key))
            .collect()
    }

    /// Exactly `N` numbers.
    pub fn array<const N: usize>(&self, src: &Source, key: &str) -> Result<[f64; N]> {
        let v = self.numbers(src, key)?;
        v.as_slice().try_into().map_err(|_| {
            let noun = if N == 1 { "number" } else { "numbers" };
            src.error(
                self.offset(),
                key,
                format!("`{key}` takes {N} {noun}, found {}", v.len()),
            )
        })
    }

    fn single(&self, src: &Source, key: &str) -> Result<&'a KdlEntry> {
        let entries = self.entries(src, key)?;
        match entries.as_slice() {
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
        e.value()
            .as_string()
            .ok_or_else(|| type_error(src, e, key, "a string"))
    }

    pub fn boolean(&self, src: &Source, key: &str) -> Result<bool> {
        let e = self.single(src, key)?;
        e.value()
            .as_bool()
            .ok_or_else(|| type_error(src, e, key, "#true or #false"))
    }

    /// An integer in `lo..=hi`.
    pub fn integer(&self, src: &Source, key: &str, lo: u32, hi: u32) -> Result<u32> {
        let e = self.single(src, key)?;
        let v = e
            .value()
            .as_integer()
            .ok_or_else(|| type_error(src, e, key, "an integer"))?;
        if v < lo as i128 || v > hi as i128 {
            return Err(src.error(
                e.span().offset(),
                key,
                format!("`{key}` must be in {lo}..={hi}, found {v}"),
            ));
        }
        Ok(v as u32)
    }
}

fn kind_of(v: &KdlValue) -> &'static str {
    match v {
        KdlValue::String(_) => "a string",
        KdlValue::Integer(_) | KdlValue::Float(_) => "a number",
        KdlValue::Bool(_) => "a boolean",
        KdlValue::Null => "#null",
    }
}

fn type_error(src: &Source, e: &KdlEntry, key: &str, expected: &str) -> crate::scene::SceneError {
    src.error(
        e.span().offset(),
        key,
        format!("`{key}` must be {expected}, found {}", kind_of(e.value())),
    )
}

/// A finite number of magnitude at most [`MAX_COORD`].
fn number(src: &Source, e: &KdlEntry, key: &str) -> Result<f64> {
    let v = match e.value() {
        KdlValue::Integer(i) => *i as f64,
        KdlValue::Float(f) => *f,
        _ => return Err(type_error(src, e, key, "a number")),
    };
    if !v.is_finite() {
        return Err(src.error(
            e.span().offset(),
            key,
            format!("`{key}` must be finite, found {v}"),
        ));
    }
    if v.abs() > MAX_COORD {
        return Err(src.error(
            e.span().offset(),
            key,
            format!("`{key}` is too large: |{v:e}| > {MAX_COORD:e}"),
        ));
    }
    Ok(v)
}

/// The values of one node, by key.
pub struct Fields<'a> {
    pub src: &'a Source<'a>,
    pub node: &'a KdlNode,
    found: Vec<(&'a str, Field<'a>)>,
}

impl<'a> Fields<'a> {
    /// The node's values; `arity` is how many leading positional arguments
    /// the node itself takes (a name or a path), which [`Fields::argument`]
    /// reads.
    pub fn new(
        src: &'a Source<'a>,
        node: &'a KdlNode,
        keys: &[&str],
        arity: usize,
    ) -> Result<Self> {
        Self::new_repeatable(src, node, keys, arity, &[])
    }

    /// As [`Fields::new`], but keys in `repeatable` may occur more than once
    /// (their caller reads them in order from the node; `get` gives the first).
    pub fn new_repeatable(
        src: &'a Source<'a>,
        node: &'a KdlNode,
        keys: &[&str],
        arity: usize,
        repeatable: &[&str],
    ) -> Result<Self> {
        let kind = node.name().value();
        let expected = || {
            if keys.is_empty() {
                format!("`{kind}` takes no keys")
            } else {
                format!("expected one of: {}", keys.join(", "))
            }
        };
        let positional: Vec<&KdlEntry> = node
            .entries()
            .iter()
            .filter(|e| e.name().is_none())
            .collect();
        if positional.len() != arity {
            let at = positional
                .get(arity)
                .map_or(node.span().offset(), |e| e.span().offset());
            let wanted = match arity {
                0 => "no arguments (write values as children, e.g. `radius 1`)".to_string(),
                1 => "one argument".to_string(),
                n => format!("{n} arguments"),
            };
            return Err(src.error(
                at,
                kind,
                format!("`{kind}` takes {wanted}, found {}", positional.len()),
            ));
        }
        let mut found: Vec<(&str, Field)> = Vec::new();
        let props = node
            .entries()
            .iter()
            .filter_map(|e| e.name().map(|n| (n.value(), Field::Prop(e))));
        let children = node
            .children()
            .into_iter()
            .flat_map(|d| d.nodes())
            .map(|c| (c.name().value(), Field::Child(c)));
        for (key, field) in props.chain(children) {
            if !keys.contains(&key) {
                return Err(src.error(
                    field.offset(),
                    key,
                    format!("unknown key `{key}` in `{kind}`; {}", expected()),
                ));
            }
            if !repeatable.contains(&key) && found.iter().any(|(k, _)| *k == key) {
                return Err(src.error(
                    field.offset(),
                    key,
                    format!("`{key}` is given twice in `{kind}`"),
                ));
            }
            found.push((key, field));
        }
        Ok(Self { src, node, found })
    }

    pub fn kind(&self) -> &'a str {
        self.node.name().value()
    }

    pub fn get(&self, key: &str) -> Option<Field<'a>> {
        self.found.iter().find(|(k, _)| *k == key).map(|(_, f)| *f)
    }

    /// The node's `i`-th positional argument as a string (names and paths).
    pub fn argument(&self, i: usize, what: &str) -> Result<&'a str> {
        let kind = self.kind();
        let e = self
            .node
            .entries()
            .iter()
            .filter(|e| e.name().is_none())
            .nth(i)
            .ok_or_else(|| {
                self.src.error(
                    self.node.span().offset(),
                    kind,
                    format!("`{kind}` needs a {what}"),
                )
            })?;
        let s = e.value().as_string().ok_or_else(|| {
            type_error(self.src, e, kind, &format!("followed by a {what} string"))
        })?;
        if s.is_empty() {
            return Err(self.src.error(
                e.span().offset(),
                kind,
                format!("the {what} of `{kind}` is empty"),
            ));
        }
        Ok(s)
    }

    /// An error about `key`, at its value if present, else at the node.
    pub fn error(&self, key: &str, message: impl Into<String>) -> crate::scene::SceneError {
        let at = self
            .get(key)
            .map_or(self.node.span().offset(), |f| f.offset());
        self.src.error(at, key, message)
    }

    /// `Some(value)` or the "missing key" error.
    pub fn required<T>(&self, key: &str, v: Option<T>) -> Result<T> {
        v.ok_or_else(|| {
            self.src.error(
                self.node.span().offset(),
                key,
                format!("`{}` needs `{key}`", self.kind()),
            )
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

    pub fn number(&self, key: &str) -> Result<Option<f64>> {
        Ok(self.array::<1>(key)?.map(|[v]| v))
    }

    pub fn array<const N: usize>(&self, key: &str) -> Result<Option<[f64; N]>> {
        self.get(key)
            .map(|f| f.array::<N>(self.src, key))
            .transpose()
    }

    pub fn vec3(&self, key: &str) -> Result<Option<DVec3>> {
        Ok(self.array::<3>(key)?.map(DVec3::from_array))
    }

    pub fn string(&self, key: &str) -> Result<Option<&'a str>> {
        self.get(key).map(|f| f.string(self.src, key)).transpose()
    }

    pub fn boolean(&self, key: &str) -> Result<Option<bool>> {
        self.get(key).map(|f| f.boolean(self.src, key)).transpose()
    }

    pub fn integer(&self, key: &str, lo: u32, hi: u32) -> Result<Option<u32>> {
        self.get(key)
            .map(|f| f.integer(self.src, key, lo, hi))
            .transpose()
    }

    /// A number that must be `>= 0`, or the default.
    pub fn non_negative(&self, key: &str, default: f64) -> Result<f64> {
        let v = self.number(key)?.unwrap_or(default);
        self.check(key, v >= 0.0, "non-negative")?;
        Ok(v)
    }

    /// A color: three non-negative numbers.
    pub fn color(&self, key: &str) -> Result<Option<DVec3>> {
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
    pub fn direction(&self, key: &str) -> Result<Option<DVec3>> {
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
        let Some(field) = f.get("params") else {
            return Ok(out);
        };
        let Field::Child(node) = field else {
            return Err(f.error("params", "write `params a=1 b=2` as a child node"));
        };
        for e in node.entries() {
            let at = e.span().offset();
            let Some(name) = e.name() else {
                return Err(f.src.error(
                    at,
                    "params",
                    "`params` takes named numbers, e.g. `params a=1 k=0.5`",
                ));
            };
            let name = name.value();
            let valid = name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
                && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !valid {
                return Err(f.src.error(
                    at,
                    "params",
                    format!("`{name}` cannot be a parameter name"),
                ));
            }
            let v = match e.value() {
                KdlValue::Integer(i) => *i as f64,
                KdlValue::Float(v) => *v,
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
        let Some(field) = f.get(key) else {
            return f.node.span().offset();
        };
        let entry = match field {
            Field::Prop(e) => Some(e),
            Field::Child(n) => n.entries().first(),
        };
        let Some(e) = entry else {
            return field.offset();
        };
        let (start, len) = (e.span().offset(), e.span().len());
        let text = f.src.text.get(start..start + len).unwrap_or("");
        match text.find(value) {
            Some(i) if !value.is_empty() => start + i,
            _ => start,
        }
    }

    /// `key x0 y0 z0 x1 y1 z1`: a box with min < max on every axis.
    pub fn aabb(&self, key: &str) -> Result<Option<crate::math::Aabb>> {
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
