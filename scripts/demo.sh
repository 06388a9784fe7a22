#!/usr/bin/env bash
# The main job on the bundled cow: install, build, encode, print the bit-cost
# table, decode it back (full resolution and base layers only).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh >/dev/null
out="${TMPDIR:-/tmp}/vdpm-demo"
mkdir -p "$out"
build/examples/vdpm encode data/cow.off -o "$out/cow.vdpm" --k 2 --levels 5
build/examples/vdpm info "$out/cow.vdpm"
build/examples/vdpm decode "$out/cow.vdpm" -o "$out/cow_full.ply"
build/examples/vdpm decode "$out/cow.vdpm" -o "$out/cow_base.ply" --select base
echo "decoded meshes in $out"
