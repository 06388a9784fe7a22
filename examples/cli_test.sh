#!/usr/bin/env bash
# Command-line behaviour: round trip, selections, and that bad input gives a
# one-line error, a non-zero exit and no output file.
# usage: cli_test.sh PATH/TO/vdpm SOURCE_DIR [PATH/TO/craft_hierarchy]
set -u
vdpm="$1"; src="$2"; craft="${3:-}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fails=0; passes=0
ok()   { passes=$((passes + 1)); }
bad()  { echo "FAIL: $*"; fails=$((fails + 1)); }

# expect_error "description" expected-substring command...
expect_error() {
  local what="$1" needle="$2"; shift 2
  rm -f "$work/out.vdpm" "$work/out.ply"
  local err; err="$("$@" 2>&1 >/dev/null)"; local rc=$?
  if [ $rc -eq 0 ]; then bad "$what: exit 0"; return; fi
  if [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ]; then bad "$what: not one line: $err"; return; fi
  case "$err" in *"$needle"*) ;; *) bad "$what: '$err' lacks '$needle'"; return;; esac
  if ls "$work"/out.* >/dev/null 2>&1 || ls "$work"/*.tmp-* >/dev/null 2>&1; then bad "$what: left a file behind"; return; fi
  ok
}

"$vdpm" encode "$src/data/cow.off" -o "$work/cow.vdpm" --k 2 --levels 3 --qbits 11 2>/dev/null && ok || bad "encode cow"
"$vdpm" decode "$work/cow.vdpm" -o "$work/full.ply" >/dev/null && ok || bad "decode full"
grep -aq "property int leaf" "$work/full.ply" && ok || bad "ply lacks leaf property"
"$vdpm" decode "$work/cow.vdpm" -o "$work/part.obj" --select 0:full,3:1 >/dev/null && ok || bad "decode subset"
groups="$(grep -c '^g leaf_' "$work/part.obj")"; [ "$groups" = 2 ] && ok || bad "obj has $groups leaf groups, want 2"
"$vdpm" info "$work/cow.vdpm" --json | grep -q '"file_bytes":' && ok || bad "info --json"
# --threads changes nothing in what is written.
"$vdpm" encode "$src/data/cow.off" -o "$work/cow1.vdpm" --k 2 --levels 3 --qbits 11 --threads 1 2>/dev/null && ok || bad "encode --threads 1"
cmp -s "$work/cow.vdpm" "$work/cow1.vdpm" && ok || bad "encode --threads 1 differs from the default"
[ "$("$vdpm" decode "$work/cow.vdpm" --hash --threads 1)" = "$("$vdpm" decode "$work/cow.vdpm" --hash --threads 2)" ] && ok || bad "decode --threads 1 and 2 differ"
# --format: version 2 by default, version 1 on request; both decode to the same mesh.
"$vdpm" info "$work/cow.vdpm" | grep -q '^vdpm version 2:' && ok || bad "default encoding is not version 2"
"$vdpm" encode "$src/data/cow.off" -o "$work/cow_v1.vdpm" --k 2 --levels 3 --qbits 11 --format 1 2>/dev/null && ok || bad "encode --format 1"
"$vdpm" info "$work/cow_v1.vdpm" | grep -q '^vdpm version 1:' && ok || bad "--format 1 did not write version 1"
[ "$("$vdpm" decode "$work/cow_v1.vdpm" --hash)" = "$("$vdpm" decode "$work/cow.vdpm" --hash)" ] && ok || bad "versions 1 and 2 decode differently"
# --version names the format version a default encode writes (checked above: 2).
"$vdpm" --version | grep -q '^vdpm [0-9][0-9.]*$' && ok || bad "--version lacks 'vdpm X.Y.Z'"
"$vdpm" --version | grep -q 'version 2 written by default' && ok || bad "--version does not say version 2 is written by default"
expect_error "unknown command" "--version" "$vdpm" frobnicate
expect_error "encode --format 3" "--format" "$vdpm" encode "$src/data/cow.off" -o "$work/out.vdpm" --format 3
# --vertex-map: one input index per output vertex (codec/coding/vertex_map_test.cc checks the positions).
"$vdpm" encode "$src/data/cow.off" -o "$work/cow_map.vdpm" --vertex-map 2>/dev/null && ok || bad "encode --vertex-map"
"$vdpm" decode "$work/cow_map.vdpm" -o "$work/map_full.obj" --vertex-map "$work/map.txt" >/dev/null && ok || bad "decode --vertex-map"
[ "$(wc -l < "$work/map.txt")" = "$(grep -c '^v ' "$work/map_full.obj")" ] && ok || bad "vertex map lines differ from the output's vertices"
expect_error "decode --vertex-map without a map" "no vertex map" "$vdpm" decode "$work/cow.vdpm" -o "$work/out.ply" --vertex-map "$work/out.vdpm"
expect_error "encode --vertex-map --format 1" "--vertex-map needs" "$vdpm" encode "$src/data/cow.off" -o "$work/out.vdpm" --vertex-map --format 1
size="$(stat -c %s "$work/cow.vdpm")"
sum="$("$vdpm" info "$work/cow.vdpm" --json | sed 's/.*"categories":{\([^}]*\)}.*/\1/' | tr ',' '\n' | awk -F: '{s += $2} END {print s}')"
[ "$sum" = "$size" ] && ok || bad "categories add to $sum, file is $size"

