#!/usr/bin/env bash
# The whole test suite: install, fetch the cached test meshes, build, run
# CTest; then the same suite under ASan and UBSan, and a short fuzz run.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
export VDPM_MESH_CACHE="$(scripts/fetch-meshes.sh)"
scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)")
echo "== under AddressSanitizer and UndefinedBehaviorSanitizer"
scripts/sanitize.sh
echo "== short fuzz run"
scripts/fuzz.sh
