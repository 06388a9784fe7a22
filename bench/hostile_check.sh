#!/usr/bin/env bash
# Issue 14's per-command memory and time check (findings 1 to 6): each CLI
# command on the hostile inputs that build/codec/make_hostile writes (every
# checksum valid) and on finding 3's ordinary case (the cow at --levels 16,
# streamed for one view), each command its own process under a 1 GiB
# address-space limit (prlimit), peak RSS and seconds from /usr/bin/time.
# Fails when a command dies of a signal, gives the wrong exit status or
# message, or passes its memory or time bound. The bounds are what the data
# proves (decoder.h: nothing is allocated for a claim before the bytes
# prove it) with headroom for a slow shared machine; the "was" column is the
# measurement before the fixes (issue 14) on the same inputs.
#
# usage: bench/hostile_check.sh BUILD_DIR [--asan]
#   --asan: BUILD_DIR is a sanitizer build; ASan reserves terabytes of
#   address space, so instead of prlimit each command runs under ASan's own
#   limit at its memory bound (hard_rss_limit_mb: passing it kills the
#   process; allocator_may_return_null), and times are not checked.
set -u
build="$1"
asan="${2:-}"
vdpm="$build/examples/vdpm"
src="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
"$build/codec/make_hostile" "$work" || { echo "FAIL make_hostile"; exit 1; }
limit_mb=1024
failures=0
printf '%-44s %6s %9s %9s %8s  %s\n' command exit peak_mib bound_mib seconds was
# check NAME WANT_EXIT MESSAGE BOUND_MIB MAX_SECONDS WAS -- COMMAND...
# MESSAGE: text stderr must contain ("" for none; a leading ! for must not).
check() {
  local name="$1" want="$2" message="$3" bound="$4" max_s="$5" was="$6"; shift 7
  local rc
  # ASan's shadow memory and redzones: twice the bound and 64 MiB more,
  # except finding 1's, which is decoder.h's bound itself (below).
  [ "$asan" = --asan ] && [ "${name:0:2}" != "1 " ] && bound=$((bound * 2 + 64))
  if [ "$asan" = --asan ]; then
    ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_may_return_null=1:hard_rss_limit_mb=$bound" \
      /usr/bin/time -f '%M %e' -o "$work/time" timeout $((max_s * 20)) "$@" >"$work/out" 2>"$work/err"; rc=$?
  else
    /usr/bin/time -f '%M %e' -o "$work/time" timeout $((max_s * 4)) prlimit --as=$((limit_mb << 20)) "$@" \
      >"$work/out" 2>"$work/err"; rc=$?
  fi
  read -r kb seconds < <(tail -1 "$work/time")
  local mib=$((kb / 1024)) verdict=""
  [ "$rc" -eq "$want" ] || verdict="$verdict exit $rc, want $want;"
  [ "$rc" -eq 124 ] && verdict="$verdict killed after $((max_s * 4)) s;"
  [ "$rc" -ge 128 ] && verdict="$verdict died of signal $((rc - 128));"
  grep -q "Sanitizer\|runtime error" "$work/err" && verdict="$verdict sanitizer report;"
  if [ -n "$message" ]; then
    if [ "${message:0:1}" = "!" ]; then grep -qF -- "${message:1}" "$work/err" && verdict="$verdict says '${message:1}';"
    else grep -qF -- "$message" "$work/err" || verdict="$verdict lacks '$message';"; fi
  fi
  [ "$mib" -le "$bound" ] || verdict="$verdict peak over ${bound} MiB;"
  if [ "$asan" != --asan ] && awk -v s="$seconds" -v m="$max_s" 'BEGIN { exit !(s > m) }'; then verdict="$verdict over ${max_s} s;"; fi
  printf '%-44s %6s %9s %9s %8s  %s\n' "$name" "$rc" "$mib" "$bound" "$seconds" "$was"
  if [ -n "$verdict" ]; then
    echo "FAIL $name:$verdict $(head -c 300 "$work/err")"
    failures=$((failures + 1))
  fi
}
h="$work"
# 1: Draco declaring 256 faces per byte (200 KB): Draco's corner table for
# them does not fit the limit; an error, not SIGABRT. Under ASan (no
# address-space limit) the bound is decoder.h's: 9 KB a byte of the chunk,
# plus the fixed part.
draco_bound=$limit_mb
[ "$asan" = --asan ] && draco_bound=$((9 * 200000 / 1024 + 128))
draco32_bound=$((1152 * 200000 / 1048576 + 128))
for cmd in info decode plan stream; do
  case $cmd in
    # One decoding thread: thread stacks count against the limit on a
    # many-core machine.
    decode) args=(--hash --threads 1) ;; plan) args=(--view 0,0,1) ;; stream) args=(--view 0,0,1 -o "$work/s.vdps") ;; *) args=() ;;
  esac
  check "1 $cmd draco_faces_256.vdpm" 1 "" $draco_bound 60 "1.2 GB, 4-14 s, SIGABRT at 1 GB" -- \
    "$vdpm" $cmd "$h/draco_faces_256.vdpm" "${args[@]}"
  # Version 2 allows 32 faces a byte: 1.1 KB a byte, within the limit.
  check "1 $cmd draco_faces_32.vdpm" 1 "" $draco32_bound 60 "(version 2)" -- \
    "$vdpm" $cmd "$h/draco_faces_32.vdpm" "${args[@]}"
  # 2: 300 KB of layer junk claiming 151 splits a byte.
  check "2 $cmd layer_claim_151.vdpm" 1 "layer" 64 5 "1.07 GB, 5 s" -- "$vdpm" $cmd "$h/layer_claim_151.vdpm" "${args[@]}"
