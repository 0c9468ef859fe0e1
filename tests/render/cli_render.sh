#!/bin/sh
# isokit render end to end: volumes (mesh and points, false colour), mesh and point files, and the
# usage and data errors. Usage: cli_render.sh ISOKIT WORK_DIR
set -u
isokit="$1"
dir="$2"
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail=0
check() { if ! eval "$2"; then echo "FAILED: $1" >&2; fail=1; fi; }
# Width and height from a PNG's IHDR chunk.
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{ printf "%dx%d", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8 }'; }

vol=sample:sphere:40x40x40
"$isokit" render "$vol" -o "$dir/vol.png" --size 320x240 --json > "$dir/vol.json"
check "render a volume" '[ $? -eq 0 ] && [ "$(png_size "$dir/vol.png")" = 320x240 ] && grep -q "\"triangles\"" "$dir/vol.json"'
"$isokit" render "$vol" -o "$dir/err.png" --size 200x200 --color-by error --json > "$dir/err.json"
check "false colour by error, legend beside" '[ $? -eq 0 ] && grep -q "\"p95\"" "$dir/err.json" && [ "$(png_size "$dir/err.png" | cut -dx -f1)" -gt 200 ]'
"$isokit" render "$vol" -o "$dir/pts.png" --size 200x200 --points --shadows --quiet > /dev/null
check "points of a volume" '[ $? -eq 0 ] && [ "$(png_size "$dir/pts.png")" = 200x200 ]'
"$isokit" extract "$vol" -o "$dir/s.ply" --quiet > /dev/null && "$isokit" render "$dir/s.ply" -o "$dir/ply.png" --size 160x120 --quiet > /dev/null
check "render a PLY mesh" '[ $? -eq 0 ] && [ "$(png_size "$dir/ply.png")" = 160x120 ]'
"$isokit" extract "$vol" -o "$dir/s.glb" --quiet > /dev/null && "$isokit" render "$dir/s.glb" -o "$dir/glb.png" --size 160x120 --quiet > /dev/null
check "render a GLB mesh" '[ $? -eq 0 ] && [ "$(png_size "$dir/glb.png")" = 160x120 ]'
"$isokit" points "$vol" -o "$dir/p.ply" --quiet > /dev/null && "$isokit" render "$dir/p.ply" -o "$dir/pply.png" --size 160x120 --quiet > /dev/null
check "render a PLY point file" '[ $? -eq 0 ] && [ "$(png_size "$dir/pply.png")" = 160x120 ]'

# compare: one row per filter in stats.csv, and Goss's filter beats the center difference on the
# torus (the paper's claim, measured against the analytic gradient).
"$isokit" compare sample:torus:64x64x32 --filters central,goss:4 --size 120x120 -o "$dir/cmp" --json > "$dir/cmp.json"
check "compare writes its report" '[ $? -eq 0 ] && [ -s "$dir/cmp/index.html" ] && [ -s "$dir/cmp/grid.png" ] && [ -s "$dir/cmp/response.svg" ] && [ -s "$dir/cmp/difference_central_vs_goss_4_7.png" ] && grep -q "\"report\"" "$dir/cmp.json"'
check "stats.csv: a header and one row per filter" '[ "$(wc -l < "$dir/cmp/stats.csv")" -eq 3 ]'
check "goss:4 has a smaller mean angular error than central on the torus" \
  'awk -F, "NR==2 { c = \$11 } NR==3 { g = \$11 } END { exit !(g > 0 && g < c) }" "$dir/cmp/stats.csv"'
