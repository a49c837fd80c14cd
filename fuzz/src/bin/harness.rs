//! The stable fuzzing harness: `harness TARGET SECONDS [SEED]`.
//!
//! Input `i` of a run is a function of (target, seed, i): even ones from the
//! structure-aware generator, odd ones a mutation of a corpus file (shipped
//! scenes, meshes, fetched assets). A child process runs the inputs and
//! prints each index before running it; the parent watches it, so a stack
//! overflow or an abort (which no `catch_unwind` sees), a memory limit hit
//! (the child runs under a 2 GiB address-space limit, to spare the machine)
//! or an input that takes longer than the timeout is caught, the input
//! rebuilt from its index and saved under `fuzz/artifacts/TARGET/`, and a
//! new child goes on from the next index.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use rootray_fuzz::gen::{self, Rng};
use rootray_fuzz::targets;

/// Longest one input may take (a 4x3 render included).
const TIMEOUT: Duration = Duration::from_secs(3);
/// The child's address-space limit.
const MEMORY: u64 = 2 << 30;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn files(dir: &Path, exts: &[&str], out: &mut Vec<Vec<u8>>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, exts, out);
        } else if exts
            .iter()
            .any(|x| p.extension().is_some_and(|e| e.eq_ignore_ascii_case(x)))
        {
            if let Ok(b) = std::fs::read(&p) {
                if b.len() < 4 << 20 {
                    out.push(b);
                }
            }
        }
    }
}

/// The files mutations start from.
fn corpus(target: &str) -> Vec<Vec<u8>> {
    let root = repo();
    let mut out = Vec::new();
    match target {
        "scene" => files(&root.join("scenes"), &["kdl"], &mut out),
        "obj" => {
            files(&root.join("scenes/meshes"), &["obj"], &mut out);
            files(&root.join("assets"), &["obj"], &mut out);
        }
        "gltf" => {
            files(&root.join("scenes/meshes"), &["gltf", "glb"], &mut out);
            files(&root.join("assets"), &["gltf", "glb"], &mut out);
        }
        "equation" => {
            let mut scenes = Vec::new();
            files(&root.join("scenes"), &["kdl"], &mut scenes);
            for s in scenes {
                let s = String::from_utf8_lossy(&s).into_owned();
                for part in s.split("equation \"").skip(1) {
                    if let Some(eq) = part.split('"').next() {
                        out.push(eq.as_bytes().to_vec());
                    }
                }
            }
        }
        _ => {
            out.push(b"1 0 -1\n-6 11 -6 1\n# cubic\n1 2 3 4 5\n".to_vec());
            out.push(b"0 0 0 1e300 -1e-300\n".to_vec());
        }
    }
    if out.is_empty() {
        out.push(b"x".to_vec());
    }
    out
}

const TOKENS: &[&str] = &[
    "1e30",
    "-1e30",
    "1e-300",
    "0",
    "-0",
    "65536",
    "2147483648",
    "{",
    "}",
    "(",
    ")",
    "#true",
    "\"",
    "\n",
    ";",
    "=",
    "^",
    "-",
    "99999999999999999999",
    "\u{e9}",
    "\0",
    "f 1 2 3\n",
];

fn mutate(r: &mut Rng, base: &[u8]) -> Vec<u8> {
    let mut b = base.to_vec();
    for _ in 0..r.size(4) {
        let at = if b.is_empty() {
            0
        } else {
            r.below(b.len() + 1)
        };
        match r.below(6) {
            0 if !b.is_empty() => {
                let k = at.min(b.len() - 1);
                b[k] ^= 1 << r.below(8);
            }
            1 => {
                let end = (at + r.size(6)).min(b.len());
                b.drain(at..end);
            }
            2 if !b.is_empty() => {
                let start = r.below(b.len());
                let end = (start + r.size(8)).min(b.len());
                let chunk = b[start..end].to_vec();
                let times = r.size(6);
                for _ in 0..times {
                    b.splice(at..at, chunk.iter().copied());
                }
            }
            _ => {
                let t = r.pick(TOKENS);
                b.splice(at..at, t.bytes());
            }
        }
    }
    b
}

fn input(target: &str, seed: u64, i: u64, corpus: &[Vec<u8>]) -> Vec<u8> {
    let mut r = Rng::seeded(seed ^ i.wrapping_mul(0xd134_2543_de82_ef95));
    if i.is_multiple_of(2) {
        gen::for_target(target)(&mut r).into_bytes()
    } else {
        let base = r.below(corpus.len());
        mutate(&mut r, &corpus[base])
    }
}

fn find(target: &str) -> fn(&[u8]) {
    targets::ALL
        .iter()
        .find(|(n, _)| *n == target)
        .map(|&(_, f)| f)
        .unwrap_or_else(|| {
            let names: Vec<&str> = targets::ALL.iter().map(|(n, _)| *n).collect();
            eprintln!("unknown target `{target}`; one of {}", names.join(", "));
            std::process::exit(2)
        })
}

