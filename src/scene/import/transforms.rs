//! Instance transforms from a file (the `instance-file` node), one record
//! per instance, in one of three formats:
//!
//! - `f32x12`: raw little-endian f32, 12 per record (48 bytes), the affine
//!   map's three rows `m00 m01 m02 m03  m10 m11 m12 m13  m20 m21 m22 m23`
//!   (`m03 m13 m23` the translation), records back to back, no header; the
//!   file size must be a multiple of 48.
//! - `ply`: the `vertex` element of a PLY file (ascii, binary little- or
//!   big-endian), one record per vertex, its scalar properties named as the
//!   columns below; other properties and elements are ignored (point-cloud
//!   tools write normals and colours).
//! - `csv`: a header line naming the columns, then one line of numbers per
//!   record, comma-separated; blank lines and lines starting with `#` are
//!   skipped; an unknown column is an error.
//!
//! Columns (PLY properties, CSV headers) are either the twelve `m00` .. `m23`
//! as in `f32x12`, or a position `x y z` with an optional uniform `scale`
//! and an optional `rot_y` (degrees about +y): the record is then
//! `translate(x, y, z) * rotate_y(rot_y) * scale(scale)`.
//!
//! Every record is composed with the node's own transform (applied first),
//! rounded to the f32 record a run stores, and refused with its index (and,
//! in text, its line) when singular or not finite. Counts are checked
//! against the file's size and the caller's limit before anything is
//! allocated for them.

use std::io::{BufReader, Read};
use std::path::Path;

use glam::{DAffine3, DMat3, DVec3};

use crate::world::Affine32;

/// How a transform file is laid out (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransformFormat {
    F32x12,
    Ply,
    Csv,
}

impl TransformFormat {
    pub const NAMES: &'static [&'static str] = &["f32x12", "ply", "csv"];

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "f32x12" => Some(Self::F32x12),
            "ply" => Some(Self::Ply),
            "csv" => Some(Self::Csv),
            _ => None,
        }
    }

    /// The format a file's extension implies (`.bin`, `.ply`, `.csv`).
    pub fn from_extension(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "bin" => Some(Self::F32x12),
            "ply" => Some(Self::Ply),
            "csv" => Some(Self::Csv),
            _ => None,
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransformsError {
    #[error("cannot read it: {0}")]
    Io(String),
    #[error("its size, {0} bytes, is not a multiple of 48 (12 f32 per record)")]
    Size(u64),
    #[error("it holds {count} records; at most {max}")]
    Count { count: u64, max: usize },
    #[error("line {line}: {what}")]
    Header { line: usize, what: String },
    #[error("record {index}{}: {what}", line.map_or(String::new(), |l| format!(" (line {l})")))]
    Record {
        index: usize,
        line: Option<usize>,
        what: String,
    },
}

type Result<T> = std::result::Result<T, TransformsError>;

/// The file's records, each after `base`; at most `max` of them.
pub fn read(
    path: &Path,
    format: TransformFormat,
    base: &DAffine3,
    max: usize,
) -> Result<Vec<Affine32>> {
    let io = |e: std::io::Error| TransformsError::Io(e.to_string());
    let file = std::fs::File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(TransformsError::Io("not a regular file".into()));
    }
    let size = meta.len();
    let place = |index: usize, line: Option<usize>, record: DAffine3| {
        let a = Affine32::from_affine(&(record * *base));
        match a.checked_transform() {
            Some(_) => Ok(a),
            None => Err(TransformsError::Record {
                index,
                line,
                what: "the transform is singular or not finite".into(),
            }),
        }
    };
    match format {
        TransformFormat::F32x12 => {
            if !size.is_multiple_of(48) {
                return Err(TransformsError::Size(size));
            }
            let count = size / 48;
            check_count(count, max)?;
            let mut reader = BufReader::with_capacity(1 << 16, file);
            let mut out = Vec::with_capacity(count as usize);
            let mut buf = [0u8; 48];
            for index in 0..count as usize {
                reader.read_exact(&mut buf).map_err(io)?;
                let v: [f64; 12] = std::array::from_fn(|i| {
                    f64::from(f32::from_le_bytes(
                        buf[4 * i..4 * i + 4].try_into().unwrap(),
                    ))
                });
                out.push(place(index, None, from_rows(&v))?);
            }
            Ok(out)
        }
        TransformFormat::Ply | TransformFormat::Csv => {
            let mut bytes = Vec::with_capacity(size as usize);
            file.take(size).read_to_end(&mut bytes).map_err(io)?;
            let mut out = Vec::new();
            let mut push = |index: usize, line: Option<usize>, record: DAffine3| {
                out.push(place(index, line, record)?);
                Ok(())
            };
            if format == TransformFormat::Ply {
                ply(&bytes, max, &mut push)?;
            } else {
                csv(&bytes, max, &mut push)?;
            }
            Ok(out)
        }
    }
}

