#!/bin/bash
# pair.sh SCENE ROUNDS BIN... : paired, interleaved render timings of one
# scene by several rootray binaries, one thread, at the scene's own size.
# Each round renders once with every binary in turn, so a slow spell of the
# shared host hits all of them alike. Prints, per binary, the minimum and
# every round's render CPU-s (the "(N CPU-s)" figure `render` prints, which
# excludes loading and building).
set -eu
S=$1; R=$2; shift 2
img=$(mktemp /tmp/pair-img.XXXXXX).png
declare -A runs
for ((r = 0; r < R; r++)); do
  for b in "$@"; do
    cpu=$("$b" render "$S" --threads 1 -o "$img" 2>&1 >/dev/null |
      sed -n 's/.*(\([0-9.]*\) CPU-s).*/\1/p' | tail -n1)
    [ -n "$cpu" ] || { echo "pair.sh: $b printed no CPU-s for $S" >&2; exit 1; }
    runs[$b]="${runs[$b]:-} $cpu"
  done
done
rm -f "$img"
for b in "$@"; do
  min=$(tr ' ' '\n' <<<"${runs[$b]}" | grep . | sort -g | head -n1)
  echo "$b min $min:${runs[$b]}"
done