# View-dependent transmission: static stream, dynamic stream after it, decode both.
"$vdpm" plan "$work/cow.vdpm" --view 0,0,1 --json | grep -q '"bytes_transmitted":' && ok || bad "plan --json"
"$vdpm" plan "$work/cow.vdpm" --view 1,0,-1 --from 0,0,1 | grep -q '^split:' && ok || bad "plan --from"
"$vdpm" stream "$work/cow.vdpm" --view 0,0,1 -o "$work/s1.vdps" >/dev/null && ok || bad "stream static"
"$vdpm" stream "$work/cow.vdpm" --view 1,0,-1 --mode dynamic --have "$work/s1.vdps" -o "$work/s2.vdps" >/dev/null && ok || bad "stream dynamic"
"$vdpm" decode "$work/s1.vdps" "$work/s2.vdps" -o "$work/s.ply" >/dev/null && ok || bad "decode streams"
cat "$work/s1.vdps" "$work/s2.vdps" | "$vdpm" decode - -o "$work/p.ply" >/dev/null && ok || bad "decode stdin"
cmp -s "$work/s.ply" "$work/p.ply" && ok || bad "stdin decode differs from file decode"
# A damaged packet: warning, exit 3, the rest still written.
cp "$work/s1.vdps" "$work/d.vdps"
printf '\x00\x00\x00' | dd of="$work/d.vdps" bs=1 seek=3000 conv=notrunc 2>/dev/null
"$vdpm" decode "$work/d.vdps" -o "$work/d.ply" >/dev/null 2>"$work/d.err"; rc=$?
[ $rc -eq 3 ] && [ -s "$work/d.ply" ] && grep -q "rejected" "$work/d.err" && ok || bad "damaged stream: rc $rc"

printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n' > "$work/badindex.obj"
printf 'v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n' > "$work/nan.obj"
printf 'OFF\n0 0 0\n' > "$work/empty.off"
printf 'OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n' > "$work/nonmanifold.off"
printf 'OFF\n999999999 1 0\n0 0 0\n' > "$work/huge.off"
head -c 100 "$work/cow.vdpm" > "$work/truncated.vdpm"
expect_error "out-of-range index" "out of range" "$vdpm" encode "$work/badindex.obj" -o "$work/out.vdpm"
expect_error "NaN coordinate" "NaN" "$vdpm" encode "$work/nan.obj" -o "$work/out.vdpm"
expect_error "empty mesh" "empty mesh" "$vdpm" encode "$work/empty.off" -o "$work/out.vdpm"
expect_error "non-manifold edge" "non-manifold edge" "$vdpm" encode "$work/nonmanifold.off" -o "$work/out.vdpm"
expect_error "huge header" "more than the file can hold" "$vdpm" encode "$work/huge.off" -o "$work/out.vdpm"
expect_error "missing input" "cannot open" "$vdpm" encode "$work/none.obj" -o "$work/out.vdpm"
expect_error "bad k" "--k must be" "$vdpm" encode "$src/data/cow.off" -o "$work/out.vdpm" --k 0
expect_error "too many leaves" "--k 4 with --levels 9: too many leaves" "$vdpm" encode "$src/data/cow.off" -o "$work/out.vdpm" --k 4 --levels 9
expect_error "--k 64 alone blames k and the default levels" "--k 64 with --levels 3: too many leaves" "$vdpm" encode "$src/data/cow.off" -o "$work/out.vdpm" --k 64
expect_error "bad threads" "--threads" "$vdpm" encode "$src/data/cow.off" -o "$work/out.vdpm" --threads -1
expect_error "bad qbits" "--qbits must be" "$vdpm" encode "$src/data/cow.off" -o "$work/out.vdpm" --qbits 24
expect_error "truncated file" "" "$vdpm" decode "$work/truncated.vdpm" -o "$work/out.ply"
expect_error "not a vdpm file" "bad magic" "$vdpm" decode "$src/data/cow.off" -o "$work/out.ply"
expect_error "bad selection" "no leaf 99" "$vdpm" decode "$work/cow.vdpm" -o "$work/out.ply" --select 99:1
expect_error "bad output extension" "must end in" "$vdpm" decode "$work/cow.vdpm" -o "$work/out.stl"
expect_error "unknown option" "unknown option" "$vdpm" encode "$src/data/cow.off" -o "$work/out.vdpm" --bogus
expect_error "unknown command" "unknown command" "$vdpm" frobnicate
expect_error "plan without view" "exactly one of --view" "$vdpm" plan "$work/cow.vdpm"
expect_error "zero view" "zero vector" "$vdpm" plan "$work/cow.vdpm" --view 0,0,0
expect_error "bad mode" "--mode must be" "$vdpm" stream "$work/cow.vdpm" --view 0,0,1 --mode fast -o "$work/out.vdps"
expect_error "stream without header" "no stream header" "$vdpm" decode "$work/s2.vdps" -o "$work/out.ply"
expect_error "empty selection" "--select is empty" "$vdpm" decode "$work/cow.vdpm" -o "$work/out.ply" --select ""
grep -q "1 packets rejected, 0 leaves not decodable" <("$vdpm" decode "$work/d.vdps" -o "$work/d.ply" 2>/dev/null) && ok || bad "damaged stream: counts"

