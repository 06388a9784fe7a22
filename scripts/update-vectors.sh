#!/usr/bin/env bash
# Writes the conformance vectors of the format version this code implements
# (conformance/vectors/v<N>/) with conformance/tools/make_vectors: files from
# the encoder and from writers that follow the spec's syntax.
#
# A released version's vectors are frozen (a FROZEN file in their directory,
# FROZEN.sha256 beside it): they are never rewritten, since every decoder
# must go on decoding them as they are. Versions 1 and 2 are released. The
# set may grow: vectors added later (spec section 19, errata) go into a new
# dated directory beside them, written once, with its own SHA256SUMS. The script then writes to a scratch directory and says whether
# today's tools would write the same files; after an intended change to the
# encoder they will not, which is harmless (the frozen files remain valid
# files of their version). A format change is a new version: it raises
# kLatestFormatVersion and gets its own directory, keeping the old ones; a
# draft version's directory (one without FROZEN) is rewritten whole on every
# run.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
latest="$(sed -n 's/^constexpr uint16_t kLatestFormatVersion = \([0-9]*\);.*/\1/p' bitstream/container.h)"
for version in $(seq 1 "$latest"); do
dir="conformance/vectors/v$version"
if [ -e "$dir/FROZEN" ]; then
  # A frozen version's files are never rewritten. make_vectors writes every
  # set to a scratch directory: the frozen set (valid/, invalid/) and each
  # dated set of additions (added-YYYY-MM-DD/). A set that exists is only
  # compared; a set that does not exist yet is copied in whole (a set is
  # written once, so its expected.txt always matches its files).
  scratch="$(mktemp -d)"
  mkdir -p "$scratch/valid" "$scratch/invalid"
  build/conformance/tools/make_vectors . "$scratch" "$version"
  for set in "valid invalid" $(cd "$scratch" && ls -d added-* 2>/dev/null); do
    present=1
    for d in $set; do [ -e "$dir/$d" ] || present=0; done
    if [ $present = 1 ]; then
      same=1
      for d in $set; do diff -rq -x SHA256SUMS "$dir/$d" "$scratch/$d" >/dev/null || same=0; done
      if [ $same = 1 ]; then echo "$dir/{${set// /,}} is frozen; today's tools write the same files"
      else echo "$dir/{${set// /,}} is frozen and left as it is; today's tools would write different files ($scratch)"; fi
    else
      for d in $set; do
        cp -r "$scratch/$d" "$dir/$d"
        # Its checksums, which conformance/coverage checks from now on.
        (cd "$dir/$d" && find . -type f ! -name SHA256SUMS | LC_ALL=C sort | xargs sha256sum > SHA256SUMS)
      done
      echo "$dir/{${set// /,}}: new set of vectors added beside the frozen ones"
    fi
  done
  continue
fi
# A draft version's vectors are written whole, every time.
rm -rf "$dir/valid" "$dir/invalid"
mkdir -p "$dir/valid" "$dir/invalid"
build/conformance/tools/make_vectors . "$dir" "$version"
echo "vectors written to $dir: $(wc -l < "$dir/valid/expected.txt") valid hashes, $(wc -l < "$dir/invalid/expected.txt") invalid vectors"
done
