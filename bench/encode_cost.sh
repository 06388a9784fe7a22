#!/usr/bin/env bash
# Encode time and peak memory, whole processes, vdpm beside its peers on the
# same repaired input (12-bit grid): vdpm on one and on two threads, Draco
# -cl 10 and -cl 7, OpenMesh's progressive mesh. Runs alternate between the
# codecs (the shared machine drifts) and the medians of REPS runs (default 3)
# are printed. Peak memory is the process's peak resident set, input and all;
# input_mib is the peak after reading the input (the repaired mesh as raw
# arrays, written once by `encode_cost prepare`), common to every codec.
# usage: bench/encode_cost.sh [MESH...]   (default: the cow, the bunny from
# the mesh cache, the dragon from VDPM_DRAGON when set)
set -euo pipefail
cd "$(dirname "$0")/.."
reps="${REPS:-3}"
cache="${VDPM_MESH_CACHE:-.cache/meshes}"
meshes=("$@")
if [ ${#meshes[@]} -eq 0 ]; then
  meshes=(data/cow.off)
  [ -s "$cache/bunny.obj" ] && meshes+=("$cache/bunny.obj")
  [ -n "${VDPM_DRAGON:-}" ] && [ -s "$VDPM_DRAGON" ] && meshes+=("$VDPM_DRAGON")
fi
runs=("vdpm 1" "vdpm 2" "draco-cl10" "draco-cl7" "openmesh-pm")
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
printf '%-10s %-12s %9s %9s %9s %10s\n' mesh codec seconds peak_mib input_mib bytes
for m in "${meshes[@]}"; do
  name="$(basename "${m%.*}")"
  build/bench/encode_cost prepare "$m" "$work/$name.raw"
  for r in $(seq "$reps"); do
    for i in "${!runs[@]}"; do
      read -r codec threads <<<"${runs[$i]}"
      build/bench/encode_cost "$codec" "$work/$name.raw" ${threads:-} >>"$work/$i"
    done
  done
  for i in "${!runs[@]}"; do
    label="$(echo "${runs[$i]}" | sed 's/^vdpm \([0-9]\)$/vdpm-\1T/')"
    printf '%-10s %-12s %9s %9s %9s %10s\n' "$name" "$label" \
      "$(cut -d' ' -f1 "$work/$i" | median)" "$(cut -d' ' -f2 "$work/$i" | median)" \
      "$(cut -d' ' -f3 "$work/$i" | median)" "$(cut -d' ' -f4 "$work/$i" | median)"
    rm -f "$work/$i"
  done
done
