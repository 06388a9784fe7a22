#!/usr/bin/env bash
# Attributes through the command line and glTF out: every .glb written here
# (vdpm decode -o x.glb, mesh_convert of real meshes with normals, colours,
# texture coordinates and materials, of glTF inputs, of gltfpack's
# EXT_meshopt_compression output) must pass the Khronos glTF validator with
# no error; vdpm encode names each attribute it drops; bad glTF inputs give
# one error line.
# usage: gltf_test.sh PATH/TO/vdpm PATH/TO/mesh_convert SOURCE_DIR
set -u
vdpm="$1"; convert="$2"; src="$3"
validator="$src/examples/gltf_validator"
[ -d "$validator/node_modules/gltf-validator" ] || { echo "FAIL: no glTF validator (run scripts/install-render-deps.sh)"; exit 1; }
corpus="${VDPM_MESH_CACHE:-$src/.cache/meshes}/assimp"
[ -d "$corpus" ] || { echo "FAIL: no corpus at $corpus (run scripts/fetch-meshes.sh)"; exit 1; }
command -v gltfpack >/dev/null || { echo "FAIL: no gltfpack (run scripts/install-deps.sh)"; exit 1; }
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fails=0; passes=0
ok()  { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }

# decode -o x.glb: one primitive per leaf.
"$vdpm" encode "$src/data/cow.off" -o "$work/cow.vdpm" --k 2 --levels 3 >/dev/null 2>&1 && ok || bad "encode cow"
"$vdpm" decode "$work/cow.vdpm" -o "$work/cow_full.glb" >/dev/null && ok || bad "decode -o glb"
"$vdpm" decode "$work/cow.vdpm" -o "$work/cow_part.glb" --select 0:full,3:1 >/dev/null && ok || bad "decode subset -o glb"
leaves="$(grep -ao '"leaf":[0-9]*' "$work/cow_full.glb" | sort -u | wc -l)"
[ "$leaves" = 8 ] && ok || bad "cow_full.glb has $leaves leaf primitives, want 8"
# The glb decodes back to the same triangles as the PLY.
"$vdpm" decode "$work/cow.vdpm" -o "$work/cow_full.ply" >/dev/null
a="$("$convert" "$work/cow_full.glb" "$work/a.obj" 2>/dev/null | sed 's/ -> .*//; s/^[^:]*: //')"
b="$("$convert" "$work/cow_full.ply" "$work/b.obj" 2>/dev/null | sed 's/ -> .*//; s/^[^:]*: //')"
[ -n "$a" ] && [ "$a" = "$b" ] && ok || bad "cow glb reads back as '$a', ply as '$b'"

# Real meshes with attributes (assimp's test models) to .glb, and back.
for f in PLY_Wuson.ply OBJ_spider.obj OBJ_cube_with_vertexcolors.obj OBJ_cube_usemtl.obj PLY_float-color.ply PLY_cube_uv.ply; do
  "$convert" "$corpus/$f" "$work/${f%.*}.glb" > "$work/${f%.*}.txt" 2>&1 && ok || bad "convert $f: $(cat "$work/${f%.*}.txt")"
done
grep -q "normals (per vertex), texture coordinates (per vertex)" "$work/PLY_Wuson.txt" && ok || bad "Wuson: $(cat "$work/PLY_Wuson.txt")"
grep -q "normals (per corner), texture coordinates (per corner), material indices (4 materials)" "$work/OBJ_spider.txt" && ok || bad "spider: $(cat "$work/OBJ_spider.txt")"
grep -q "colours (RGB, per vertex)" "$work/OBJ_cube_with_vertexcolors.txt" && ok || bad "coloured cube: $(cat "$work/OBJ_cube_with_vertexcolors.txt")"
"$convert" "$work/OBJ_spider.glb" "$work/spider_again.glb" > "$work/again.txt" 2>&1 && ok || bad "glb to glb"
grep -q "974 vertices, 1368 triangles, normals (per vertex), texture coordinates (per vertex), material indices (4 materials)" "$work/again.txt" && ok || bad "spider glb reads back as: $(cat "$work/again.txt")"
# EXT_meshopt_compression and KHR_mesh_quantization, as gltfpack writes them.
gltfpack -i "$work/PLY_Wuson.glb" -o "$work/wuson_meshopt.glb" -cc >/dev/null 2>&1 && ok || bad "gltfpack"
"$convert" "$work/wuson_meshopt.glb" "$work/wuson_meshopt.ply" > "$work/mo.txt" 2>&1 && grep -q "11184 vertices, 3732 triangles, normals" "$work/mo.txt" && ok || bad "meshopt input: $(cat "$work/mo.txt")"

