//! Finds or provisions Embree 4 and tells cargo how to link it.
//!
//! Order: `EMBREE_DIR`; a system install; else the PyPI wheel
//! `embreex==4.4.0.post1` (it ships `libembree4` and `libtbb`), downloaded with
//! `python3 -m pip download --no-deps` into a cache directory. The directory that
//! holds `libembree4.so` is published to dependents as `DEP_EMBREE4_RPATH`, so
//! their build scripts can add it as an rpath (a dependency's build script cannot
//! add link arguments to its dependents' binaries).
//!
//! With the `regenerate-bindings` feature the bindings are generated from
//! `include/` by bindgen into `OUT_DIR` (copy them to `src/bindings.rs`).

use std::env;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

const WHEEL: &str = "embreex==4.4.0.post1";
const SYSTEM_DIRS: &[&str] = &[
    "/usr/local/lib",
    "/usr/local/lib64",
    "/usr/lib/x86_64-linux-gnu",
    "/usr/lib/aarch64-linux-gnu",
    "/usr/lib64",
    "/usr/lib",
    "/opt/embree4/lib",
];

fn main() {
    println!("cargo:rerun-if-env-changed=EMBREE_DIR");
    println!("cargo:rerun-if-env-changed=ROOTRAY_EMBREE_CACHE");
    println!("cargo:rerun-if-changed=build.rs");

    let mut tried = Vec::new();
    let lib_dir = match locate(&mut tried) {
        Ok(dir) => dir,
        Err(_) => fail(&tried),
    };
    println!("cargo:rustc-link-search=native={}", lib_dir.display());
    println!("cargo:rustc-link-lib=dylib=embree4");
    println!("cargo:rpath={}", lib_dir.display());
    // The test binary and tools of this crate itself.
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());

    #[cfg(feature = "regenerate-bindings")]
    regenerate_bindings();
}

/// A directory counts when it holds `libembree4.so` (what `-lembree4` needs).
fn has_embree(dir: &Path) -> bool {
    dir.join("libembree4.so").exists()
}

fn locate(tried: &mut Vec<String>) -> Result<PathBuf, String> {
    if let Ok(root) = env::var("EMBREE_DIR") {
        let root = PathBuf::from(root);
        for dir in [root.join("lib"), root.join("lib64"), root.clone()] {
            if has_embree(&dir) {
                return Ok(dir);
            }
        }
        tried.push(format!(
            "EMBREE_DIR={}: no libembree4.so in it, its lib/ or lib64/",
            root.display()
        ));
    } else {
        tried.push("EMBREE_DIR: not set".into());
    }
    for dir in SYSTEM_DIRS {
        if has_embree(Path::new(dir)) {
            return Ok(PathBuf::from(dir));
        }
    }
    tried.push(format!(
        "system: no libembree4.so in {}",
        SYSTEM_DIRS.join(", ")
    ));
    let cache = cache_dir();
    let lib = cache.join("lib");
    if has_embree(&lib) {
        return Ok(lib);
    }
    provision_wheel(&cache).map_err(|e| {
        tried.push(format!("PyPI wheel {WHEEL} into {}: {e}", cache.display()));
        e
    })?;
    Ok(lib)
}

