#!/usr/bin/env bash
# Size regression check: recomputes the rows of bench/results.csv for the
# small meshes (the bundled cow, and the bunny when the mesh cache has it, as
# it does in CI) and fails if a .vdpm file, a full-resolution transmission
# or the first static view's stream grew. A change that makes them larger
# on purpose updates results.csv in the same commit
# (VDPM_DRAGON=... bench/sizes.sh --csv > bench/results.csv) and says why in
# its message.
set -euo pipefail
cd "$(dirname "$0")/.."
current="$(VDPM_DRAGON= bench/sizes.sh --csv | tail -n +2)"
status=0
while IFS=, read -r name _ _ _ _ file_now full_now _ _ _ _ _ view_now; do
  recorded="$(grep "^$name," bench/results.csv)" || { echo "$name: no row in bench/results.csv" >&2; status=1; continue; }
  IFS=, read -r _ _ _ _ _ file_was full_was _ _ _ _ _ view_was <<<"$recorded"
  echo "$name: file $file_now bytes (recorded $file_was), full transmission $full_now (recorded $full_was)," \
    "first view $view_now (recorded $view_was)"
  if [ "$file_now" -gt "$file_was" ] || [ "$full_now" -gt "$full_was" ] || [ "$view_now" -gt "$view_was" ]; then
    echo "$name: size regression: update bench/results.csv if intended" >&2
    status=1
  elif [ "$file_now" -lt "$file_was" ] || [ "$full_now" -lt "$full_was" ] || [ "$view_now" -lt "$view_was" ]; then
    echo "$name: smaller than recorded: update bench/results.csv to keep the improvement"
  fi
done <<<"$current"
grep -q '^bunny,' <<<"$current" || echo "bunny: not in the mesh cache (scripts/fetch-meshes.sh), not checked"
exit $status
