#!/usr/bin/env bash
# Races rootray against POV-Ray 3.7 on 13 families of scenes (README.md in
# this directory): same geometry, camera and light, 640x480, 1 sample per
# pixel, shadows, one thread. Writes the table into docs/benchmarks.md
# between the povray-race markers; everything else goes to target/povray-race/.
#
#   ROUNDS=3        rounds per family (POV-Ray and rootray alternate); best kept
#   ONLY=a,b        run only these families
#   QUICK=1         one round (smoke run)
#   BACKEND=embree  rootray --backend (embree or bvh)
#   WRITE_DOCS=0|1  update docs/benchmarks.md (default: only for a full run,
#                   i.e. without ONLY and QUICK, so a partial run cannot
#                   replace the committed table)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
ROOT=$(pwd)
HERE=$ROOT/benches/povray
SCENES=$HERE/scenes
OUT=$ROOT/target/povray-race
GEN=$OUT/gen
ROUNDS=${ROUNDS:-3}
if [ -n "${QUICK:-}" ] && [ "${QUICK}" != 0 ]; then ROUNDS=1; fi
ONLY=${ONLY:-}
BACKEND=${BACKEND:-embree}
if [ -z "${WRITE_DOCS:-}" ]; then
  if [ -z "$ONLY" ] && { [ -z "${QUICK:-}" ] || [ "${QUICK}" = 0 ]; }; then WRITE_DOCS=1; else WRITE_DOCS=0; fi
fi
W=640
H=480

log() { echo "povray-race: $*" >&2; }

# Tools: povray, GNU time (for max RSS), python3 (scene generator, mask diff).
missing=()
command -v povray >/dev/null || missing+=(povray)
[ -x /usr/bin/time ] || missing+=(time)
command -v python3 >/dev/null || missing+=(python3)
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo=sudo
  log "installing ${missing[*]} with apt-get"
  $sudo apt-get update -q >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${missing[@]}" >&2
fi

export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}
log "building rootray (release)"
cargo build --release >&2
RR=$CARGO_TARGET_DIR/release/rootray

mkdir -p "$OUT/img" "$OUT/log" "$GEN"
log "generating the large scenes into ${GEN#"$ROOT"/}"
python3 "$HERE/generate.py" "$GEN"

# family | POV-Ray scene | POV declares (comma-separated) | rootray scene ("-": none)
FAMILIES="
quadrics|$SCENES/quadrics.pov||$SCENES/quadrics.kdl
torus-near|$SCENES/torus-near.pov||$SCENES/torus-near.kdl
torus-far|$SCENES/torus-far.pov||$SCENES/torus-far.kdl
poly-sturm|$SCENES/tangle.pov|STURM=1|$SCENES/poly-sturm.kdl
poly|$SCENES/tangle.pov||$SCENES/poly.kdl
superellipsoids|$SCENES/superellipsoids.pov||$SCENES/superellipsoids.kdl
blob|$GEN/blob.pov||$GEN/blob.kdl
csg|$SCENES/csg.pov||$SCENES/csg.kdl
isosurface|$SCENES/gyroid.pov||$SCENES/gyroid.kdl
julia|$SCENES/julia.pov||$SCENES/julia.kdl
heightfield|$GEN/heightfield.pov||$GEN/heightfield.kdl
instances|$GEN/instances.pov||$GEN/instances.kdl
meshes|$GEN/meshes.pov||$GEN/meshes.kdl
"
if [ -n "$ONLY" ]; then
  for f in ${ONLY//,/ }; do
    grep -q "^$f|" <<<"$FAMILIES" || { log "unknown family '$f'"; exit 2; }
  done
fi

min() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "" || a == "-" || b + 0 < a + 0) print b; else print a }'; }

# The CPU-seconds POV-Ray reports on the line after "LABEL:" (Parse Time,
# Bounding Time, Trace Time).
pov_cpu() {
  awk -v l="$1:" 'index($0, l) { getline; for (i = 1; i <= NF; i++) if ($i == "CPU-seconds") { print $(i - 1); exit } }' "$2"
}