done
# 3: 42875 leaves and 1000 repeats of a packet; the cow at 65536 leaves.
check "3 decode many_leaves_repeats.vdps" 0 "" 256 10 "24 s" -- "$vdpm" decode "$h/many_leaves_repeats.vdps" --hash
"$vdpm" encode "$src/data/cow.off" -o "$work/cow16.vdpm" --levels 16 >/dev/null 2>&1 || { echo "FAIL encode cow"; exit 1; }
check "3 stream cow16.vdpm --view 0,0,1" 0 "" 256 30 "1.3 s" -- "$vdpm" stream "$work/cow16.vdpm" --view 0,0,1 -o "$work/cow16.vdps"
check "3 decode cow16.vdps" 0 "" 256 30 "185 s" -- "$vdpm" decode "$work/cow16.vdps" --hash
# 4: 1 MB of would-be packet headers every 8 bytes.
check "4 decode resync_bait_1m.vdps" 3 "packet rejected" 64 10 "over 300 s" -- "$vdpm" decode "$h/resync_bait_1m.vdps" --hash
# 5: a junk root-base packet before the intact stream: the whole mesh.
check "5 decode junk_before_header.vdps" 3 "rejected" 64 5 "empty mesh" -- "$vdpm" decode "$h/junk_before_header.vdps" --hash
want="$("$vdpm" decode "$h/ball.vdpm" --hash)"
[ "$(cat "$work/out")" = "$want" ] || { echo "FAIL 5: mesh differs from the file's"; failures=$((failures + 1)); }
grep -q "not received" "$work/err" && { echo "FAIL 5: says 'not received'"; failures=$((failures + 1)); }
# 6: MUSTs wherever a chunk is used, served or counted.
check "6 info root_base_count.vdpm" 1 "disagrees with the hierarchy" 64 5 "exit 0" -- "$vdpm" info "$h/root_base_count.vdpm"
# The leaves' own bases stand in for the root's (spec errata E5): decode
# succeeds and warns; the server never sends the root's base.
check "6 decode root_base_count.vdpm" 0 "base chunk of node 0" 64 5 "exit 0, silent" -- "$vdpm" decode "$h/root_base_count.vdpm" --hash --threads 1
check "6 stream root_base_count.vdpm" 0 "" 64 5 "sent it" -- \
  "$vdpm" stream "$h/root_base_count.vdpm" --view 0,0,1 -o "$work/s.vdps"
check "6 decode of that stream" 0 "!rejected" 64 5 "base rejected" -- "$vdpm" decode "$work/s.vdps" --hash
check "6 info leaf_base_broken.vdpm" 1 "trailing bytes" 64 5 "" -- "$vdpm" info "$h/leaf_base_broken.vdpm"
check "6 stream --no-merge leaf_base_broken.vdpm" 1 "trailing bytes" 64 5 "sent it" -- \
  "$vdpm" stream "$h/leaf_base_broken.vdpm" --view 0,0,1 --no-merge -o "$work/s.vdps"
check "6 stream --have ball_forged.vdps" 0 "" 64 5 "base withheld" -- \
  "$vdpm" stream "$h/ball.vdpm" --view 0,0,1 --have "$h/ball_forged.vdps" -o "$work/rest.vdps"
check "6 decode ball_forged.vdps rest.vdps" 3 "rejected" 64 5 "empty mesh" -- \
  "$vdpm" decode "$h/ball_forged.vdps" "$work/rest.vdps" --hash
[ "$(cat "$work/out")" = "$want" ] || { echo "FAIL 6: --have withheld what the receiver lacks"; failures=$((failures + 1)); }
if [ $failures -ne 0 ]; then echo "$failures failed"; exit 1; fi
echo "all within bounds"
