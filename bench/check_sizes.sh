#!/usr/bin/env bash
# Size regression check: recomputes the bundled cow's row of bench/results.csv
# and fails if the .vdpm file or the full-resolution transmission grew. A
# change that makes them larger on purpose updates results.csv in the same
# commit (VDPM_DRAGON=... bench/sizes.sh --csv > bench/results.csv) and says
# why in its message.
set -euo pipefail
cd "$(dirname "$0")/.."
recorded="$(grep '^cow,' bench/results.csv)"
current="$(bench/sizes.sh --csv --small | grep '^cow,')"
IFS=, read -r _ _ _ _ _ file_was full_was _ <<<"$recorded"
IFS=, read -r _ _ _ _ _ file_now full_now _ <<<"$current"
echo "cow: file $file_now bytes (recorded $file_was), full transmission $full_now bytes (recorded $full_was)"
if [ "$file_now" -gt "$file_was" ] || [ "$full_now" -gt "$full_was" ]; then
  echo "size regression: update bench/results.csv if intended" >&2
  exit 1
fi
if [ "$file_now" -lt "$file_was" ] || [ "$full_now" -lt "$full_was" ]; then
  echo "smaller than recorded: update bench/results.csv to keep the improvement"
fi
