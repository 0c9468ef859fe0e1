#!/bin/sh
# Writes the files the validator and the real clients check, all made by `isokit bake` itself (and
# the fine mesh by `isokit extract` with the same filter), plus a manifest.json for
# tests/js/validate.mjs. Usage: bake_files.sh ISOKIT OUT_DIR
#   fine.glb            extract sample:torus:128x128x64, goss:4 (the clients' reference shading)
#   coarse_map.glb      bake of the same surface: 1 % of the faces, 1024^2 map (the clients turn the
#                       map off themselves for "coarse without map")
#   baked.gltf          the same bake as .gltf + .bin + baked_normal0.png beside it
#   baked_draco.glb, baked_meshopt.glb   compressed
#   two_iso.glb         bake --iso with two values: two meshes, each its own map and material
#   empty.glb           bake of an empty surface (a valid empty scene)
set -u
isokit="$1"
dir="$2"
rm -rf "$dir" && mkdir -p "$dir" || exit 1
torus="sample:torus:128x128x64 --gradient goss:4"
bake="$isokit bake $torus --faces 1% --texture-size 1024 --quiet"
run() {
    if ! "$@" > /dev/null; then
        echo "FAILED: $*" >&2
        exit 1
    fi
}
run "$isokit" extract $torus -o "$dir/fine.glb" --quiet
run $bake -o "$dir/coarse_map.glb"
run $bake -o "$dir/baked.gltf"
run $bake --draco -o "$dir/baked_draco.glb"
run $bake --meshopt -o "$dir/baked_meshopt.glb"
run "$isokit" bake sample:sphere:48x48x48 --iso 0.3,0.7 --faces 5% --texture-size 256 --quiet -o "$dir/two_iso.glb"
run "$isokit" bake sample:sphere:24x24x24 --iso 5 --texture-size 64 --quiet -o "$dir/empty.glb"
for f in fine.glb coarse_map.glb baked.gltf baked_normal0.png baked.bin; do
    [ -s "$dir/$f" ] || { echo "FAILED: $dir/$f was not written" >&2; exit 1; }
done
cat > "$dir/manifest.json" << 'EOF'
[
  {"file": "fine.glb", "compression": "none"},
  {"file": "coarse_map.glb", "compression": "none"},
  {"file": "baked.gltf", "compression": "none"},
  {"file": "baked_draco.glb", "compression": "draco"},
  {"file": "baked_meshopt.glb", "compression": "meshopt"},
  {"file": "two_iso.glb", "compression": "none"},
  {"file": "empty.glb", "compression": "none"}
]
EOF
