#!/usr/bin/env bash
# Sizes with attributes (issue 15): per mesh, the .vdpm file and its
# full-resolution transmission with the attributes the input has, and with
# positions only (--no-attributes), beside draco_encoder on the same input
# with the same quantization (-qp 12 -qn 10 -qt 12 -qg 8 -cl 10; an input
# other than OBJ goes to Draco as an OBJ with every attribute) and on
# vdpm's own repaired positions (the decoded positions-only mesh, -qp 12
# -cl 10). Both keep per-corner values at seams (format 2):
# in the attributes column, `:c` marks an attribute vdpm codes per corner
# (some vertex has several values), the others are per vertex.
# usage: bench/attribute_sizes.sh   (after scripts/build.sh and
# scripts/fetch-meshes.sh; meshes missing from the cache are skipped)
set -euo pipefail
cd "$(dirname "$0")/.."
cache="${VDPM_MESH_CACHE:-.cache/meshes}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
vdpm=build/examples/vdpm
json_field() { grep -o "\"$1\":[0-9]*" | head -n 1 | cut -d: -f2; }
draco_size() { if draco_encoder "$@" -o "$work/d.drc" >/dev/null 2>&1; then stat -c %s "$work/d.drc"; else echo 0; fi; }
ratio() { [ "$2" -gt 0 ] && echo "$1 / $2" | bc -l || echo 0; }
printf '%-16s %-24s %8s %9s %9s %7s %9s %9s %7s %6s\n' mesh attributes vertices full draco full/dr \
  pos_full pos_draco pos/dr attr_b/v
for m in "$cache/assimp/PLY_Wuson.ply" "$cache/assimp/OBJ_spider.obj" "$cache/gltf/2CylinderEngine/2CylinderEngine.gltf" \
         "$cache/assimp/OBJ_WusonOBJ.obj"; do
  [ -s "$m" ] || continue
  name="$(basename "${m%.*}")"
  $vdpm encode "$m" -o "$work/a.vdpm" >/dev/null 2>"$work/warn.txt"
  $vdpm encode "$m" -o "$work/p.vdpm" --no-attributes >/dev/null 2>&1
  full="$($vdpm info "$work/a.vdpm" --json | json_field full_transmission_bytes)"
  pos_full="$($vdpm info "$work/p.vdpm" --json | json_field full_transmission_bytes)"
  verts="$($vdpm info "$work/a.vdpm" --json | json_field vertices)"
  # The records from info's JSON: "normals", "colours", "texture coordinates", each per corner or not.
  attrs="$($vdpm info "$work/a.vdpm" --json | grep -o '"kind":"[a-z ]*","bits":[0-9]*,"per_corner":[a-z]*' |
    sed 's/"kind":"normals"/normals/; s/"kind":"colours"/rgb/; s/"kind":"texture coordinates"/uv/; s/"kind":"materials"/mat/; s/,"bits":[0-9]*//; s/,"per_corner":true/:c/; s/,"per_corner":false//' |
    tr '\n' '+' | sed 's/+$//')"
  # Draco reads every attribute of an OBJ, but its PLY reader skips s, t
  # texture coordinates (PLY_Wuson's): other formats go to Draco as OBJ,
  # written by mesh_convert with every attribute.
  draco_input="$m"
  case "$m" in *.obj) ;; *) build/examples/mesh_convert "$m" "$work/draco_input.obj" >/dev/null 2>&1; draco_input="$work/draco_input.obj" ;; esac
  draco="$(draco_size -i "$draco_input" -qp 12 -qn 10 -qt 12 -qg 8 -cl 10)"
  $vdpm decode "$work/p.vdpm" -o "$work/p.obj" >/dev/null
  pos_draco="$(draco_size -i "$work/p.obj" -qp 12 -cl 10)"
  printf '%-16s %-24s %8s %9s %9s %7.2f %9s %9s %7.2f %6.1f\n' "$name" "$attrs" "$verts" "$full" "$draco" \
    "$(ratio "$full" "$draco")" "$pos_full" "$pos_draco" "$(ratio "$pos_full" "$pos_draco")" \
    "$(echo "($full - $pos_full) * 8 / $verts" | bc -l)"
done