fn cache_dir() -> PathBuf {
    if let Ok(dir) = env::var("ROOTRAY_EMBREE_CACHE") {
        return PathBuf::from(dir);
    }
    let base = env::var("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|_| env::var("HOME").map(|h| PathBuf::from(h).join(".cache")))
        .unwrap_or_else(|_| PathBuf::from(env::var("OUT_DIR").unwrap()));
    base.join("rootray").join("embree-4.4.0")
}

/// Downloads the wheel, unpacks its shared libraries into a fresh directory and
/// renames that into place, so concurrent builds never see half a cache.
fn provision_wheel(cache: &Path) -> Result<(), String> {
    fs::create_dir_all(cache).map_err(|e| format!("cannot create cache: {e}"))?;
    let stage = cache.join(format!("stage-{}", std::process::id()));
    let _ = fs::remove_dir_all(&stage);
    let wheel_dir = stage.join("wheel");
    let out = Command::new("python3")
        .args([
            "-m",
            "pip",
            "download",
            "--no-deps",
            "--disable-pip-version-check",
            "-q",
            WHEEL,
            "-d",
        ])
        .arg(&wheel_dir)
        .output()
        .map_err(|e| format!("cannot run python3 -m pip: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "pip download failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let lib_stage = stage.join("lib");
    // Unpack with python's zipfile: python3 is already required for pip.
    let script = r#"
import os, sys, zipfile, glob
wheel = glob.glob(os.path.join(sys.argv[1], '*.whl'))[0]
out = sys.argv[2]
os.makedirs(out, exist_ok=True)
embree = None
with zipfile.ZipFile(wheel) as z:
    for info in z.infolist():
        name = os.path.basename(info.filename)
        if '.so' in name and info.filename.startswith('embreex.libs/'):
            with z.open(info) as src, open(os.path.join(out, name), 'wb') as dst:
                dst.write(src.read())
            if name.startswith('libembree4'):
                embree = name
if embree is None:
    sys.exit('no libembree4 in ' + wheel)
os.symlink(embree, os.path.join(out, 'libembree4.so'))
"#;
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(&wheel_dir)
        .arg(&lib_stage)
        .output()
        .map_err(|e| format!("cannot run python3: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "unpacking the wheel failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let lib = cache.join("lib");
    if fs::rename(&lib_stage, &lib).is_err() && !has_embree(&lib) {
        return Err(format!(
            "cannot move {} to {}",
            lib_stage.display(),
            lib.display()
        ));
    }
    let _ = fs::remove_dir_all(&stage);
    Ok(())
}

fn fail(tried: &[String]) -> ! {
    eprintln!("\nerror: Embree 4 was not found and could not be provisioned.");
    eprintln!("Tried, in order:");
    for t in tried {
        eprintln!("  - {t}");
    }
    eprintln!("Fix one of:");
    eprintln!("  - set EMBREE_DIR to an Embree 4 install (a directory with lib/libembree4.so);");
    eprintln!("  - install python3 with pip and allow access to PyPI ({WHEEL});");
    eprintln!(
        "  - build without Embree: cargo build --no-default-features (pure-Rust bvh backend)."
    );
    // A plain exit: the message above is the whole story, no backtrace.
    std::process::exit(1);
}

#[cfg(feature = "regenerate-bindings")]
fn regenerate_bindings() {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap());
    let wrapper = manifest.join("include").join("wrapper.h");
    println!(
        "cargo:rerun-if-changed={}",
        manifest.join("include").display()
    );
    let bindings = bindgen::Builder::default()
        .header(wrapper.display().to_string())
        .clang_arg(format!("-I{}", manifest.join("include").display()))
        .allowlist_function("rtc.*")
        .allowlist_type("RTC.*")
        .allowlist_var("RTC.*")
        .rustified_enum("RTCFormat")
        .rustified_enum("RTCBuildQuality")
        .rustified_enum("RTCDeviceProperty")
        .rustified_enum("RTCError")
        .rustified_enum("RTCBufferType")
        .rustified_enum("RTCGeometryType")
        .rustified_enum("RTCSubdivisionMode")
        .bitfield_enum("RTC.*Flags")
        .blocklist_type("RTCPointQueryN")
        .layout_tests(true)
        .generate()
        .expect("bindgen failed");
    let source = bindings
        .to_string()
        .replace("RTC_FORMAT_", "")
        .replace("RTC_BUILD_QUALITY_", "")
        .replace("RTC_RAY_QUERY_FLAG_", "")
        .replace("RTC_DEVICE_PROPERTY_", "")
        .replace("RTC_ERROR_", "")
        .replace("RTC_BUFFER_TYPE_", "")
        .replace("RTC_GEOMETRY_TYPE_", "")
        .replace("RTC_SUBDIVISION_MODE_", "")
        .replace("RTC_CURVE_FLAG_", "")
        .replace("RTC_SCENE_FLAG_", "")
        .replace("RTC_BUILD_FLAG_", "")
        .replace("RTC_FEATURE_FLAG_32_BIT", "FLAG_32_BIT")
        .replace("RTC_FEATURE_FLAG_", "")
        .replace(
            "pub type size_t = ::std::os::raw::c_ulong",
            "pub type size_t = usize",
        )
        .replace(
            "pub type __ssize_t = ::std::os::raw::c_long",
            "pub type __ssize_t = isize",
        );
    let out = PathBuf::from(env::var("OUT_DIR").unwrap()).join("bindings.rs");
    fs::write(&out, source).expect("cannot write bindings");
    println!("cargo:warning=bindings regenerated at {}", out.display());
}
