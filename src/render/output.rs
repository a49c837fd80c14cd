//! Safe output files: the bytes of an image go to a temporary file beside the
//! target, are synced, and the temporary file is renamed over the target, so
//! a reader never sees half an image.
//!
//! What the rename may replace is checked first: only a regular file, or
//! nothing. A symbolic link is followed (the file it points at is replaced,
//! the link stays); a link to nothing, a directory, a FIFO, a device or a
//! socket is refused, since a rename would swap a regular file in for it
//! (as root, for `/dev/null` as much as for a pipe another program reads).
//!
//! A new file gets mode `0666` less the umask, as `open(2)` would give it; a
//! replaced file keeps its mode.
//!
//! A writer killed between creating and renaming its temporary file leaves
//! it behind. Temporary files are named `.rootray-<pid>-<random>.tmp`, and
//! the first write of a process into a directory removes those of processes
//! that no longer exist and that nobody touched for [`STALE_AFTER`]; a name
//! without a pid is removed only after [`STALE_AFTER_UNOWNED`]. Nothing else
//! is removed: neither other programs' files nor a live render's.

use std::collections::HashSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, SystemTime};

/// The prefix of our temporary files (hidden on Unix).
const TEMP_PREFIX: &str = ".rootray-";
const TEMP_SUFFIX: &str = ".tmp";

/// How long a dead process's temporary file is left alone: a guard against
/// a pid we cannot see (another container writing to a shared directory),
/// whose writer touches the file while it lives.
pub const STALE_AFTER: Duration = Duration::from_secs(60);

/// How long a temporary file whose name carries no pid is left alone.
pub const STALE_AFTER_UNOWNED: Duration = Duration::from_secs(3600);

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("refusing to write {path}: it is a {kind}, not a regular file")]
    NotAFile { path: String, kind: &'static str },
    #[error("refusing to write {path}: it is a symbolic link to nothing")]
    DanglingLink { path: String },
    #[error("cannot write {path}: directory {dir} does not exist")]
    NoDirectory { path: String, dir: String },
    #[error("cannot write {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

/// What lies at a path, as far as replacing it goes.
fn kind_of(meta: &std::fs::Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("FIFO");
        }
        if t.is_char_device() {
            return Some("character device");
        }
        if t.is_block_device() {
            return Some("block device");
        }
        if t.is_socket() {
            return Some("socket");
        }
    }
    Some("special file")
}

/// The file the rename will replace (symbolic links followed) and the mode
/// of the file already there, if any.
fn resolve(path: &Path) -> Result<(PathBuf, Option<std::fs::Permissions>), OutputError> {
    let shown = || path.display().to_string();
    let target = match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            std::fs::canonicalize(path).map_err(|_| OutputError::DanglingLink { path: shown() })?
        }
        _ => path.to_path_buf(),
    };
    match std::fs::metadata(&target) {
        Ok(m) => match kind_of(&m) {
            None => Ok((target, Some(m.permissions()))),
            Some(kind) => Err(OutputError::NotAFile {
                path: shown(),
                kind,
            }),
        },
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok((target, None)),
        Err(source) => Err(OutputError::Io {
            path: shown(),
            source,
        }),
    }
}

/// Where a write to `path` goes: the file to replace, its directory and the
/// mode of the file already there.
struct Target {
    file: PathBuf,
    dir: PathBuf,
    keep_mode: Option<std::fs::Permissions>,
}

fn target(path: &Path) -> Result<Target, OutputError> {
    let shown = || path.display().to_string();
    let (file, keep_mode) = resolve(path)?;
    let dir = match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match std::fs::metadata(&dir) {
        Ok(m) if m.is_dir() => Ok(Target {
            file,
            dir,
            keep_mode,
        }),
        Ok(_) => Err(OutputError::Io {
            path: shown(),
            source: std::io::Error::from(std::io::ErrorKind::NotADirectory),
        }),
        Err(_) => Err(OutputError::NoDirectory {
            path: shown(),
            dir: dir.display().to_string(),
        }),
    }
}

/// Whether [`write_atomic`] would be refused at `path` (what lies there, a
/// missing directory): checked before a render, so that a long render is
/// not spent on an output it cannot write.
pub fn check(path: &Path) -> Result<(), OutputError> {
    target(path).map(|_| ())
}

