#!/bin/bash
# icount.sh BIN SCENE [W H]: instructions per pixel inside `Integrator::trace`
# (callgrind; deterministic, unlike timings on a shared machine), one thread.
# Prints "SCENE N"; the callgrind output file's path goes to stderr.
set -eu
BIN=$1; S=$2; W=${3:-160}; H=${4:-120}
out=$(mktemp /tmp/icount.XXXXXX)
img=$(mktemp /tmp/icount-img.XXXXXX).png
valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect='*Integrator*trace*' \
  "$BIN" render "$S" --width "$W" --height "$H" --threads 1 -q -o "$img" >/dev/null 2>&1
rm -f "$img"
tot=$(callgrind_annotate "$out" 2>/dev/null | grep -m1 'PROGRAM TOTALS' | awk '{gsub(",","",$1); print $1}')
echo "$S $(( tot / (W * H) ))"
echo "$out" >&2
