#!/usr/bin/env bash
# Fetches the larger test and benchmark meshes into a cache (never committed):
#   bunny.obj  Stanford bunny, repaired, 34835 vertices (Debian glmark2-data)
# Usage: scripts/fetch-meshes.sh [CACHE_DIR]   (default: .cache/meshes)
set -euo pipefail
cd "$(dirname "$0")/.."
cache="${1:-.cache/meshes}"
mkdir -p "$cache"
cache="$(cd "$cache" && pwd)"

if [ ! -s "$cache/bunny.obj" ]; then
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
  (cd "$work" && apt-get download glmark2-data >/dev/null 2>&1) || {
    SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    $SUDO apt-get -o DPkg::Lock::Timeout=300 update -qq
    (cd "$work" && apt-get download glmark2-data >/dev/null)
  }
  dpkg -x "$work"/glmark2-data_*.deb "$work/x"
  cp "$work/x/usr/share/glmark2/models/bunny.obj" "$cache/bunny.obj.part"
  mv "$cache/bunny.obj.part" "$cache/bunny.obj"
fi
echo "$cache"
