#!/usr/bin/env bash
# The thesis's experiment (Kim 2003, chapter 4) on its three models:
#   COW (K=2, L=5), MUSHROOM (K=2, L=3), BALL (K=3, L=3, a 38 x 21 UV sphere);
#   static viewing from (0,0,1), then a change of view to (1,0,-1).
# Prints Table 4.4's columns (original and transmitted vertices and faces,
# gain) with bytes, beside the thesis's reported gains and beside Yang's flat
# scheme (every leaf's base sent on its own, no merge); then Table 4.8's for
# the change of view; then the surface distance of what was received.
# usage: bench/thesis_experiment.sh   (after scripts/build.sh and scripts/fetch-meshes.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/examples/vdpm ] && [ -x build/bench/view_quality ] || { echo "build first: scripts/build.sh" >&2; exit 1; }
cache="${VDPM_MESH_CACHE:-.cache/meshes}"
vdpm=build/examples/vdpm
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT

# BALL: 38 slices x 21 stacks = 762 vertices, 1520 faces, as in the thesis.
awk 'BEGIN {
  S = 38; T = 21; pi = atan2(0, -1);
  print "OFF"; print S * (T - 1) + 2, 2 * S * (T - 1), 0;
  print 0, 0, 1;
  for (i = 1; i < T; i++) for (j = 0; j < S; j++) {
    th = pi * i / T; ph = 2 * pi * j / S;
    printf "%.9f %.9f %.9f\n", sin(th) * cos(ph), sin(th) * sin(ph), cos(th) }
  print 0, 0, -1;
  south = S * (T - 1) + 1;
  for (j = 0; j < S; j++) print 3, 0, 1 + j, 1 + (j + 1) % S;
  for (i = 1; i + 1 < T; i++) for (j = 0; j < S; j++) {
    a = 1 + (i - 1) * S + j; b = 1 + i * S + j; c = 1 + i * S + (j + 1) % S; d = 1 + (i - 1) * S + (j + 1) % S;
    print 3, a, b, c; print 3, a, c, d }
  for (j = 0; j < S; j++) print 3, 1 + (T - 2) * S + j, south, 1 + (T - 2) * S + (j + 1) % S;
}' > "$work/ball.off"

# name, mesh, K, L, the thesis's Table 4.4 gain (the one legible column of
# our copy of the table; its face gains and counts did not survive extraction)
models=("COW data/cow.off 2 5 24.5" "MUSHROOM $cache/mushroom.off 2 3 23.8" "BALL $work/ball.off 3 3 33.4")

field() { grep -o "\"$1\":[0-9]*" | head -n 1 | cut -d: -f2; }

echo "Static viewing, view (0,0,1)    [Table 4.4]"
printf '%-9s %5s %5s %6s %6s %6s %6s %7s %7s %9s %9s %9s %8s\n' model K/L V F V_tx F_tx gainV gainF thesis bytes_full bytes_tx yang_tx merge_saves
for m in "${models[@]}"; do
  read -r name path k l tv <<<"$m"
  [ -s "$path" ] || { echo "$name: $path missing (run scripts/fetch-meshes.sh)"; continue; }
  "$vdpm" encode "$path" -o "$work/$name.vdpm" --k "$k" --levels "$l" >/dev/null 2>&1
  j="$("$vdpm" plan "$work/$name.vdpm" --view 0,0,1 --json)"
  y="$("$vdpm" plan "$work/$name.vdpm" --view 0,0,1 --no-merge --json)"
  awk -v n="$name" -v kl="$k/$l" -v v0="$(echo "$j" | field vertices_original)" -v f0="$(echo "$j" | field faces_original)" \
      -v v1="$(echo "$j" | field vertices_transmitted)" -v f1="$(echo "$j" | field faces_transmitted)" \
      -v bf="$(echo "$j" | field bytes_full)" -v bt="$(echo "$j" | field bytes_transmitted)" \
      -v yt="$(echo "$y" | field bytes_transmitted)" -v tv="$tv" 'BEGIN {
    printf "%-9s %5s %5d %6d %6d %6d %5.1f%% %5.1f%% %6.1f%% %9d %9d %9d %7.1f%%\n", n, kl, v0, f0, v1, f1,
      100 * (1 - v1 / v0), 100 * (1 - f1 / f0), tv, bf, bt, yt, 100 * (1 - bt / yt) }'
done

echo
echo "Dynamic viewing, view changed to (1,0,-1)    [Table 4.8]"
printf '%-9s %7s %8s %9s %9s %9s %8s\n' model leaves_more layers_added bytes_before bytes_added bytes_full V_after
for m in "${models[@]}"; do
  read -r name path k l tv <<<"$m"
  [ -s "$work/$name.vdpm" ] || continue
  j="$("$vdpm" plan "$work/$name.vdpm" --view 1,0,-1 --from 0,0,1 --json)"
  more="$(echo "$j" | grep -o '"layers_sent":[0-9]*' | awk -F: '$2 > 0 {n++} END {print n + 0}')"
  added="$(echo "$j" | grep -o '"layers_sent":[0-9]*' | awk -F: '{s += $2} END {print s + 0}')"
  printf '%-9s %7s %8s %9s %9s %9s %8s\n' "$name" "$more" "$added" "$(echo "$j" | field bytes_before)" \
    "$(echo "$j" | field bytes_transmitted)" "$(echo "$j" | field bytes_full)" "$(echo "$j" | field vertices_transmitted)"
done

echo
echo "Distance from the full-resolution surface to what was received (model units; faces facing the view)"
printf '%-9s %-22s %11s %11s %11s %11s %11s\n' model transmission rms_visible max_visible rms_front max_front half_step
for m in "${models[@]}"; do
  read -r name path k l tv <<<"$m"
  [ -s "$work/$name.vdpm" ] || continue
  printf '%-9s %-22s %11s %11s %11s %11s %11s\n' "$name" "static R=Rmax*cos" $(build/bench/view_quality "$work/$name.vdpm" 0,0,1)
  printf '%-9s %-22s %11s %11s %11s %11s %11s\n' "$name" "static visible-full" $(VDPM_VISIBLE_FULL=1 build/bench/view_quality "$work/$name.vdpm" 0,0,1)
  printf '%-9s %-22s %11s %11s %11s %11s %11s\n' "$name" "after change of view" $(build/bench/view_quality "$work/$name.vdpm" 1,0,-1 0,0,1)
done
