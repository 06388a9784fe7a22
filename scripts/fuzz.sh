#!/usr/bin/env bash
# Builds the libFuzzer targets (conformance/fuzz/) with ASan and UBSan in
# build-fuzz/, seeds them with small valid files and streams, and runs each
# for FUZZ_SECONDS (default 20). A crash fails the run and leaves the input
# in .cache/fuzz/crash-*. The corpus grows in .cache/fuzz/<target>/ between
# runs; conformance/fuzz/corpus/<target>.tar.gz is the corpus kept from the
# long campaigns (conformance/README.md, Fuzzing), read as well. For a longer run: FUZZ_SECONDS=3600 scripts/fuzz.sh; a campaign run
# niced beside other work sets FUZZ_TIMEOUT (seconds a unit may take, 10 by
# default) higher, since libFuzzer times units by the wall clock.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-20}"
unit_timeout="${FUZZ_TIMEOUT:-10}"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVDPM_BUILD_FUZZERS=ON \
  -DVDPM_BUILD_TESTS=OFF -DVDPM_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION" >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target vdpm make_hostile fuzz_container fuzz_stream fuzz_layer fuzz_base fuzz_mesh_read >/dev/null

# Seeds from the bundled cow, written by the fuzz build's own tool.
seeds=.cache/fuzz/seeds
mkdir -p "$seeds/container" "$seeds/stream" "$seeds/layer" "$seeds/base" "$seeds/mesh_read"
vdpm=build-fuzz/examples/vdpm
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n' > "$seeds/tetra.off"
"$vdpm" encode "$seeds/tetra.off" -o "$seeds/container/tetra.vdpm" --k 2 --levels 1 >/dev/null 2>&1
"$vdpm" encode data/cow.off -o "$seeds/container/cow.vdpm" --k 2 --levels 1 --qbits 8 --layers 2 >/dev/null 2>&1
"$vdpm" encode data/cow.off -o "$seeds/container/cow3.vdpm" --k 3 --levels 1 --qbits 6 --layers 1 >/dev/null 2>&1
# Version 1 as well as the default, version 2: the decoder reads both.
"$vdpm" encode data/cow.off -o "$seeds/container/cow_v1.vdpm" --k 2 --levels 1 --qbits 8 --layers 2 --format 1 >/dev/null 2>&1
# Format 2 with attributes (spec section 22): the conformance vectors' files.
cp conformance/vectors/v2/valid/attributes_*.vdpm conformance/vectors/v2/valid/wedges_*.vdpm conformance/vectors/v2/valid/materials_*.vdpm "$seeds/container/"
cp conformance/vectors/v2/valid/attributes_all_static.vdps conformance/vectors/v2/valid/wedges_seam_and_flat_normals_static.vdps conformance/vectors/v2/valid/materials_bands_static.vdps "$seeds/stream/"
"$vdpm" stream "$seeds/container/cow.vdpm" --view 0,0,1 -o "$seeds/stream/s1.vdps" >/dev/null
"$vdpm" stream "$seeds/container/cow.vdpm" --view 1,0,-1 --mode dynamic --have "$seeds/stream/s1.vdps" \
  -o "$seeds/stream/s2.vdps" >/dev/null
# Layer seeds: the target byte (one split to reach), then a little
# range-coded data (a layer chunk is nothing else); one for the closed mesh
# (top bit clear), one for the open.
printf '\001\060\200\000' > "$seeds/layer/one_split"
printf '\201\060\200\000' > "$seeds/layer/one_split_open"
# Base seeds: the BALL's base chunks and one declaring 256 faces a byte
# (codec/testing/hostile_inputs.h), each after fuzz_base's leaf count and grid byte.
build-fuzz/codec/make_hostile --base-seeds "$seeds/base"
# Mesh reader seeds: the first byte picks the reader (0 OBJ, 1 OFF, 2 PLY,
# 3 STL, 4 glTF); small files of each, one with attributes, and a .glb the
# fuzz build writes.
seed_mesh() { { printf "\\$(printf %03o "$1")"; cat "$2"; } > "$seeds/mesh_read/$3"; }
seed_mesh 1 "$seeds/tetra.off" tetra_off
printf 'v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nusemtl a\nf 1/1/1 2/2/1 3/3/1\n' > "$seeds/tri.obj"
seed_mesh 0 "$seeds/tri.obj" tri_obj
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n' > "$seeds/tri.ply"
seed_mesh 2 "$seeds/tri.ply" tri_ply
printf 'solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n' > "$seeds/tri.stl"
seed_mesh 3 "$seeds/tri.stl" tri_stl
"$vdpm" decode "$seeds/container/tetra.vdpm" -o "$seeds/tetra.glb" >/dev/null 2>&1 && seed_mesh 4 "$seeds/tetra.glb" tetra_glb

for target in container stream layer base mesh_read; do
  corpus=".cache/fuzz/$target"
  mkdir -p "$corpus"
  # The kept corpus (conformance/fuzz/corpus/<target>.tar.gz: the inputs a
  # long campaign found new coverage with, merged), unpacked fresh each run
  # and read as inputs only (libFuzzer adds new units to the first directory).
  kept=""
  if [ -e "conformance/fuzz/corpus/$target.tar.gz" ]; then
    rm -rf ".cache/fuzz/kept/$target"
    mkdir -p .cache/fuzz/kept
    tar -xzf "conformance/fuzz/corpus/$target.tar.gz" -C .cache/fuzz/kept
    kept=".cache/fuzz/kept/$target"
  fi
  echo "fuzz_$target: ${seconds}s"
  # fuzz_base under an allocation cap: Draco's allocation for what a 4 KB
  # input declares stays under 40 MB (decoder.h); more is a finding.
  limits=(-rss_limit_mb=2048)
  # Inputs that once failed, kept in the repository, are run first.
  regressions=""; [ -d "conformance/fuzz/regressions/$target" ] && regressions="conformance/fuzz/regressions/$target"
  [ "$target" = base ] && limits=(-rss_limit_mb=512 -malloc_limit_mb=64 -max_len=4096)
  build-fuzz/conformance/fuzz/fuzz_$target -max_total_time="$seconds" -timeout="$unit_timeout" -report_slow_units="$unit_timeout" "${limits[@]}" \
    -artifact_prefix=.cache/fuzz/crash-$target- -print_final_stats=1 "$corpus" "$seeds/$target" $kept $regressions 2>&1 |
    grep -E "^(stat::number_of_executed_units|stat::new_units_added)|ERROR|SUMMARY" || true
  if ls .cache/fuzz/crash-$target-* >/dev/null 2>&1; then
    echo "fuzz_$target found a crash: $(ls .cache/fuzz/crash-$target-*)" >&2
    exit 1
  fi
done
