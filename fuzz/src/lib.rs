//! Fuzz targets of rootray and a structure-aware scene generator.
//!
//! Each target takes bytes and must return without a panic, an abort, a
//! stack overflow or unbounded time or memory, whatever the bytes. The same
//! functions are driven by libFuzzer (`fuzz_targets/`, cargo-fuzz on
//! nightly) and by the stable harness (`src/bin/harness.rs`), which feeds them
//! the generator's scenes and mutations of the shipped files.

pub mod gen;
pub mod targets;
