#!/bin/sh
# isokit render and compare on baked glTF (isokit bake): the normal map decoded as glTF clients do,
# fine mesh / coarse + map / coarse without map under one camera, multi-iso renders, and the bad
# inputs (a missing or corrupt normal map, TEXCOORD_0 without TANGENT). Usage: cli_render_baked.sh ISOKIT WORK_DIR
set -u
isokit="$1"
dir="$2"
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail=0
check() { if ! eval "$2"; then echo "FAILED: $1" >&2; fail=1; fi; }
# A number from a JSON file: json FILE 'python expression on j'.
json() { python3 -c "import json, sys; j = json.load(open(sys.argv[1])); print($2)" "$1"; }

vol=sample:torus:96x96x48
"$isokit" bake "$vol" --gradient goss:4 --faces 2% --texture-size 512 -o "$dir/t.glb" --quiet > /dev/null
check "bake the torus" '[ $? -eq 0 ] && [ -s "$dir/t.glb" ]'

# The baked file beside the fine mesh, from the same camera: the map must at least halve the mean
# per-pixel angle between what the coarse mesh shades and what the fine mesh shades.
"$isokit" compare "$vol" --filters goss:4 --baked "$dir/t.glb" --size 256x256 -o "$dir/cmp" --json > "$dir/cmp.json"
check "compare --baked writes its panels" '[ $? -eq 0 ] && [ -s "$dir/cmp/grid_baked.png" ] && [ -s "$dir/cmp/baked_map.png" ] && [ -s "$dir/cmp/baked_no_map.png" ] && grep -q "Baked file" "$dir/cmp/index.html"'
with=$(json "$dir/cmp.json" 'j["baked"]["angle_with_map"]["mean"]')
without=$(json "$dir/cmp.json" 'j["baked"]["angle_without_map"]["mean"]')
echo "per-pixel mean angle to the fine mesh: coarse + map $with, coarse without map $without degrees"
check "coarse + map at least halves the per-pixel angle of coarse without map" \
  'python3 -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(not (a > 0 and 2 * a <= b))" "$with" "$without"'
check "the pixels compared cover the torus" '[ "$(json "$dir/cmp.json" "j[\"baked\"][\"angle_with_map\"][\"pixels\"]")" -gt 10000 ]'

# isokit render decodes the map; --no-normal-map shows the coarse mesh's own normals; the per-pixel
# normals (PFM) differ accordingly.
"$isokit" render "$dir/t.glb" -o "$dir/map.png" --size 200x200 --output-normals "$dir/map.pfm" --json > "$dir/map.json"
check "render a baked GLB with its map" '[ $? -eq 0 ] && [ "$(json "$dir/map.json" "j[\"normal_map\"]")" = True ] && [ "$(head -c 2 "$dir/map.pfm")" = PF ] && [ "$(wc -c < "$dir/map.pfm")" -eq $((200 * 200 * 12 + 16)) ]'
"$isokit" render "$dir/t.glb" -o "$dir/nomap.png" --size 200x200 --no-normal-map --quiet > /dev/null
check "--no-normal-map renders the same file without the map" '[ $? -eq 0 ] && ! cmp -s "$dir/map.png" "$dir/nomap.png"'
check "--no-normal-map applies to mesh files only (exit 2)" \
  '"$isokit" render "$vol" -o "$dir/x.png" --no-normal-map --quiet 2> /dev/null; [ $? -eq 2 ] && [ ! -e "$dir/x.png" ]'

# A .gltf keeps its map beside it: missing, corrupt, or a mesh without TANGENT are errors (exit 1,
# nothing written) that name the file; --no-normal-map still renders the last two.
mkdir -p "$dir/g" && "$isokit" bake "$vol" --faces 2% --texture-size 256 -o "$dir/g/t.gltf" --quiet > /dev/null
png="$dir/g/t_normal0.png"
check "bake a .gltf with its map beside it" '[ -s "$dir/g/t.gltf" ] && [ -s "$png" ]'
"$isokit" render "$dir/g/t.gltf" -o "$dir/g.png" --size 120x120 --quiet > /dev/null
check "render the .gltf" '[ $? -eq 0 ] && [ -s "$dir/g.png" ]'
cp "$png" "$dir/good.png"
printf 'not a png' > "$png"
"$isokit" render "$dir/g/t.gltf" -o "$dir/bad.png" --size 120x120 --quiet 2> "$dir/bad.err"
check "a corrupt normal map: exit 1, a message naming it, nothing written" '[ $? -eq 1 ] && grep -q "does not decode" "$dir/bad.err" && grep -q "$(basename "$png")" "$dir/bad.err" && [ ! -e "$dir/bad.png" ]'
"$isokit" render "$dir/g/t.gltf" -o "$dir/bad_nomap.png" --size 120x120 --no-normal-map --quiet > /dev/null
check "a corrupt normal map with --no-normal-map renders" '[ $? -eq 0 ] && [ -s "$dir/bad_nomap.png" ]'
rm -f "$png"
"$isokit" render "$dir/g/t.gltf" -o "$dir/missing.png" --size 120x120 --quiet 2> "$dir/missing.err"
check "a missing normal map: exit 1, a message naming it, nothing written" '[ $? -eq 1 ] && grep -q "$(basename "$png")" "$dir/missing.err" && [ ! -e "$dir/missing.png" ]'
cp "$dir/good.png" "$png"
python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
for m in d['meshes']:
    for p in m['primitives']:
        p['attributes'].pop('TANGENT', None)
json.dump(d, open(sys.argv[1], 'w'))" "$dir/g/t.gltf"
"$isokit" render "$dir/g/t.gltf" -o "$dir/notan.png" --size 120x120 --quiet 2> "$dir/notan.err"
check "TEXCOORD_0 without TANGENT: exit 1, a message saying so, nothing written" '[ $? -eq 1 ] && grep -q "no TANGENT" "$dir/notan.err" && [ ! -e "$dir/notan.png" ]'
"$isokit" compare "$vol" --filters goss:4 --baked "$dir/g/t.gltf" --size 64x64 -o "$dir/cmpbad" --quiet 2> /dev/null
check "compare --baked of a file without tangents: exit 1, no report folder" '[ $? -eq 1 ] && [ ! -e "$dir/cmpbad" ]'

# Several iso values: one surface each, in the scene palette, the outer ones translucent so that the
# inner one shows; the default camera frames them all.
"$isokit" render sample:sphere:48x48x48 --iso 0.3,0.7 -o "$dir/two.png" --size 160x160 --json > "$dir/two.json"
check "render two iso values" '[ $? -eq 0 ] && [ "$(json "$dir/two.json" "len(j[\"surfaces\"])")" -eq 2 ] && [ "$(json "$dir/two.json" "sorted(s[\"opacity\"] for s in j[\"surfaces\"])[1]")" = 1.0 ]'
"$isokit" render sample:sphere:48x48x48 --iso 0.3,0.7 -o "$dir/two_opaque.png" --size 160x160 --opacity 1 --quiet > /dev/null
check "the inner surface shows through the outer one" '[ $? -eq 0 ] && ! cmp -s "$dir/two.png" "$dir/two_opaque.png"'
check "--points with several iso values is a usage error" \
  '"$isokit" render sample:sphere:48x48x48 --iso 0.3,0.7 --points -o "$dir/y.png" --quiet 2> /dev/null; [ $? -eq 2 ] && [ ! -e "$dir/y.png" ]'
exit $fail