# Outputs (codec/io/file_io.h): never replace a device, FIFO, symbolic link,
# directory or an input; write devices and FIFOs directly.
o="$work/outputs"; mkdir "$o"
cp "$src/data/cow.off" "$o/x.off"; ln "$o/x.off" "$o/hard.off"; cp "$work/cow.vdpm" "$o/x.vdpm"
echo precious > "$o/target"; ln -s target "$o/link.vdpm"; mkdir "$o/dir" "$o/dir.ply"; mkfifo "$o/fifo"
unchanged() { cmp -s "$o/x.off" "$src/data/cow.off" && cmp -s "$o/x.vdpm" "$work/cow.vdpm" && [ "$(cat "$o/target")" = precious ]; }
expect_error "output is the input" "it is the input" "$vdpm" encode "$o/x.off" -o "$o/x.off"
expect_error "output is a hard link of the input" "it is the input" "$vdpm" encode "$o/x.off" -o "$o/hard.off"
expect_error "stream output is the input" "it is the input" "$vdpm" stream "$o/x.vdpm" --view 0,0,1 -o "$o/x.vdpm"
expect_error "stream output is a --have" "it is the input" "$vdpm" stream "$o/x.vdpm" --view 0,0,1 --have "$work/s1.vdps" -o "$work/s1.vdps"
expect_error "output is a symbolic link" "is a symbolic link" "$vdpm" encode "$o/x.off" -o "$o/link.vdpm"
expect_error "output is a directory" "is a directory" "$vdpm" decode "$o/x.vdpm" -o "$o/dir.ply"
expect_error "output device fails" "No space left on device" "$vdpm" stream "$o/x.vdpm" --view 0,0,1 -o /dev/full
unchanged && [ -L "$o/link.vdpm" ] && [ -d "$o/dir.ply" ] && [ -p "$o/fifo" ] && ok || bad "an output replaced what it should not"
"$vdpm" encode "$o/x.off" -o /dev/null >/dev/null 2>&1 && [ -c /dev/null ] && ok || bad "-o /dev/null"
if [ "$(id -u)" = 0 ]; then  # a device node of our own: a replaced one would not be a device any more
  mknod "$o/null" c 1 3 && "$vdpm" encode "$o/x.off" -o "$o/null" >/dev/null 2>&1 && [ -c "$o/null" ] && ok || bad "-o a device node"
fi
cat "$o/fifo" > "$o/from_fifo" & reader=$!
timeout 60 "$vdpm" stream "$work/cow.vdpm" --view 0,0,1 -o "$o/fifo" >/dev/null 2>&1 && ok || bad "-o FIFO"
wait $reader; cmp -s "$o/from_fifo" "$work/s1.vdps" && [ -p "$o/fifo" ] && ok || bad "FIFO output differs or was replaced"
# -o /dev/stdout: the data alone on standard output, the summary on stderr.
"$vdpm" stream "$work/cow.vdpm" --view 0,0,1 -o /dev/stdout 2>/dev/null > "$o/stdout.vdps" && cmp -s "$o/stdout.vdps" "$work/s1.vdps" && ok || bad "-o /dev/stdout to a file"
"$vdpm" stream "$work/cow.vdpm" --view 0,0,1 -o /dev/stdout 2>/dev/null | cmp -s - "$work/s1.vdps" && ok || bad "-o /dev/stdout to a pipe"
ls "$o" | grep -q tmp- && bad "a temporary file left in $o" || ok

