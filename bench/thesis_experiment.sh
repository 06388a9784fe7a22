#!/usr/bin/env bash
# The thesis's experiment (Kim 2003, chapter 4) on its three models:
#   COW (K=2, L=5), MUSHROOM (K=2, L=3), BALL (K=3, L=3; a 38 x 21 UV sphere
#   with the thesis's BALL's counts, since its shape is not given);
#   static viewing from (0,0,1), then a change of view to (1,0,-1) (the
#   captions' view; the text's (1,0,1) is in Table 4.8 too).
# Prints, under this project's rules and under the thesis's text (vdpm
# --thesis; docs/thesis.md), the per-partition Tables 4.1-4.3 and 4.5-4.7,
# Table 4.4 (transmitted vertices and faces counted both as decoded and as
# the thesis counts pieces, bytes beside Yang's flat scheme) and Table 4.8,
# each beside the figures the thesis published (bench/thesis_published.txt);
# then the surface distance of what was received. The README's copy of this
# output is checked against it (bench/readme_figures.sh).
# usage: bench/thesis_experiment.sh   (after scripts/build.sh and scripts/fetch-meshes.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/examples/vdpm ] && [ -x build/bench/view_quality ] && [ -x build/bench/thesis_tables ] || { echo "build first: scripts/build.sh" >&2; exit 1; }
cache="${VDPM_MESH_CACHE:-.cache/meshes}"
vdpm=build/examples/vdpm
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT

bench/ball.sh > "$work/ball.off"

# name, mesh, K, L
models=("COW data/cow.off 2 5" "MUSHROOM $cache/mushroom.off 2 3" "BALL $work/ball.off 3 3")

files=()
for m in "${models[@]}"; do
  read -r name path k l <<<"$m"
  [ -s "$path" ] || { echo "$name: $path missing (run scripts/fetch-meshes.sh)" >&2; exit 1; }
  "$vdpm" encode "$path" -o "$work/$name.vdpm" --k "$k" --levels "$l" >/dev/null 2>&1
  files+=("$name=$work/$name.vdpm")
done
# The per-partition tables (4.1-4.3, 4.5-4.7), Table 4.4 and Table 4.8 under
# the project's rules and the thesis's text, beside what the thesis published.
build/bench/thesis_tables bench/thesis_published.txt "${files[@]}"

echo
echo "Distance from the full-resolution surface to what was received (model units; faces facing the view)"
printf '%-9s %-22s %11s %11s %11s %11s %11s\n' model transmission rms_visible max_visible rms_front max_front half_step
for m in "${models[@]}"; do
  read -r name path k l <<<"$m"
  printf '%-9s %-22s %11s %11s %11s %11s %11s\n' "$name" "static R=Rmax*cos" $(build/bench/view_quality "$work/$name.vdpm" 0,0,1)
  printf '%-9s %-22s %11s %11s %11s %11s %11s\n' "$name" "static visible-full" $(VDPM_VISIBLE_FULL=1 build/bench/view_quality "$work/$name.vdpm" 0,0,1)
  printf '%-9s %-22s %11s %11s %11s %11s %11s\n' "$name" "after change of view" $(build/bench/view_quality "$work/$name.vdpm" 1,0,-1 0,0,1)
done