# Validate every .glb written above.
report="$(cd "$validator" && node validate.mjs "$work"/*.glb)"; rc=$?
[ $rc -eq 0 ] && ok || bad "validator: $report"
echo "$report" | sed 's|^.*/||'

# encode keeps attributes (format 2), per corner at seams, and names what it
# cannot keep; --per-vertex-attributes counts the vertices that keep one
# value of several; format 1 and --no-attributes name each attribute as
# dropped; a glTF input says what it merged.
"$vdpm" encode "$corpus/OBJ_spider.obj" -o "$work/spider.vdpm" >/dev/null 2>"$work/enc.err" && ok || bad "encode spider: $(cat "$work/enc.err")"
grep -qE "dropped(:| as asked)" "$work/enc.err" && bad "something dropped: $(cat "$work/enc.err")" || ok
grep -q "carry several values" "$work/enc.err" && bad "a seam warning with per-corner values: $(cat "$work/enc.err")" || ok
"$vdpm" info "$work/spider.vdpm" | grep -qF "attributes: normals (10 bits, per corner), texture coordinates (12 bits, per corner), materials (2 bits, per corner)" && ok ||
  bad "spider's attributes are not per corner: $("$vdpm" info "$work/spider.vdpm" | head -3)"
"$vdpm" info "$work/spider.vdpm" | grep -qF "materials: 4 ('HLeibTex', 'Skin', 'BeinTex', 'Augentex'), 0 images" && ok ||
  bad "spider's materials: $("$vdpm" info "$work/spider.vdpm" | head -4)"
"$vdpm" encode "$corpus/OBJ_spider.obj" -o "$work/spider_pv.vdpm" --per-vertex-attributes >/dev/null 2>"$work/enc.err" && ok || bad "encode spider per vertex"
for w in "normals: 156 vertices carry several values (texture seams or hard edges)" \
         "texture coordinates: 164 vertices carry several values (texture seams or hard edges)"; do
  grep -qF "$w" "$work/enc.err" && ok || bad "no warning '$w': $(cat "$work/enc.err")"
done
"$vdpm" encode "$corpus/OBJ_spider.obj" -o "$work/spider1.vdpm" --format 1 >/dev/null 2>"$work/enc.err" && ok || bad "encode spider v1"
for a in "normals (per corner)" "texture coordinates (per corner)" "material indices (4 materials)"; do
  grep -qF "vdpm: warning: $corpus/OBJ_spider.obj: $a dropped: format 1 codes positions and faces only" "$work/enc.err" && ok || bad "no warning for $a: $(cat "$work/enc.err")"
