#!/usr/bin/env bash
# The rendered check of the screen-space criterion (issue 16): the bunny and,
# when the mesh cache has it, the dragon, rendered by three.js in headless
# Chromium at full resolution and as `vdpm stream --pixel-error P` selects
# them, for P = 1 and 4, from the same camera (eye 2.5 bounding radii along
# +z, 60 degrees, 1024x768). Fails when the silhouette or the depth
# criterion (bench/render/render.mjs's header: each shown surface point's
# distance to the other mesh, in pixels at its depth) moves by more than
# P + 1 pixels, on an empty frame or a page error, and first when the
# measures miss a known answer (bench/render/synthetic_check.mjs: a plane
# moved along its normal, a sphere and an inscribed polyhedron).
# usage: bench/render_check.sh   (after scripts/build.sh and scripts/fetch-meshes.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-render-deps.sh
cache="${VDPM_MESH_CACHE:-.cache/meshes}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
node bench/render/synthetic_check.mjs
. bench/screen_space_selections.sh
jobs="$work/jobs.json"
echo "[" > "$jobs"
sep=""
for name in bunny dragon; do
  mesh="$cache/$name.obj"; [ -s "$mesh" ] || mesh="$cache/$name.ply"
  [ -s "$mesh" ] || { echo "$name: not in the mesh cache, not checked"; continue; }
  screen_space_selections "$name" "$mesh" "$work"
  for p in 1 4; do
    printf '%s{"compare": ["%s", "%s"], "camera": {"eye": [%s], "target": [%s], "fov": 60}, "width": 1024, "height": 768}\n' \
      "$sep" "$work/$name.full.ply" "$work/$name.p$p.ply" "$EYE" "$CENTRE" >> "$jobs"
    sep=","
  done
done
echo "]" >> "$jobs"
node bench/render/render.mjs "$jobs" > "$work/results"
status=0
while IFS= read -r line; do
  name="$(basename "$(echo "$line" | grep -o '"selection":"[^"]*"' | cut -d'"' -f4)" .ply)"
  p="${name##*.p}"
  silhouette="$(echo "$line" | grep -o '"silhouette_px":[0-9.e+-]*' | cut -d: -f2)"
  depth="$(echo "$line" | grep -o '"depth_px":[0-9.e+-]*' | cut -d: -f2)"
  differing="$(echo "$line" | grep -o '"pixels_differing":[0-9]*' | cut -d: -f2)"
  worst_leaf="$(echo "$line" | grep -o '"depth_worst":{[^}]*' | grep -o '"leaf":[0-9]*' | cut -d: -f2)"
  verdict="$(awk -v s="$silhouette" -v d="$depth" -v p="$p" 'BEGIN { print (s <= p + 1 && d <= p + 1) ? "ok" : "FAIL" }')"
  printf '%-12s P=%s  silhouette moved %6.2f px, depth %6.2f px (leaf %s; limit %d)  %s;  pixels differing %6d\n' \
    "${name%%.*}" "$p" "$silhouette" "$depth" "$worst_leaf" "$((p + 1))" "$verdict" "$differing"
  [ "$verdict" = ok ] || status=1
done < "$work/results"
exit $status