/// Writes `bytes` to `path` atomically (see the module comment for what is
/// refused, the mode and the temporary files).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let shown = path.display().to_string();
    let Target {
        file: target,
        dir,
        keep_mode,
    } = target(path)?;
    let dir = dir.as_path();
    sweep_once(dir);
    // tempfile's errors name the temporary path, which the user never gave:
    // keep the OS error alone.
    let bare = |e: std::io::Error| OutputError::Io {
        path: shown.clone(),
        source: e.raw_os_error().map_or_else(
            || std::io::Error::from(e.kind()),
            std::io::Error::from_raw_os_error,
        ),
    };
    let mut builder = tempfile::Builder::new();
    let prefix = format!("{TEMP_PREFIX}{}-", std::process::id());
    builder.prefix(&prefix).suffix(TEMP_SUFFIX);
    #[cfg(unix)]
    let create_mode = {
        use std::os::unix::fs::PermissionsExt;
        // Passed to open(2), which applies the umask.
        std::fs::Permissions::from_mode(0o666)
    };
    #[cfg(unix)]
    builder.permissions(create_mode);
    let mut tmp = builder.tempfile_in(dir).map_err(|e| {
        let kind = e.kind();
        bare(std::io::Error::new(kind, kind.to_string()))
    })?;
    if let Some(mode) = keep_mode {
        tmp.as_file().set_permissions(mode).map_err(bare)?;
    }
    tmp.write_all(bytes).map_err(bare)?;
    tmp.as_file().sync_all().map_err(bare)?;
    tmp.persist(&target).map_err(|e| bare(e.error))?;
    Ok(())
}

/// [`sweep`] each directory once per process (an animation writes many
/// frames into one directory).
fn sweep_once(dir: &Path) {
    static SWEPT: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);
    let key = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    let mut swept = SWEPT.lock().unwrap_or_else(|e| e.into_inner());
    if swept.get_or_insert_with(HashSet::new).insert(key) {
        drop(swept);
        sweep(dir, SystemTime::now());
    }
}

