#!/usr/bin/env bash
# Rate-distortion curves (bytes received against RMS distance to the input,
# over the whole surface) for vdpm in full-mesh order, vdpm as a
# view-dependent stream, Draco at 6..14 bits and OpenMesh's progressive
# mesh (raw and zstd -19) as its splits arrive; writes bench/rd_<mesh>.svg
# and prints the points as CSV. Run after scripts/build.sh (and
# scripts/fetch-meshes.sh for the bunny).
set -euo pipefail
cd "$(dirname "$0")/.."
cache="${VDPM_MESH_CACHE:-.cache/meshes}"
build/bench/rate_distortion data/cow.off bench/rd_cow.svg 20000
[ -s "$cache/bunny.obj" ] && build/bench/rate_distortion "$cache/bunny.obj" bench/rd_bunny.svg 20000
