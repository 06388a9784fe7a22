#!/usr/bin/env bash
# Sizes on the same meshes at the same quantization: the whole .vdpm file and
# a full-resolution transmission beside Draco single-rate (-cl 10, -cl 7) and
# OpenMesh's progressive mesh (.pm, raw and zstd -19).
# usage: bench/sizes.sh [QBITS] [K] [LEVELS]   (after scripts/build.sh; run
# scripts/fetch-meshes.sh first to include the bunny)
set -euo pipefail
cd "$(dirname "$0")/.."
qbits="${1:-12}"; k="${2:-2}"; levels="${3:-3}"
cache="${VDPM_MESH_CACHE:-.cache/meshes}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
meshes=(data/cow.off)
[ -s "$cache/bunny.obj" ] && meshes+=("$cache/bunny.obj")

json_field() { grep -o "\"$1\":[0-9]*" | head -n 1 | cut -d: -f2; }

printf '%-10s %8s %9s %9s %9s %9s %9s %9s %7s %7s\n' mesh vertices vdpm full draco_cl10 draco_cl7 pm pm_zstd vdpm/d10 full/d10
for m in "${meshes[@]}"; do
  name="$(basename "${m%.*}")"
  build/examples/vdpm encode "$m" -o "$work/$name.vdpm" --qbits "$qbits" --k "$k" --levels "$levels" >/dev/null 2>&1
  info="$(build/examples/vdpm info "$work/$name.vdpm" --json)"
  file="$(echo "$info" | json_field file_bytes)"
  full="$(echo "$info" | json_field full_transmission_bytes)"
  verts="$(echo "$info" | json_field vertices)"
  read -r d10 d7 pm pmz splits < <(build/bench/peer_sizes "$m" "$qbits" "$work/$name.pm")
  awk -v n="$name" -v v="$verts" -v f="$file" -v t="$full" -v a="$d10" -v b="$d7" -v p="$pm" -v z="$pmz" 'BEGIN {
    printf "%-10s %8d %9d %9d %9d %9d %9d %9d %7.2f %7.2f\n", n, v, f, t, a, b, p, z, f / a, t / a }'
done