# Runs "$@" under GNU time; sets T_CPU (user + sys s) and T_RSS (KiB).
timed() {
  local tf=$OUT/log/time.txt err=$1
  shift
  if ! /usr/bin/time -f "%U %S %M" -o "$tf" "$@" 2>"$err"; then
    log "failed: $*"
    tail -n 20 "$err" >&2
    exit 1
  fi
  read -r u s m < <(tail -n 1 "$tf")
  T_CPU=$(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.2f", u + s }')
  T_RSS=$m
}

# Sets POV_ARGS for: scene image declares [extra declares...]
pov_args() {
  POV_ARGS=("+I$1" "+O$2" "+W$W" "+H$H" -A +WT1 -D -V +FN +Q9 "+L$SCENES" "+L$GEN")
  local d
  for d in ${3//,/ } "${@:4}"; do POV_ARGS+=("Declare=$d"); done
}

# load (parse + decode), build, render wall and render CPU seconds from
# rootray's closing line.
rr_times() {
  sed -n 's/.*parse \([0-9.]*\) s, load \([0-9.]*\) s, build \([0-9.]*\) s, render \([0-9.]*\) s (\([0-9.]*\) CPU-s).*/\1 \2 \3 \4 \5/p' "$1" |
    tail -n 1 | awk '{ printf "%.3f %s %s %s\n", $1 + $2, $3, $4, $5 }'
}

RESULTS=$OUT/results.tsv
printf 'family\tpov_parse\tpov_bound\tpov_trace\tpov_proc\tpov_rss\trr_load\trr_build\trr_render_cpu\trr_proc\trr_rss\trr_wall1\trr_wall2\tmask_diff\n' >"$RESULTS"
started=$(date +%s)
load_start=$(cut -d" " -f1-3 /proc/loadavg 2>/dev/null || echo "?")
n_fam=$(grep -c '|' <<<"$FAMILIES")
i_fam=0
while IFS='|' read -r fam pov decl kdl; do
  [ -n "$fam" ] || continue
  i_fam=$((i_fam + 1))
  if [ -n "$ONLY" ] && [[ ",$ONLY," != *",$fam,"* ]]; then continue; fi
  pp="" pb="" pt="" pc="" pm="" rl="" rb="" rc="" rp="" rm="" w1="" w2=""
  for r in $(seq "$ROUNDS"); do
    perr=$OUT/log/$fam-pov.err
    pov_args "$pov" "$OUT/img/$fam-pov.png" "$decl"
    timed "$perr" povray "${POV_ARGS[@]}"
    pp=$(min "$pp" "$(pov_cpu "Parse Time" "$perr")")
    pb=$(min "$pb" "$(pov_cpu "Bounding Time" "$perr")")
    pt=$(min "$pt" "$(pov_cpu "Trace Time" "$perr")")
    pc=$(min "$pc" "$T_CPU")
    pm=$(min "$pm" "$T_RSS")
    msg="pov trace ${pt} CPU-s"
    if [ "$kdl" != "-" ]; then
      rerr=$OUT/log/$fam-rootray.err
      timed "$rerr" "$RR" render "$kdl" -o "$OUT/img/$fam-rootray.png" --width $W --height $H --spp 1 --threads 1 --backend "$BACKEND"
      l="" b="" w="" c=""
      read -r l b w c < <(rr_times "$rerr") || true
      [ -n "$c" ] || { log "no closing line in $rerr"; exit 1; }
      rl=$(min "$rl" "$l") rb=$(min "$rb" "$b") w1=$(min "$w1" "$w") rc=$(min "$rc" "$c")
      rp=$(min "$rp" "$T_CPU") rm=$(min "$rm" "$T_RSS")
      timed "$rerr" "$RR" render "$kdl" -o "$OUT/img/$fam-rootray-2t.png" --width $W --height $H --spp 1 --threads 2 --backend "$BACKEND"
      w=""
      read -r _ _ w _ < <(rr_times "$rerr") || true
      [ -n "$w" ] || { log "no closing line in $rerr"; exit 1; }
      w2=$(min "$w2" "$w")
      msg="$msg, rootray render ${rc} CPU-s"
    fi
    log "[$i_fam/$n_fam] $fam round $r/$ROUNDS: $msg (best so far)"
  done
  diff="-"
  pov_args "$pov" "$OUT/img/$fam-pov-mask.png" "$decl" MASK=1
  povray "${POV_ARGS[@]}" 2>"$OUT/log/$fam-pov-mask.err" \
    || { log "POV-Ray mask render failed"; tail -n 20 "$OUT/log/$fam-pov-mask.err" >&2; exit 1; }
  if [ "$kdl" != "-" ]; then
    "$RR" render "$kdl" -o "$OUT/img/$fam-rootray-mask.png" --width $W --height $H --spp 1 --threads 0 --backend "$BACKEND" --aov hit --quiet
    diff=$(python3 "$HERE/maskdiff.py" "$OUT/img/$fam-pov-mask.png" "$OUT/img/$fam-rootray-mask.png" "$OUT/img/$fam-mask-diff.png")
    log "[$i_fam/$n_fam] $fam: hit masks differ in $diff pixels"
  fi
  [ "$kdl" != "-" ] || { rl=- rb=- rc=- rp=- rm=- w1=- w2=-; }
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' \
    "$fam" "$pp" "$pb" "$pt" "$pc" "$pm" "$rl" "$rb" "$rc" "$rp" "$rm" "$w1" "$w2" "$diff" >>"$RESULTS"
done <<<"$FAMILIES"

cpu=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -n 1)
cores=$(nproc)
povver=$(povray --version 2>&1 | sed -n 's/^POV-Ray \([^ ]*\).*/\1/p' | head -n 1)
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if [ -n "$(git status --porcelain -- src benches Cargo.toml Cargo.lock 2>/dev/null)" ]; then commit="$commit (with local changes)"; fi
rustc=$(rustc --version | awk '{print $2}')
load_end=$(cut -d" " -f1-3 /proc/loadavg 2>/dev/null || echo "?")
python3 "$HERE/report.py" "$RESULTS" "$OUT/table.md" \
  --machine "$cpu, $cores cores" --date "$(date -u '+%Y-%m-%d %H:%M UTC')" \
  --povray "$povver" --commit "$commit" --rustc "$rustc" --rounds "$ROUNDS" --backend "$BACKEND" \
  --load "$load_start at the start, $load_end at the end"
if [ "$WRITE_DOCS" = 1 ]; then
  python3 "$HERE/report.py" --splice "$OUT/table.md" "$ROOT/docs/benchmarks.md"
  log "table written to docs/benchmarks.md"
fi
cat "$OUT/table.md"
log "done in $(($(date +%s) - started)) s; images in ${OUT#"$ROOT"/}/img, logs in ${OUT#"$ROOT"/}/log"
