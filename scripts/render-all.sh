#!/bin/bash
# render-all.sh BIN OUTDIR: every shipped scene at 160x120 on both backends,
# plus the depth, normal and id AOVs (Embree), as PNGs in OUTDIR; failures
# go to OUTDIR/errors.log. Compare two such directories pixel for pixel with
# `rootray diff A B --tolerance 0` (PNG bytes also hold metadata).
set -u
BIN=$(realpath "$1"); OUT=$(realpath -m "$2"); mkdir -p "$OUT"
cd "$(dirname "$0")/.."
for s in scenes/*.kdl; do
  n=$(basename "$s" .kdl)
  for b in embree bvh; do
    "$BIN" render "$s" --width 160 --height 120 --backend $b -q -o "$OUT/$n-$b.png" 2>>"$OUT/errors.log" \
      || echo "FAIL $n $b" >> "$OUT/errors.log"
  done
  for a in depth normal id; do
    "$BIN" render "$s" --width 160 --height 120 --aov $a -q -o "$OUT/$n-$a.png" 2>>"$OUT/errors.log" \
      || echo "FAIL $n $a" >> "$OUT/errors.log"
  done
done