fn child(target: &str, seed: u64, start: u64, until: Instant) {
    let limit = libc::rlimit {
        rlim_cur: MEMORY,
        rlim_max: MEMORY,
    };
    // SAFETY: setrlimit reads the struct it is given.
    unsafe { libc::setrlimit(libc::RLIMIT_AS, &limit) };
    let f = find(target);
    let corpus = corpus(target);
    let mut out = std::io::stdout().lock();
    let mut i = start;
    while Instant::now() < until {
        // The index first: a crash while generating is the input's too.
        use std::io::Write;
        let _ = writeln!(out, "{i}");
        let _ = out.flush();
        let data = input(target, seed, i, &corpus);
        f(&data);
        i += 1;
    }
}

/// The line of a dying child's stderr that says why.
fn signature(stderr: &str) -> String {
    stderr
        .lines()
        .find(|l| {
            l.contains("panicked at")
                || l.contains("overflowed its stack")
                || l.contains("memory allocation")
                || l.contains("fatal runtime error")
        })
        .unwrap_or("no message")
        .trim()
        // Thread ids differ between runs of the same crash.
        .split(['(', ')'])
        .enumerate()
        .filter(|(k, part)| k % 2 == 0 || !part.chars().all(|c| c.is_ascii_digit()))
        .map(|(_, part)| part)
        .collect::<Vec<_>>()
        .join("")
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("--child") {
        let until = Instant::now() + Duration::from_secs_f64(args[5].parse().unwrap());
        child(
            &args[2],
            args[3].parse().unwrap(),
            args[4].parse().unwrap(),
            until,
        );
        return;
    }
    let (Some(target), Some(secs)) = (args.get(1), args.get(2).and_then(|s| s.parse::<f64>().ok()))
    else {
        eprintln!("usage: harness TARGET SECONDS [SEED]");
        std::process::exit(2)
    };
    find(target);
    let seed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let corpus = corpus(target);
    let dir = repo().join("fuzz/artifacts").join(target);
    std::fs::create_dir_all(&dir).unwrap();
    let ext = match target.as_str() {
        "scene" => "kdl",
        "obj" => "obj",
        "gltf" => "gltf",
        _ => "txt",
    };
    let t0 = Instant::now();
    let deadline = t0 + Duration::from_secs_f64(secs);
    let (mut start, mut execs) = (0u64, 0u64);
    let mut found: Vec<(String, u64)> = Vec::new();
    let mut slow = 0u64;
    while Instant::now() < deadline {
        let left = deadline
            .saturating_duration_since(Instant::now())
            .as_secs_f64();
        let mut c = Command::new(std::env::current_exe().unwrap())
            .args([
                "--child",
                target,
                &seed.to_string(),
                &start.to_string(),
                &left.to_string(),
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn child");
        let stdout = c.stdout.take().unwrap();
        let mut stderr = c.stderr.take().unwrap();
        let err_thread = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = stderr.read_to_string(&mut s);
            s
        });
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if let Ok(i) = line.parse::<u64>() {
                    if tx.send(i).is_err() {
                        break;
                    }
                }
            }
        });
        let mut last: Option<u64> = None;
        let mut timed_out = false;
        loop {
            match rx.recv_timeout(TIMEOUT) {
                Ok(i) => {
                    last = Some(i);
                    execs += 1;
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    timed_out = true;
                    let _ = c.kill();
                    break;
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
        }
        let status = c.wait().unwrap();
        let err = err_thread.join().unwrap_or_default();
        let Some(i) = last else { break };
        if status.success() && !timed_out {
            break;
        }
        let (kind, sig) = if timed_out {
            slow += 1;
            ("slow", format!("longer than {} s", TIMEOUT.as_secs()))
        } else {
            ("crash", format!("{status}: {}", signature(&err)))
        };
        let key = format!("{kind}: {sig}");
        if !found.iter().any(|(k, _)| *k == key) {
            let path = dir.join(format!("{kind}-{seed}-{i}.{ext}"));
            std::fs::write(&path, input(target, seed, i, &corpus)).unwrap();
            std::fs::write(path.with_extension("why"), format!("{key}\n\n{err}")).unwrap();
            eprintln!("{target}: input {i}: {key} -> {}", path.display());
            found.push((key, 1));
        } else if let Some(f) = found.iter_mut().find(|(k, _)| *k == key) {
            f.1 += 1;
        }
        start = i + 1;
    }
    let secs = t0.elapsed().as_secs_f64();
    let crashes: u64 = found
        .iter()
        .filter(|(k, _)| k.starts_with("crash"))
        .map(|f| f.1)
        .sum();
    println!(
        "{target}\t{execs} execs\t{secs:.0} s\t{:.0} execs/s\t{crashes} crashing inputs ({} kinds)\t{slow} slow inputs",
        execs as f64 / secs,
        found.iter().filter(|(k, _)| k.starts_with("crash")).count()
    );
    for (k, n) in &found {
        println!("  {n} x {k}");
    }
}
