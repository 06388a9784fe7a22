#!/usr/bin/env bash
# Figures like the thesis's (Kim 2003, chapter 4), rendered with three.js in
# headless Chromium (bench/render/), into docs/figures/:
#   fig4_1..3_*_partitions.png  the partitions of COW, MUSHROOM and BALL by leaf
#   fig4_4..6_*_static.png      view (0,0,1): (a) seen from the viewer, (b) from behind
#   fig4_7..9_*_dynamic.png     seen from (1,0,-1): (a) before the change of view, (b) after
#   bunny_screen_space.png, dragon_screen_space.png: full resolution, the
#       1-pixel and the 4-pixel selections (eye 2.5 radii along +z, 60
#       degrees, 1024x768; `vdpm plan` prints their bytes)
# (bench/render_check.sh measures how far those selections move the
# silhouette.)
# usage: bench/figures.sh   (after scripts/build.sh and scripts/fetch-meshes.sh;
# installs Chromium and the npm packages it needs; the dragon when the mesh
# cache has it)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/examples/vdpm ] || { echo "build first: scripts/build.sh" >&2; exit 1; }
scripts/install-render-deps.sh
cache="${VDPM_MESH_CACHE:-.cache/meshes}"
vdpm=build/examples/vdpm
out=docs/figures
mkdir -p "$out"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
bench/ball.sh > "$work/ball.off"

jobs="$work/jobs.json"
echo "[" > "$jobs"
sep=""
job() { printf '%s%s\n' "$sep" "$1" >> "$jobs"; sep=","; }
camera() { printf '{"direction": [%s], "radii": %s, "fov": %s}' "$1" "$2" "$3"; }

# name, mesh, K, L, figure numbers (partitions, static, dynamic)
models=("cow data/cow.off 2 5 1 4 7" "mushroom $cache/mushroom.off 2 3 2 5 8" "ball $work/ball.off 3 3 3 6 9")
for m in "${models[@]}"; do
  read -r name path k l fp fs fd <<<"$m"
  f="$work/$name"
  "$vdpm" encode "$path" -o "$f.vdpm" --k "$k" --levels "$l" >/dev/null 2>&1
  "$vdpm" decode "$f.vdpm" -o "$f.full.ply" >/dev/null
  "$vdpm" stream "$f.vdpm" --view 0,0,1 -o "$f.s1.vdps" >/dev/null
  "$vdpm" stream "$f.vdpm" --view 1,0,-1 --mode dynamic --have "$f.s1.vdps" -o "$f.s2.vdps" >/dev/null
  "$vdpm" decode "$f.s1.vdps" -o "$f.static.ply" >/dev/null
  "$vdpm" decode "$f.s1.vdps" "$f.s2.vdps" -o "$f.dynamic.ply" >/dev/null
  job "{\"picture\": \"$out/fig4_${fp}_${name}_partitions.png\", \"meshes\": [\"$f.full.ply\"], \"camera\": $(camera 0,0,1 3.2 40), \"width\": 480, \"height\": 360}"
  job "{\"picture\": \"$out/fig4_${fs}_${name}_static.png\", \"meshes\": [\"$f.static.ply\"], \"camera\": $(camera 0,0,1 3.2 40), \"width\": 400, \"height\": 300}"
  job "{\"picture\": \"$out/fig4_${fs}_${name}_static_behind.png\", \"meshes\": [\"$f.static.ply\"], \"camera\": $(camera 0,0,-1 3.2 40), \"width\": 400, \"height\": 300}"
  job "{\"picture\": \"$out/fig4_${fd}_${name}_dynamic.png\", \"meshes\": [\"$f.static.ply\", \"$f.dynamic.ply\"], \"camera\": $(camera 1,0,-1 3.2 40), \"width\": 400, \"height\": 300}"
done

# The screen-space selections: eye 2.5 radii along +z, 60 degrees, 1024x768.
. bench/screen_space_selections.sh
for name in bunny dragon; do
  path="$cache/$name.obj"; [ -s "$path" ] || path="$cache/$name.ply"
  [ -s "$path" ] || { echo "$name: not in the mesh cache, skipped"; continue; }
  screen_space_selections "$name" "$path" "$work"
  f="$work/$name"
  job "{\"picture\": \"$out/${name}_screen_space.png\", \"meshes\": [\"$f.full.ply\", \"$f.p1.ply\", \"$f.p4.ply\"], \"camera\": {\"eye\": [$EYE], \"target\": [$CENTRE], \"fov\": 60}, \"width\": 400, \"height\": 300}"
done
echo "]" >> "$jobs"
node bench/render/render.mjs "$jobs"
echo "figures in $out/"