fn check_count(count: u64, max: usize) -> Result<()> {
    if count > max as u64 {
        return Err(TransformsError::Count { count, max });
    }
    Ok(())
}

/// The affine map of three rows of four.
fn from_rows(v: &[f64; 12]) -> DAffine3 {
    DAffine3 {
        matrix3: DMat3::from_cols(
            DVec3::new(v[0], v[4], v[8]),
            DVec3::new(v[1], v[5], v[9]),
            DVec3::new(v[2], v[6], v[10]),
        ),
        translation: DVec3::new(v[3], v[7], v[11]),
    }
}

const MATRIX: [&str; 12] = [
    "m00", "m01", "m02", "m03", "m10", "m11", "m12", "m13", "m20", "m21", "m22", "m23",
];
const POSITION: [&str; 3] = ["x", "y", "z"];
const OPTIONAL: [&str; 2] = ["scale", "rot_y"];

/// Where each column a record is made of sits among a record's values.
enum Columns {
    Matrix([usize; 12]),
    Trs {
        position: [usize; 3],
        scale: Option<usize>,
        rot_y: Option<usize>,
    },
}

impl Columns {
    /// The layout of named values; `Err` says what is missing or mixed.
    fn new(names: &[&str]) -> std::result::Result<Self, String> {
        let at = |n: &str| names.iter().position(|m| *m == n);
        let has_matrix = MATRIX.iter().any(|n| at(n).is_some());
        let has_trs = POSITION.iter().chain(&OPTIONAL).any(|n| at(n).is_some());
        let missing = |set: &[&'static str]| -> Vec<&'static str> {
            set.iter().copied().filter(|n| at(n).is_none()).collect()
        };
        match (has_matrix, has_trs) {
            (true, true) => Err(
                "give either the matrix columns m00..m23 or x, y, z [scale, rot_y], not both"
                    .into(),
            ),
            (true, false) => {
                let m = missing(&MATRIX);
                if !m.is_empty() {
                    return Err(format!("matrix columns missing: {}", m.join(", ")));
                }
                Ok(Columns::Matrix(MATRIX.map(|n| at(n).unwrap())))
            }
            (false, _) => {
                let m = missing(&POSITION);
                if !m.is_empty() {
                    return Err(format!(
                        "columns missing: {} (expected x, y, z [scale, rot_y] or m00..m23)",
                        m.join(", ")
                    ));
                }
                Ok(Columns::Trs {
                    position: POSITION.map(|n| at(n).unwrap()),
                    scale: at("scale"),
                    rot_y: at("rot_y"),
                })
            }
        }
    }

    fn record(&self, v: &[f64]) -> DAffine3 {
        match self {
            Columns::Matrix(ix) => from_rows(&ix.map(|i| v[i])),
            Columns::Trs {
                position,
                scale,
                rot_y,
            } => {
                let s = scale.map_or(1.0, |i| v[i]);
                let deg = rot_y.map_or(0.0, |i| v[i]);
                DAffine3::from_translation(DVec3::from_array(position.map(|i| v[i])))
                    * DAffine3::from_rotation_y(deg.to_radians())
                    * DAffine3::from_scale(DVec3::splat(s))
            }
        }
    }
}

type Push<'a> = dyn FnMut(usize, Option<usize>, DAffine3) -> Result<()> + 'a;

fn csv(bytes: &[u8], max: usize, push: &mut Push) -> Result<()> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        TransformsError::Header {
            line,
            what: "not UTF-8 text".into(),
        }
    })?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines.next().ok_or(TransformsError::Header {
        line: 1,
        what: "no header line naming the columns".into(),
    })?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let header_error = |what: String| TransformsError::Header {
        line: header_line,
        what,
    };
    for (i, n) in names.iter().enumerate() {
        if !MATRIX.contains(n) && !POSITION.contains(n) && !OPTIONAL.contains(n) {
            return Err(header_error(format!(
                "unknown column `{n}`; expected x, y, z, scale, rot_y or m00..m23"
            )));
        }
        if names[..i].contains(n) {
            return Err(header_error(format!("column `{n}` is given twice")));
        }
    }
    let columns = Columns::new(&names).map_err(header_error)?;
    let mut values = vec![0.0; names.len()];
    for (index, (line, l)) in lines.enumerate() {
        let bad = |what: String| TransformsError::Record {
            index,
            line: Some(line),
            what,
        };
        if index >= max {
            return Err(bad(format!("more than {max} records")));
        }
        let fields: Vec<&str> = l.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(bad(format!(
                "{} values for {} columns",
                fields.len(),
                names.len()
            )));
        }
        for ((v, s), name) in values.iter_mut().zip(&fields).zip(&names) {
            *v = s
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("`{name}` is `{s}`, not a finite number")))?;
        }
        push(index, Some(line), columns.record(&values))?;
    }
    Ok(())
}

