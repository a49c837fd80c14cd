#!/bin/bash
# Time and peak memory of the recursive fractals against depth: the
# sphereflake at depths 2..10 and the Menger sponge at 2..7, with the level
# of detail (the default) and at full depth, 320x240, 1 spp, one thread.
# Prints a markdown table (render CPU-s from rootray's own line, peak RSS
# from GNU time). Usage: benches/fractal_depth.sh [rootray binary]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BIN="${1:-$ROOT/target/release/rootray}"
OUT="$ROOT/target/fractal-depth"
mkdir -p "$OUT"
command -v /usr/bin/time >/dev/null || { echo "needs GNU time (apt-get install time)" >&2; exit 2; }
scene() { # kind depth full
  cat <<KDL
settings width=320 height=240 spp=1 max-depth=0
camera { position 3.2 -4.6 2.9; look-at 0 0 0.2; up 0 0 1; fov 40 }
point-light { position -4 -6 9 }
$1 { depth $2; full-depth $3 }
KDL
}
echo "| object | depth | primitives | LOD render CPU-s | LOD peak RSS MiB | full render CPU-s | full peak RSS MiB |"
echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"
run() { # kind depth full -> "cpu rss"
  local f="$OUT/$1-$2-$3.kdl"
  scene "$1" "$2" "$3" > "$f"
  local line rss
  line=$( { /usr/bin/time -f "RSS %M" "$BIN" render "$f" -o "$OUT/x.png" --threads 1 2>&1; } )
  rss=$(grep -o "RSS [0-9]*" <<<"$line" | awk '{printf "%.1f", $2/1024}')
  cpu=$(grep -o "([0-9.]* CPU-s)" <<<"$line" | tr -d '(' | awk '{print $1}')
  echo "$cpu $rss"
}
for kind in sphereflake menger-sponge; do
  if [ $kind = sphereflake ]; then depths="2 3 4 5 6 7 8 9 10"; n=9; all=1; else depths="2 3 4 5 6 7"; n=20; all=0; fi
  for d in $depths; do
    if [ $all = 1 ]; then prims=$(python3 -c "print(sum($n**k for k in range($d+1)))"); else prims=$(python3 -c "print($n**$d)"); fi
    read -r lc lr < <(run $kind $d "#false")
    read -r fc fr < <(run $kind $d "#true")
    echo "| $kind | $d | $prims | $lc | $lr | $fc | $fr |"
  done
done
