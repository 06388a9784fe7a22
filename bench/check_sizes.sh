#!/usr/bin/env bash
# Size check: recomputes the rows of bench/results.csv (the bundled cow, and
# the bunny and the dragon when the mesh cache has them, as it does in CI)
# and fails if any figure differs, so the table the README shows from it
# (bench/readme_figures.sh) is what the code produces now. A change that
# moves the sizes updates results.csv in the same commit
# (VDPM_DRAGON=... bench/sizes.sh --csv > bench/results.csv) and says why in
# its message.
set -euo pipefail
cd "$(dirname "$0")/.."
cache="${VDPM_MESH_CACHE:-.cache/meshes}"
dragon="${VDPM_DRAGON:-}"
[ -z "$dragon" ] && [ -s "$cache/dragon.ply" ] && dragon="$cache/dragon.ply"
current="$(VDPM_DRAGON="$dragon" bench/sizes.sh --csv | tail -n +2)"
status=0
while IFS= read -r row; do
  name="${row%%,*}"
  recorded="$(grep "^$name," bench/results.csv)" || { echo "$name: no row in bench/results.csv" >&2; status=1; continue; }
  IFS=, read -r _ _ _ _ _ file_now full_now _ _ _ _ _ view_now <<<"$row"
  IFS=, read -r _ _ _ _ _ file_was full_was _ _ _ _ _ view_was <<<"$recorded"
  echo "$name: file $file_now bytes (recorded $file_was), full transmission $full_now (recorded $full_was)," \
    "first view $view_now (recorded $view_was)"
  if [ "$row" != "$recorded" ]; then
    echo "$name: differs from bench/results.csv (now: $row; recorded: $recorded); if intended, update it" >&2
    status=1
  fi
done <<<"$current"
for name in bunny dragon; do
  grep -q "^$name," <<<"$current" || echo "$name: not in the mesh cache (scripts/fetch-meshes.sh), not checked"
done
exit $status