/// A PLY property's scalar type.
#[derive(Clone, Copy)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    /// The value of `b` (exactly `size` bytes).
    fn read(self, b: &[u8], little: bool) -> f64 {
        macro_rules! num {
            ($t:ty) => {{
                let a = b.try_into().unwrap();
                f64::from(if little {
                    <$t>::from_le_bytes(a)
                } else {
                    <$t>::from_be_bytes(a)
                })
            }};
        }
        match self {
            Scalar::I8 => f64::from(b[0] as i8),
            Scalar::U8 => f64::from(b[0]),
            Scalar::I16 => num!(i16),
            Scalar::U16 => num!(u16),
            Scalar::I32 => num!(i32),
            Scalar::U32 => num!(u32),
            Scalar::F32 => num!(f32),
            Scalar::F64 => num!(f64),
        }
    }
}

/// A PLY element of the header: its count and properties (`None`: a list).
struct Element<'a> {
    name: &'a str,
    count: u64,
    properties: Vec<(&'a str, Option<Scalar>)>,
}

fn ply(bytes: &[u8], max: usize, push: &mut Push) -> Result<()> {
    const END: &[u8] = b"end_header";
    let header_end =
        bytes
            .windows(END.len())
            .position(|w| w == END)
            .ok_or(TransformsError::Header {
                line: 1,
                what: "no `end_header`: not a PLY file".into(),
            })?;
    let body_start = bytes[header_end..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |i| header_end + i + 1);
    let header =
        std::str::from_utf8(&bytes[..header_end]).map_err(|_| TransformsError::Header {
            line: 1,
            what: "the header is not text".into(),
        })?;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    for (i, l) in header.lines().enumerate() {
        let line = i + 1;
        let bad = |what: String| TransformsError::Header { line, what };
        let words: Vec<&str> = l.split_whitespace().collect();
        match words.as_slice() {
            ["ply"] if line == 1 => {}
            _ if line == 1 => return Err(bad("the file does not start with `ply`".into())),
            [] | ["comment", ..] | ["obj_info", ..] => {}
            ["format", f, "1.0"] => {
                format = Some(match *f {
                    "ascii" => None,
                    "binary_little_endian" => Some(true),
                    "binary_big_endian" => Some(false),
                    other => return Err(bad(format!("unknown PLY format `{other}`"))),
                })
            }
            ["element", name, count] => elements.push(Element {
                name,
                count: count
                    .parse()
                    .map_err(|_| bad(format!("element count `{count}` is not a number")))?,
                properties: Vec::new(),
            }),
            ["property", "list", _, _, name] | ["property", _, name] => {
                let e = elements
                    .last_mut()
                    .ok_or_else(|| bad("a property before any element".into()))?;
                let scalar = match words[1] {
                    "list" => None,
                    t => Some(
                        Scalar::from_name(t)
                            .ok_or_else(|| bad(format!("unknown property type `{t}`")))?,
                    ),
                };
                e.properties.push((name, scalar));
            }
            _ => return Err(bad(format!("cannot read the header line `{l}`"))),
        }
    }
    let format = format.ok_or(TransformsError::Header {
        line: 2,
        what: "no `format` line".into(),
    })?;
    let v = elements
        .iter()
        .position(|e| e.name == "vertex")
        .ok_or(TransformsError::Header {
            line: 1,
            what: "no `vertex` element".into(),
        })?;
    let vertex = &elements[v];
    let mut names = Vec::new();
    for (name, scalar) in &vertex.properties {
        if scalar.is_none()
            && (MATRIX.contains(name) || POSITION.contains(name) || OPTIONAL.contains(name))
        {
            return Err(TransformsError::Header {
                line: 1,
                what: format!("vertex property `{name}` is a list"),
            });
        }
        names.push(*name);
    }
    let columns = Columns::new(&names).map_err(|what| TransformsError::Header { line: 1, what })?;
    let body = &bytes[body_start..];
    check_count(vertex.count, max)?;
    let count = vertex.count as usize;
    let mut values = vec![0.0; names.len()];
    match format {
        None => {
            // ascii: the elements before `vertex` take one line per item.
            let header_lines = header.lines().count() + 1;
            let skip: u64 = elements[..v].iter().map(|e| e.count).sum();
            let mut lines = std::str::from_utf8(body)
                .map_err(|_| TransformsError::Header {
                    line: header_lines,
                    what: "the ascii body is not text".into(),
                })?
                .lines()
                .enumerate()
                .map(|(i, l)| (header_lines + i + 1, l))
                .filter(|(_, l)| !l.trim().is_empty());
            for _ in 0..skip {
                lines.next();
            }
            for index in 0..count {
                let (line, l) = lines.next().ok_or(TransformsError::Record {
                    index,
                    line: None,
                    what: format!("the file ends before vertex {index} of {count}"),
                })?;
                let bad = |what: String| TransformsError::Record {
                    index,
                    line: Some(line),
                    what,
                };
                let words: Vec<&str> = l.split_whitespace().collect();
                if words.len() < names.len() {
                    return Err(bad(format!(
                        "{} values for {} properties",
                        words.len(),
                        names.len()
                    )));
                }
                for ((v, w), (name, scalar)) in
                    values.iter_mut().zip(&words).zip(&vertex.properties)
                {
                    if scalar.is_none() {
                        return Err(bad(format!(
                            "list property `{name}` in ascii vertices is not supported"
                        )));
                    }
                    *v = w
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| bad(format!("`{name}` is `{w}`, not a finite number")))?;
                }
                push(index, Some(line), columns.record(&values))?;
            }
        }
        Some(little) => {
            // binary: every element before `vertex` must have a fixed size.
            let mut offset: u128 = 0;
            for e in &elements[..v] {
                let mut size = 0u128;
                for (name, scalar) in &e.properties {
                    size += scalar.ok_or_else(|| TransformsError::Header {
                        line: 1,
                        what: format!(
                            "element `{}` before `vertex` has list property `{name}` (not supported in binary)",
                            e.name
                        ),
                    })?
                    .size() as u128;
                }
                offset += size * e.count as u128;
            }
            let mut stride = 0usize;
            for (name, scalar) in &vertex.properties {
                stride += scalar
                    .ok_or_else(|| TransformsError::Header {
                        line: 1,
                        what: format!("binary vertex list property `{name}` is not supported"),
                    })?
                    .size();
            }
            let need = offset + stride as u128 * count as u128;
            if need > body.len() as u128 {
                return Err(TransformsError::Header {
                    line: 1,
                    what: format!(
                        "the header asks for {need} bytes of data; the file has {}",
                        body.len()
                    ),
                });
            }
            let mut at = offset as usize;
            for index in 0..count {
                for (v, (_, scalar)) in values.iter_mut().zip(&vertex.properties) {
                    let s = scalar.expect("checked above");
                    *v = s.read(&body[at..at + s.size()], little);
                    at += s.size();
                }
                push(index, None, columns.record(&values))?;
            }
        }
    }
    Ok(())
}
