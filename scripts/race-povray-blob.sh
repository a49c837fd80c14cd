#!/usr/bin/env bash
# Races rootray against POV-Ray's `blob` on the same 20-component sphere
# blob (POV-Ray's density strength * (1 - r²/R²)², = rootray's `quartic`
# kernel), same camera, resolution and light, one thread each, no
# antialiasing. Prints the best of 3 wall-clock times of each whole process
# (parse + render + PNG) and the ratio. Needs `povray` (Debian: apt-get
# install -y povray) and builds rootray in release mode.
set -euo pipefail
cd "$(dirname "$0")/.."
W=${W:-640}
H=${H:-480}
RUNS=${RUNS:-3}
command -v povray >/dev/null || { echo "povray not found: apt-get install -y povray" >&2; exit 1; }
cargo build --release --quiet
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# 20 points on a trefoil-like loop, radius 1, strength 1, threshold 0.5.
python3 - "$tmp" <<'PY'
import math, sys
d = sys.argv[1]
pts = []
for i in range(20):
    u = 2 * math.pi * i / 20
    pts.append((1.6 * math.sin(u) + 0.8 * math.sin(2 * u), 1.6 * math.cos(u) - 0.8 * math.cos(2 * u), 0.6 * math.sin(3 * u)))
with open(f"{d}/blob20.kdl", "w") as f:
    f.write("settings width=640 height=480 spp=1 max-depth=0\nbackground 0.1 0.1 0.15\n")
    f.write("camera { position 0 0 9; look-at 0 0 0; fov 45 }\n")
    f.write("point-light { position -5 6 8 }\n")
    f.write('material "m" { color 0.9 0.5 0.3; ambient 0.1; diffuse 0.9; specular 0.4; shininess 40 }\n')
    f.write('blob material="m" {\n    kernel "quartic"; radius 1; threshold 0.5\n')
    for p in pts:
        f.write(f"    point {{ center {p[0]:.6f} {p[1]:.6f} {p[2]:.6f} }}\n")
    f.write("}\n")
with open(f"{d}/blob20.pov", "w") as f:
    # POV-Ray is left-handed: z is negated so the image matches.
    f.write("#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\nbackground { color rgb <0.1,0.1,0.15> }\n")
    f.write("camera { perspective location <0,0,-9> look_at <0,0,0> angle 58.7 right x*640/480 }\n")
    f.write("light_source { <-5,6,-8> color rgb 1 }\n")
    f.write("blob { threshold 0.5\n")
    for p in pts:
        f.write(f"  sphere {{ <{p[0]:.6f},{p[1]:.6f},{-p[2]:.6f}>, 1, 1 }}\n")
    f.write("  pigment { color rgb <0.9,0.5,0.3> } finish { ambient 0.1 diffuse 0.9 phong 0.4 }\n}\n")
PY

best() { # best wall time of RUNS runs of "$@"
  local b=""
  for _ in $(seq "$RUNS"); do
    local s e t
    s=$(date +%s.%N); "$@" >/dev/null 2>&1; e=$(date +%s.%N)
    t=$(echo "$e - $s" | bc -l)
    if [ -z "$b" ] || (( $(echo "$t < $b" | bc -l) )); then b=$t; fi
  done
  echo "$b"
}

rr=$(best ./target/release/rootray render "$tmp/blob20.kdl" -o "$tmp/rootray.png" --width "$W" --height "$H" --threads 1 --backend bvh --quiet)
rre=$(best ./target/release/rootray render "$tmp/blob20.kdl" -o "$tmp/rootray-embree.png" --width "$W" --height "$H" --threads 1 --quiet)
pov=$(best povray +I"$tmp/blob20.pov" +O"$tmp/povray.png" +W"$W" +H"$H" -A +WT1 -D -V -GA +FN)
printf "20-component blob, %sx%s, 1 thread, best of %s (s):\n" "$W" "$H" "$RUNS"
printf "  rootray (bvh)    %.3f\n  rootray (embree) %.3f\n  povray %s %.3f\n" "$rr" "$rre" "$(povray --version 2>&1 | grep -m1 POV-Ray | awk "{print \$2}")" "$pov"
printf "  povray / rootray(bvh) = %.2f\n" "$(echo "$pov / $rr" | bc -l)"
if [ -n "${KEEP:-}" ]; then cp "$tmp"/*.png "$KEEP"/; fi