done
"$vdpm" encode "$corpus/OBJ_cube_with_vertexcolors.obj" -o "$work/cube.vdpm" >/dev/null 2>"$work/enc.err"
grep -q "colours" "$work/enc.err" && bad "a colour warning for per-vertex colours: $(cat "$work/enc.err")" || ok
"$vdpm" decode "$work/cube.vdpm" -o "$work/cube.ply" >/dev/null && grep -aq "property [a-z]* red" "$work/cube.ply" && ok || bad "decoded cube has no colours"
"$vdpm" encode "$corpus/OBJ_cube_with_vertexcolors.obj" -o "$work/cube0.vdpm" --no-attributes >/dev/null 2>"$work/enc.err"
grep -qF "colours (RGB, per vertex) dropped: --no-attributes" "$work/enc.err" && ok || bad "no colour warning: $(cat "$work/enc.err")"
# Decoded attributes as glTF: valid files with normals and texture coordinates.
mkdir -p "$work/decoded"
"$vdpm" decode "$work/spider.vdpm" -o "$work/decoded/spider.glb" >/dev/null && ok || bad "decode to glb"
"$vdpm" decode "$work/spider.vdpm" --select base -o "$work/decoded/spider_base.glb" >/dev/null && ok || bad "decode base to glb"
report="$(cd "$validator" && node validate.mjs "$work"/decoded/*.glb)" && ok || bad "validator (decoded): $report"
"$convert" "$work/decoded/spider.glb" "$work/decoded/spider.ply" > "$work/dec.txt" 2>&1 && grep -q "normals (per vertex), texture coordinates (per vertex), material indices (4 materials)" "$work/dec.txt" && ok || bad "decoded spider reads back as: $(cat "$work/dec.txt")"
# Materials and textures through the format: glTF's BoxTextured (one
# material, a PNG base colour texture) comes back with its image, the
# spider's four materials per face as the input had them.
boxtex="${VDPM_MESH_CACHE:-$src/.cache/meshes}/gltf/BoxTextured/BoxTextured.gltf"
"$vdpm" encode "$boxtex" -o "$work/box.vdpm" >/dev/null 2>"$work/enc.err" && ok || bad "encode BoxTextured: $(cat "$work/enc.err")"
"$vdpm" info "$work/box.vdpm" | grep -qF "materials: 1 ('Texture'), 1 images" && ok || bad "BoxTextured's materials: $("$vdpm" info "$work/box.vdpm" | head -4)"
"$vdpm" decode "$work/box.vdpm" -o "$work/decoded/box.glb" >/dev/null && ok || bad "decode BoxTextured"
png_in="$(md5sum < "${boxtex%/*}/CesiumLogoFlat.png")"
"$convert" "$work/decoded/box.glb" "$work/box_again.glb" > "$work/box.txt" 2>&1 && grep -q "material indices (1 materials, 1 textures)" "$work/box.txt" && ok || bad "BoxTextured decoded: $(cat "$work/box.txt")"
python3 - "$work/decoded/box.glb" "$png_in" <<'PY' && ok || bad "BoxTextured's texture did not come back byte for byte"
import hashlib, json, struct, sys
b = open(sys.argv[1], 'rb').read()
n = struct.unpack('<I', b[12:16])[0]
doc = json.loads(b[20:20 + n])
binary = b[20 + n + 8:]
view = doc['bufferViews'][doc['images'][0]['bufferView']]
png = binary[view.get('byteOffset', 0):view.get('byteOffset', 0) + view['byteLength']]
assert doc['materials'][0]['pbrMetallicRoughness']['baseColorTexture']['index'] == 0
sys.exit(0 if hashlib.md5(png).hexdigest() + '  -' == sys.argv[2] else 1)
PY
"$vdpm" decode "$work/spider.vdpm" -o "$work/spider_out.obj" >/dev/null && ok || bad "decode spider to obj"
"$convert" "$corpus/OBJ_spider.obj" "$work/spider_in.obj" >/dev/null 2>&1
# Faces per material: the input's less those the repair dropped (56
# degenerate faces: encode's warning), none moved to another material.
count() { awk -v m="$2" '/^usemtl /{on = ($2 == m)} on && /^f /{n++} END{print n + 0}' "$1"; }
lost=0
for m in HLeibTex Skin BeinTex Augentex; do
  i="$(count "$work/spider_in.obj" "$m")"; o="$(count "$work/spider_out.obj" "$m")"
  [ "$o" -gt 0 ] && [ "$o" -le "$i" ] && ok || bad "material $m: $i faces in, $o out"
  lost=$((lost + i - o))
done
[ "$lost" = 56 ] && ok || bad "faces lost across materials: $lost, want the 56 degenerate ones"
report="$(cd "$validator" && node validate.mjs "$work"/decoded/box.glb)" && ok || bad "validator (BoxTextured): $report"
# An OBJ with its material library and JPEG textures beside it (the
# spider as assimp ships it): each used material's map_Kd comes back in
# the glb, byte for byte.
objdir="${VDPM_MESH_CACHE:-$src/.cache/meshes}/obj/spider"
"$vdpm" encode "$objdir/spider.obj" -o "$work/spider_tex.vdpm" >/dev/null 2>"$work/enc.err" && ok || bad "encode textured spider: $(cat "$work/enc.err")"
grep -qE "not read|left out" "$work/enc.err" && bad "textured spider lost something: $(cat "$work/enc.err")" || ok
"$vdpm" info "$work/spider_tex.vdpm" | grep -qF "materials: 4 ('HLeibTex', 'Skin', 'BeinTex', 'Augentex'), 4 images" && ok ||
  bad "textured spider's materials: $("$vdpm" info "$work/spider_tex.vdpm" | sed -n 3p)"
"$vdpm" info "$work/spider_tex.vdpm" --json | grep -qF '"materials":4,"images":4' && ok || bad "info --json lacks the material counts"
"$vdpm" decode "$work/spider_tex.vdpm" -o "$work/decoded/spider_tex.glb" >/dev/null && ok || bad "decode textured spider"
python3 - "$work/decoded/spider_tex.glb" "$objdir" <<'PY' && ok || bad "textured spider's images are not the input's JPEGs"
import json, struct, sys
b = open(sys.argv[1], 'rb').read()
n = struct.unpack('<I', b[12:16])[0]
doc = json.loads(b[20:20 + n])
binary = b[20 + n + 8:]
want = {'HLeibTex': 'SpiderTex.jpg', 'Skin': 'wal67ar_small.jpg', 'BeinTex': 'drkwood2.jpg', 'Augentex': 'engineflare1.jpg'}
for m in doc['materials']:
    image = doc['images'][doc['textures'][m['pbrMetallicRoughness']['baseColorTexture']['index']]['source']]
    view = doc['bufferViews'][image['bufferView']]
    got = binary[view.get('byteOffset', 0):view.get('byteOffset', 0) + view['byteLength']]
    assert image['mimeType'] == 'image/jpeg' and got == open(sys.argv[2] + '/' + want[m['name']], 'rb').read(), m['name']
PY
report="$(cd "$validator" && node validate.mjs "$work"/decoded/spider_tex.glb)" && ok || bad "validator (textured spider): $report"
"$vdpm" encode "$work/PLY_Wuson.glb" -o "$work/wuson.vdpm" >/dev/null 2>"$work/enc.err" && ok || bad "encode glb: $(cat "$work/enc.err")"
grep -qF "vdpm: note: $work/PLY_Wuson.glb: glTF: one mesh instance, 1 triangle primitive(s)" "$work/enc.err" && ok || bad "no glTF note: $(cat "$work/enc.err")"
"$vdpm" encode "$src/data/cow.off" -o "$work/cow2.vdpm" >/dev/null 2>"$work/enc.err"; grep -q "dropped" "$work/enc.err" && bad "warning for a mesh without attributes" || ok

# Bad glTF: one error line, no output.
expect_error() {
  local what="$1" needle="$2"; shift 2
  rm -f "$work/out.vdpm"
  local err; err="$("$@" 2>&1 >/dev/null)"; local rc=$?
  [ $rc -ne 0 ] || { bad "$what: exit 0"; return; }
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || { bad "$what: not one line: $err"; return; }
  case "$err" in *"$needle"*) ;; *) bad "$what: '$err' lacks '$needle'"; return;; esac
  [ ! -e "$work/out.vdpm" ] && ok || bad "$what: left a file"
}
head -c 200 "$work/PLY_Wuson.glb" > "$work/truncated.glb"
printf '{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"bufferView":3,"componentType":5126,"count":3,"type":"VEC3"}]}' > "$work/noview.gltf"
printf '{"asset":{"version":"2.0"}' > "$work/broken.gltf"
expect_error "truncated glb" "glTF: " "$vdpm" encode "$work/truncated.glb" -o "$work/out.vdpm"
expect_error "missing bufferView" "glTF: " "$vdpm" encode "$work/noview.gltf" -o "$work/out.vdpm"
expect_error "broken JSON" "glTF: " "$vdpm" encode "$work/broken.gltf" -o "$work/out.vdpm"

echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
