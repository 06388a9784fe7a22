#!/usr/bin/env bash
# Installs what vdpm needs to build and test, from Debian 12 packages only.
# Installs only what is missing; safe to run again.
set -euo pipefail

packages=(g++ make cmake libdraco-dev draco libopenmesh-dev libzstd-dev libgtest-dev libbenchmark-dev libmeshoptimizer-dev
  libtinygltf-dev nlohmann-json3-dev  # glTF in and out (codec/io/gltf_io.cc)
  gltfpack  # EXT_meshopt_compression test inputs (examples/gltf_test.sh)
  clang libclang-rt-14-dev)  # clang: sanitizer and fuzzing builds
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get -o DPkg::Lock::Timeout=300 update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get -o DPkg::Lock::Timeout=300 install -y -qq --no-install-recommends \
  "${missing[@]}" >/dev/null
