//! `instance-file "object" { file "trees.bin"; format "f32x12"|"ply"|"csv";
//! <transform lines>; material "m" }`: one instance of the object per record
//! of a transform file ([`crate::scene::import::transforms`] describes the
//! formats), each record after the node's transform lines, as
//! `instance-array` places its elements. The path is relative to the scene
//! file; `format` may be left out for a `.bin`, `.ply` or `.csv` file.

use crate::scene::import::transforms::{self, TransformFormat};
use crate::scene::kdl::Node;

use super::instance::{decode_bulk, ArrayDesc};
use super::materials::Materials;
use super::source::Source;
use super::{Result, MAX_INSTANCES};

pub fn decode<'a>(
    src: &'a Source<'a>,
    materials: &Materials,
    node: &'a Node<'a>,
) -> Result<ArrayDesc<'a>> {
    decode_bulk(src, materials, node, |f, base| {
        let rel = f.required("file", f.string("file")?)?;
        let dir = src.dir_at(node.span.start);
        let path = dir.join(rel);
        let format = match f.string("format")? {
            Some(name) => TransformFormat::from_name(name).ok_or_else(|| {
                f.error(
                    "format",
                    format!(
                        "unknown format `{name}`; expected one of: {}",
                        TransformFormat::NAMES.join(", ")
                    ),
                )
            })?,
            None => TransformFormat::from_extension(&path).ok_or_else(|| {
                f.error(
                    "format",
                    format!(
                        "`{rel}` has no .bin, .ply or .csv extension: give `format` ({})",
                        TransformFormat::NAMES.join(", ")
                    ),
                )
            })?,
        };
        transforms::read(&path, format, &base.m, MAX_INSTANCES)
            .map_err(|e| f.error("file", format!("`{}`: {e}", path.display())))
    })
}
