#!/usr/bin/env bash
# The encoder on a corpus of awkward and broken meshes (Debian's
# assimp-testmodels, fetched by scripts/fetch-meshes.sh): every file either
# encodes (and decodes back) or fails with exit 1 and one error line, never a
# crash or a hang, and never leaves an output file behind.
# usage: bad_input_test.sh PATH/TO/vdpm
set -u
vdpm="$1"
corpus="${VDPM_MESH_CACHE:-.cache/meshes}/assimp"
[ -d "$corpus" ] || { echo "no corpus at $corpus (run scripts/fetch-meshes.sh)"; exit 1; }
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
passes=0; fails=0; encoded=0; rejected=0
for f in "$corpus"/*; do
  rm -f "$work"/*
  timeout 120 "$vdpm" encode "$f" -o "$work/out.vdpm" >/dev/null 2>"$work/err"; rc=$?
  errors="$(grep -vc '^vdpm: warning:' "$work/err")"
  if [ $rc -eq 0 ]; then
    if "$vdpm" decode "$work/out.vdpm" -o "$work/out.ply" >/dev/null 2>&1; then
      passes=$((passes + 1)); encoded=$((encoded + 1))
    else
      echo "FAIL: $(basename "$f"): encoded but does not decode"; fails=$((fails + 1))
    fi
  elif [ $rc -eq 1 ] && [ "$errors" -eq 1 ] && [ ! -e "$work/out.vdpm" ]; then
    passes=$((passes + 1)); rejected=$((rejected + 1))
  else
    echo "FAIL: $(basename "$f"): exit $rc, $errors error lines: $(head -c 200 "$work/err")"; fails=$((fails + 1))
  fi
done
echo "$encoded encoded, $rejected rejected with one error line"
echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
