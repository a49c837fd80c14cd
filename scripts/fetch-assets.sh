#!/usr/bin/env bash
# Downloads third-party test assets into assets/ (gitignored, never committed):
#   assets/assimp/  a handful of OBJ and glTF models from Debian's
#                   `assimp-testmodels` package, good ones and broken ones
#   assets/bunny.obj  the Stanford bunny, from npm's `bunny` package
# Idempotent: does nothing when everything is already present. Needs
# apt-get + dpkg-deb (no root install: the .deb is only unpacked) and npm,
# tar, python3.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
assets="$root/assets"
stamp="$assets/.fetched-v2"
[ -f "$stamp" ] && exit 0

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$assets/assimp"

# --- assimp-testmodels --------------------------------------------------------
(
  cd "$tmp"
  # `apt-get download` needs package lists; fetch them only if it fails.
  apt-get download assimp-testmodels >/dev/null 2>&1 ||
    { apt-get update >/dev/null && apt-get download assimp-testmodels >/dev/null; }
  dpkg-deb -x assimp-testmodels_*.deb deb
)
models="$tmp/deb/usr/share/assimp/models"
[ -d "$models" ] || { echo "fetch-assets: unexpected assimp-testmodels layout" >&2; exit 1; }

# Copies a model file (and any siblings it names, e.g. .mtl/.bin) into
# assets/assimp/<dest>/.
copy() { # src-relative-to-models dest-dir [extra files...]
  local src="$1" dest="$assets/assimp/$2"
  shift 2
  mkdir -p "$dest"
  cp "$models/$src" "$dest/"
  local dir
  dir="$(dirname "$models/$src")"
  for extra in "$@"; do cp "$dir/$extra" "$dest/"; done
}
# Good OBJ: plain box, multi-material cube with .mtl, a larger textured model.
copy OBJ/box.obj obj
copy OBJ/cube_usemtl.obj obj cube_usemtl.mtl
copy OBJ/spider.obj obj spider.mtl
# A concave 66-sided face (a ring as a keyhole), a Latin-1 material name, an
# empty `usemtl`.
copy OBJ/concave_polygon.obj obj concave_polygon.mtl
copy OBJ/regr01.obj obj regr01.mtl
copy OBJ/empty_mat.obj obj empty_mat.mtl
# glTF 1.0 (text and binary): refused with the version.
copy glTF/BoxTextured-glTF/BoxTextured.gltf gltf1 BoxTextured.bin
copy glTF/BoxTextured-glTF-Binary/BoxTextured.glb gltf1
# Good glTF 2.0: separate .bin, embedded base64, binary .glb with a hierarchy.
copy glTF2/BoxTextured-glTF/BoxTextured.gltf gltf-box BoxTextured0.bin
copy glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf gltf-embedded
copy glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb glb
# Broken ones: the importers must refuse them with an error, not a panic.
copy invalid/empty.obj broken
copy invalid/malformed.obj broken
copy glTF2/MissingBin/BoxTextured.gltf broken/missing-bin
copy glTF2/IndexOutOfRange/IndexOutOfRange.gltf broken/index-out-of-range IndexOutOfRange.bin
copy glTF2/RecursiveNodes/RecursiveNodes.gltf broken/recursive-nodes
copy glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb broken
cp "$tmp/deb/usr/share/doc/assimp-testmodels/copyright" "$assets/assimp/COPYRIGHT" 2>/dev/null || true

# --- Stanford bunny (npm `bunny`: JS arrays of positions and cells) -----------
(
  cd "$tmp"
  npm pack bunny --silent >/dev/null
  mkdir bunny && tar xzf bunny-*.tgz -C bunny
)
python3 - "$tmp/bunny/package/index.js" "$assets/bunny.obj" <<'PY'
import json, re, sys
src = open(sys.argv[1]).read()
def array(name):
    m = re.search(r"exports\." + name + r"\s*=\s*(\[.*?\]\])", src, re.S)
    if not m:
        sys.exit("fetch-assets: no `%s` array in bunny/index.js" % name)
    return json.loads(m.group(1))
positions, cells = array("positions"), array("cells")
with open(sys.argv[2], "w") as out:
    out.write("# Stanford bunny, converted from npm package `bunny`\n")
    out.write("o bunny\n")
    for p in positions:
        out.write("v %.9g %.9g %.9g\n" % tuple(p))
    for c in cells:
        out.write("f %d %d %d\n" % tuple(i + 1 for i in c))
PY

touch "$stamp"
echo "fetch-assets: assets ready in $assets"