/// Removes the stale temporary files of this writer in `dir` (see the module
/// comment); returns how many. Errors are ignored: cleaning is a courtesy,
/// never a reason to fail a render.
pub fn sweep(dir: &Path, now: SystemTime) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let Some(stem) = name
            .strip_prefix(TEMP_PREFIX)
            .and_then(|s| s.strip_suffix(TEMP_SUFFIX))
        else {
            continue;
        };
        // Never follow a link or touch a directory of that name.
        let Ok(meta) = entry.metadata() else { continue };
        if !meta.file_type().is_file() {
            continue;
        }
        let age = meta
            .modified()
            .ok()
            .and_then(|m| now.duration_since(m).ok())
            .unwrap_or(Duration::ZERO);
        let pid = stem
            .split_once('-')
            .and_then(|(p, _)| p.parse::<u32>().ok());
        let stale = match pid {
            Some(pid) => age >= STALE_AFTER && !process_alive(pid),
            None => age >= STALE_AFTER_UNOWNED,
        };
        if stale && std::fs::remove_file(entry.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// Whether a process with this pid exists on this machine. Without `/proc`
/// nobody can tell, and every pid counts as alive.
fn process_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir() -> tempfile::TempDir {
        tempfile::tempdir().unwrap()
    }

    #[test]
    fn writes_a_new_file_and_replaces_a_regular_one() {
        let d = dir();
        let p = d.path().join("a.png");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        // No temporary file is left.
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_a_directory_and_a_device_are_refused_and_left_alone() {
        use std::os::unix::fs::FileTypeExt;
        let d = dir();
        let fifo = d.path().join("pipe.png");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let e = write_atomic(&fifo, b"x").unwrap_err().to_string();
        assert!(e.contains("is a FIFO"), "{e}");
        let meta = std::fs::symlink_metadata(&fifo).unwrap();
        assert!(meta.file_type().is_fifo());

        let sub = d.path().join("sub.png");
        std::fs::create_dir(&sub).unwrap();
        let e = write_atomic(&sub, b"x").unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
        assert!(sub.is_dir());

        // A device node of our own (needs root; elsewhere the FIFO stands
        // for it): the same rule.
        let dev = d.path().join("null.png");
        let mknod = std::process::Command::new("mknod")
            .arg(&dev)
            .args(["c", "1", "3"])
            .stderr(std::process::Stdio::null())
            .status();
        if mknod.is_ok_and(|s| s.success()) {
            let e = write_atomic(&dev, b"x").unwrap_err().to_string();
            assert!(e.contains("character device"), "{e}");
            let meta = std::fs::symlink_metadata(&dev).unwrap();
            assert!(meta.file_type().is_char_device());
        }
        // Through a symbolic link, the FIFO is still refused.
        let link = d.path().join("link.png");
        std::os::unix::fs::symlink(&fifo, &link).unwrap();
        let e = write_atomic(&link, b"x").unwrap_err().to_string();
        assert!(e.contains("is a FIFO"), "{e}");
        assert!(std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo());
    }

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_is_followed_and_stays_a_link() {
        let d = dir();
        let real = d.path().join("real.png");
        std::fs::write(&real, b"old").unwrap();
        let link = d.path().join("link.png");
        std::os::unix::fs::symlink("real.png", &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&real).unwrap(), b"new");

        let dangling = d.path().join("dangling.png");
        std::os::unix::fs::symlink("nowhere.png", &dangling).unwrap();
        let e = write_atomic(&dangling, b"x").unwrap_err().to_string();
        assert!(e.contains("symbolic link to nothing"), "{e}");
        assert!(!d.path().join("nowhere.png").exists());
    }

    /// The process umask, read without changing it (Linux `/proc`).
    #[cfg(unix)]
    fn umask() -> Option<u32> {
        let status = std::fs::read_to_string("/proc/self/status").ok()?;
        let line = status.lines().find(|l| l.starts_with("Umask:"))?;
        u32::from_str_radix(line["Umask:".len()..].trim(), 8).ok()
    }

    #[cfg(unix)]
    #[test]
    fn a_new_file_gets_the_umask_mode_and_a_replaced_one_keeps_its_mode() {
        use std::os::unix::fs::PermissionsExt;
        let Some(mask) = umask() else { return };
        let d = dir();
        let p = d.path().join("a.png");
        write_atomic(&p, b"x").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o666 & !mask);

        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_atomic(&p, b"y").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[test]
    fn a_missing_directory_is_named_not_the_temporary_file() {
        let d = dir();
        let p = d.path().join("missing").join("a.png");
        let e = write_atomic(&p, b"x").unwrap_err().to_string();
        assert!(e.contains(&p.display().to_string()), "{e}");
        assert!(e.contains("does not exist"), "{e}");
        assert!(!e.contains(TEMP_PREFIX), "{e}");
    }

    /// A pid above the kernel's maximum: never alive.
    fn dead_pid() -> u32 {
        std::fs::read_to_string("/proc/sys/kernel/pid_max")
            .ok()
            .and_then(|s| s.trim().parse::<u32>().ok())
            .map_or(u32::MAX - 1, |m| m + 1)
    }

    #[test]
    fn stale_temporary_files_of_dead_writers_are_removed_and_nothing_else() {
        if !Path::new("/proc/self").exists() {
            return;
        }
        let d = dir();
        let touch = |name: &str, age: Duration| {
            let p = d.path().join(name);
            let f = std::fs::File::create(&p).unwrap();
            f.set_modified(SystemTime::now() - age).unwrap();
            p
        };
        let old = STALE_AFTER * 2;
        let dead = dead_pid();
        let stale = touch(&format!(".rootray-{dead}-abc123.tmp"), old);
        let fresh = touch(&format!(".rootray-{dead}-def456.tmp"), Duration::ZERO);
        let live = touch(&format!(".rootray-{}-ghi789.tmp", std::process::id()), old);
        let unowned_old = touch(".rootray-Xy12Zq.png.tmp", STALE_AFTER_UNOWNED * 2);
        let unowned_new = touch(".rootray-Ab34Cd.png.tmp", old);
        let foreign = touch(&format!(".other-{dead}-abc.tmp"), old);
        let png = touch("keep.png", old);
        let out = d.path().join("out.png");
        write_atomic(&out, b"x").unwrap();
        assert!(!stale.exists() && !unowned_old.exists());
        for p in [&fresh, &live, &unowned_new, &foreign, &png, &out] {
            assert!(p.exists(), "{}", p.display());
        }
    }
}
