//! A reader of KDL v2 documents (<https://kdl.dev>), the syntax of scene
//! files: strict (what the KDL v2 grammar refuses, it refuses), fast, and
//! keeping only what a reader needs: node names, entries, children and the
//! byte span of each node and entry. Comments, whitespace and type
//! annotations are read and dropped; names and strings borrow the text
//! unless escapes or dedenting changed them.
//!
//! `tests/kdl_differential.rs` holds it against the `kdl` crate, the
//! reference implementation, on every shipped scene, a corpus of tricky
//! snippets and thousands of mutants, and lists where that crate departs
//! from the grammar (we follow the grammar).
//!
//! Layout: [`ast`] (the document), [`parser`] (nodes, entries, children
//! blocks, slashdash), [`values`] (strings, numbers and keywords by their
//! first character), [`strings`], [`numbers`], [`space`] (whitespace and
//! comments), [`chars`] (character classes), [`cursor`] (positions and
//! errors).

mod ast;
mod chars;
mod cursor;
mod numbers;
mod parser;
mod space;
mod strings;
mod values;

pub use ast::{Document, Entry, Node, Span, Value};
pub use cursor::SyntaxError;
pub use parser::parse;
