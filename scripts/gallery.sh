#!/bin/bash
# Renders every shipped scene (scenes/*.kdl) at 320x213, 2 spp, and tiles
# them with their names into docs/gallery.png (needs python3 with Pillow;
# scenes/assets.kdl needs the third-party assets, fetched first).
# Usage: scripts/gallery.sh [rootray binary]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BIN="${1:-$ROOT/target/release/rootray}"
OUT="$ROOT/target/gallery"
mkdir -p "$OUT"
"$ROOT/scripts/fetch-assets.sh"
for s in "$ROOT"/scenes/*.kdl; do
  n=$(basename "$s" .kdl)
  "$BIN" render "$s" -o "$OUT/$n.png" --width 320 --height 213 --spp 2 --quiet
done
python3 - "$OUT" "$ROOT/docs/gallery.png" <<'PY'
import sys, os
from PIL import Image, ImageDraw
src, dst = sys.argv[1], sys.argv[2]
names = sorted(f[:-4] for f in os.listdir(src) if f.endswith(".png"))
cols, w, h = 4, 320, 213
rows = (len(names) + cols - 1) // cols
sheet = Image.new("RGB", (cols * w, rows * h), (0, 0, 0))
draw = ImageDraw.Draw(sheet)
for i, n in enumerate(names):
    x, y = (i % cols) * w, (i // cols) * h
    sheet.paste(Image.open(os.path.join(src, n + ".png")).convert("RGB"), (x, y))
    draw.rectangle([x, y + h - 16, x + 7 * len(n) + 8, y + h], fill=(0, 0, 0))
    draw.text((x + 4, y + h - 14), n, fill=(235, 235, 235))
tmp = dst + ".tmp.png"
sheet.save(tmp)
os.replace(tmp, dst)
print(f"{dst}: {len(names)} scenes, {sheet.size[0]}x{sheet.size[1]}")
PY
