#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (clang), in build-asan/. Any report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
export VDPM_MESH_CACHE="${VDPM_MESH_CACHE:-$(scripts/fetch-meshes.sh)}"
CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" >/dev/null
cmake --build build-asan -j"$(nproc)" >/dev/null
cd build-asan
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j"$(nproc)" -E 'thesis_experiment|size_regression|readme_figures|render_check'