# A directory as input: one line, not an uncaught exception.
expect_error "info of a directory" "Is a directory" "$vdpm" info "$o/dir"
expect_error "plan of a directory" "Is a directory" "$vdpm" plan "$o/dir" --view 0,0,1
expect_error "stream of a directory" "Is a directory" "$vdpm" stream "$o/dir" --view 0,0,1 -o "$work/out.vdps"
expect_error "encode of a directory" "Is a directory" "$vdpm" encode "$o/dir" -o "$work/out.vdpm"
mkdir "$o/dir.off" "$o/dir.vdps"
expect_error "encode of a directory named .off" "Is a directory" "$vdpm" encode "$o/dir.off" -o "$work/out.vdpm"
expect_error "decode of a directory named .vdps" "Is a directory" "$vdpm" decode "$o/dir.vdps" -o "$work/out.ply"
expect_error "decode of a directory" "Is a directory" "$vdpm" decode "$o/dir" -o "$work/out.ply"
expect_error "--have a directory" "Is a directory" "$vdpm" stream "$work/cow.vdpm" --view 0,0,1 --have "$o/dir" -o "$work/out.vdps"
"$vdpm" encode "$src/data/cow.off" -o "$work/other.vdpm" --levels 2 >/dev/null 2>&1 && "$vdpm" stream "$work/other.vdpm" --view 0,0,1 -o "$work/other.vdps" >/dev/null && ok || bad "stream of another file"
expect_error "--have error names the files" "--have $work/s1.vdps, $work/other.vdps: " "$vdpm" stream "$o/x.vdpm" --view 0,0,1 --have "$work/s1.vdps" --have "$work/other.vdps" -o "$work/out.vdps"

# decode --threads 1024 under a memory limit: fewer threads, not an abort.
# (Not under AddressSanitizer: its shadow memory needs more address space than that.)
"$vdpm" encode "$src/data/cow.off" -o "$work/cow10.vdpm" --levels 10 >/dev/null 2>&1 && ok || bad "encode --levels 10"
if ! grep -q __asan_init "$vdpm"; then
  [ "$(ulimit -v 1000000; "$vdpm" decode "$work/cow10.vdpm" --hash --threads 1024)" = "$("$vdpm" decode "$work/cow10.vdpm" --hash --threads 1)" ] && ok || bad "decode --threads 1024 under ulimit -v"
fi

# Coordinates the grid cannot represent: an encode error naming the problem.
tetrahedron() {  # tetrahedron FILE ORIGIN CORNER
  printf 'OFF\n4 4 0\n%s %s %s\n%s %s %s\n%s %s %s\n%s %s %s\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n' \
    "$2" "$2" "$2" "$3" "$2" "$2" "$2" "$3" "$2" "$2" "$2" "$3" > "$1"
}
tetrahedron "$work/tiny.off" 0 1e-320; tetrahedron "$work/wide.off" -1.7e308 1.7e308
tetrahedron "$work/e100.off" 0 1e100; tetrahedron "$work/e39.off" 0 1e39
expect_error "tetrahedron scaled by 1e-320" "its step underflows" "$vdpm" encode "$work/tiny.off" -o "$work/out.vdpm"
expect_error "tetrahedron spanning +-1.7e308" "the grid step overflows" "$vdpm" encode "$work/wide.off" -o "$work/out.vdpm"
expect_error "tetrahedron scaled by 1e100" "past the float range" "$vdpm" encode "$work/e100.off" -o "$work/out.vdpm"
expect_error "tetrahedron scaled by 1e39" "past the float range" "$vdpm" encode "$work/e39.off" -o "$work/out.vdpm"

# Crafted hierarchies with valid checksums.
if [ -n "$craft" ]; then
  "$craft" "$work/cow.vdpm" "$work/far.vdpm" origin=1e308,0,0 step=1e305 && ok || bad "craft far grid"
  expect_error "origin 1e308 with step 1e305" "past the float range" "$vdpm" decode "$work/far.vdpm" -o "$work/out.ply"
  "$craft" "$work/cow.vdpm" "$work/v0.vdpm" vertex_count=0 && ok || bad "craft vertex_count 0"
  plan="$("$vdpm" plan "$work/v0.vdpm" --view 0,0,1)" && ! grep -q inf <<<"$plan" && grep -q '^gain  *- ' <<<"$plan" && ok || bad "plan with vertex_count 0: $(grep gain <<<"$plan")"
  # A layer that fails to decode: plan's and stream's errors name the file.
  "$craft" "$work/cow.vdpm" "$work/split.vdpm" extra_split=0 && ok || bad "craft extra split"
  expect_error "plan error names the file" "vdpm: $work/split.vdpm: " "$vdpm" plan "$work/split.vdpm" --view 0,0,1
  expect_error "stream error names the file" "vdpm: $work/split.vdpm: " "$vdpm" stream "$work/split.vdpm" --view 0,0,1 -o "$work/out.vdps"
fi

echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
