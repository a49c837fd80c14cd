//! Adds Embree's library directory (found or provisioned by
//! `crates/embree4-sys/build.rs`, published as `DEP_EMBREE4_RPATH`) as an rpath
//! of every binary, test and bench of this crate, so they run without
//! `LD_LIBRARY_PATH`.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var_os("CARGO_FEATURE_EMBREE").is_some() {
        if let Ok(dir) = std::env::var("DEP_EMBREE4_RPATH") {
            println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
        }
    }
}