# The filters share one extraction and one BVH, and each image is still exactly what isokit render
# draws of that filter's surface on its own (same default camera and lights).
"$isokit" render sample:torus:64x64x32 --gradient goss:4 --size 120x120 -o "$dir/goss4.png" --quiet > /dev/null
"$isokit" render sample:torus:64x64x32 --gradient central --size 120x120 -o "$dir/central.png" --quiet > /dev/null
check "compare's goss:4 image is byte for byte isokit render's" 'cmp -s "$dir/goss4.png" "$dir/cmp/goss_4_7.png"'
check "compare's central image is byte for byte isokit render's" 'cmp -s "$dir/central.png" "$dir/cmp/central.png"'
check "compare reports one shared extraction" 'grep -q "\"extract\"" "$dir/cmp.json" && awk -F, "NR>1 { t[\$7] = 1 } END { exit length(t) != 1 }" "$dir/cmp/stats.csv"'
# An empty surface (iso outside the range) has no error to report: not a mean of 0.
"$isokit" compare sample:sphere:20x20x20 --iso 5 --filters central,goss:4 --size 32x32 -o "$dir/cmpe" --json > "$dir/cmpe.json" 2> "$dir/cmpe.err"
check "compare of an empty surface warns and reports no error values" '[ $? -eq 0 ] && grep -q "outside the value range" "$dir/cmpe.err" && grep -q "\"error\": null" "$dir/cmpe.json" && awk -F, "NR>1 && \$11 != \"\" { bad = 1 } END { exit bad }" "$dir/cmpe/stats.csv"'
# auto in the list: resolved once the volume is read, compared under its own name.
"$isokit" compare sample:torus:56x56x30 --noise 0.05 --filters auto,central --difference auto,central --size 64x64 -o "$dir/cmpa" --json > "$dir/cmpa.json"
rc=$?
# auto's entry names a concrete filter, its image carries that name, and on this noisy torus the
# filter it chose beats the center difference.
auto_ok() {
  python3 - "$dir/cmpa.json" "$dir/cmpa" << 'PY'
import json, os, sys
filters = json.load(open(sys.argv[1]))["filters"]
auto = [f for f in filters if f["auto"]]
central = [f for f in filters if f["name"] == "central" and not f["auto"]]
assert len(auto) == 1 and len(central) == 1, "one auto and one central entry"
a = auto[0]
assert a["name"] not in ("", "auto"), a["name"]
assert a["image"].startswith("auto_" + a["name"].split(":")[0]), (a["image"], a["name"])
assert os.path.exists(os.path.join(sys.argv[2], a["image"])), a["image"]
assert a["error"]["mean"] < central[0]["error"]["mean"], (a["error"], central[0]["error"])
PY
}
check "compare resolves auto to a named filter that beats central here" '[ $rc -eq 0 ] && auto_ok && grep -q "Why auto chose" "$dir/cmpa/index.html"'
"$isokit" compare sample:torus:56x56x30 --filters auto,auto -o "$dir/cmpb" 2> /dev/null
check "auto listed twice is a usage error" '[ $? -eq 2 ]'
"$isokit" render sample:torus:56x56x30 --noise 0.05 -g auto --size 64x64 -o "$dir/auto.png" --json > "$dir/auto.json" 2> "$dir/auto.err"
rc=$?
chosen=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["filter"])' "$dir/auto.json" 2> /dev/null)
check "render --gradient auto names the chosen filter, the one compare chose" '[ $rc -eq 0 ] && [ -n "$chosen" ] && [ "$chosen" != auto ] && grep -q "auto chose $chosen" "$dir/auto.err" && python3 -c "import json, sys; assert [f[\"name\"] for f in json.load(open(sys.argv[1]))[\"filters\"] if f[\"auto\"]] == [sys.argv[2]]" "$dir/cmpa.json" "$chosen"'
"$isokit" compare sample:torus:64x64x32 --filters central,nonsense -o "$dir/cmp2" 2> "$dir/bad.err"
check "an unknown filter is a usage error" '[ $? -eq 2 ] && grep -q nonsense "$dir/bad.err"'

"$isokit" render "$vol" -o "$dir/bad.png" --size 0x5 2> "$dir/bad.err"
check "bad --size is a usage error" '[ $? -eq 2 ] && grep -q -- "--size" "$dir/bad.err" && [ ! -e "$dir/bad.png" ]'
"$isokit" render "$dir/s.ply" -o "$dir/bad.png" --color-by error 2> "$dir/bad.err"
check "--color-by error on a mesh file is a usage error" '[ $? -eq 2 ] && [ ! -e "$dir/bad.png" ]'
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n' > "$dir/broken.ply"
"$isokit" render "$dir/broken.ply" -o "$dir/bad.png" 2> "$dir/bad.err"
check "a broken file is a data error naming it" '[ $? -eq 1 ] && grep -q "broken.ply" "$dir/bad.err" && [ ! -e "$dir/bad.png" ]'
"$isokit" render "$vol" -o "$dir/missing/x.png" --quiet 2> "$dir/bad.err"
check "an unwritable output is a data error" '[ $? -eq 1 ] && grep -q "missing" "$dir/bad.err"'
exit $fail
