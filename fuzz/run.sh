#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 60) on stable Rust with the
# harness in src/bin/harness.rs; findings go to fuzz/artifacts/TARGET/.
#   fuzz/run.sh [SECONDS] [TARGET...]
# Targets: scene equation roots obj gltf. With cargo-fuzz and nightly, one
# target under libFuzzer instead: cd fuzz && cargo +nightly fuzz run TARGET
# (scene_gen feeds libFuzzer's bytes to the scene generator).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
secs="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene equation roots obj gltf)
cargo build --release --bin harness
for t in "${targets[@]}"; do
  ./target/release/harness "$t" "$secs"
done
