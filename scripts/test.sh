#!/usr/bin/env bash
# The whole test suite: install (with Chromium and three.js for the rendered
# check), fetch the cached test meshes, build, run CTest; then the same suite
# under ASan and UBSan, and a short fuzz run.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/install-render-deps.sh  # headless Chromium and three.js, for the rendered check
export VDPM_MESH_CACHE="$(scripts/fetch-meshes.sh)"
scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)")
echo "== under AddressSanitizer and UndefinedBehaviorSanitizer"
scripts/sanitize.sh
echo "== short fuzz run"
scripts/fuzz.sh
