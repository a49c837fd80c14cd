//! The memory a decode may commit the process to. Bulk placements are
//! costed before anything is allocated for them (the record, plus what the
//! acceleration structure adds per instance at its peak, measured in
//! docs/benchmarks.md), and a scene whose estimate passes the limit is
//! refused, naming both, rather than killed by the system halfway.

/// An `instance` placement: its f64 record and its acceleration share.
pub const EXPLICIT_INSTANCE_BYTES: u64 = 384;

/// A bulk placement (arrays, `scatter`, transform files): its 48-byte
/// record and its acceleration share, at the peak of the larger backend.
pub const BULK_INSTANCE_BYTES: u64 = 160;

/// The machine's physical memory, where the platform says (Linux:
/// `MemTotal` of `/proc/meminfo`).
pub fn machine_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// Three quarters of the machine's memory (the rest is left to the
/// system and to what is estimated less exactly: meshes, images), or no
/// limit where the machine's memory is unknown.
pub fn default_limit() -> u64 {
    machine_memory().map_or(u64::MAX, |m| m / 4 * 3)
}

/// Bytes in a short human form.
pub fn human(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.1} MB", b / 1e6)
    } else {
        format!("{bytes} B")
    }
}
