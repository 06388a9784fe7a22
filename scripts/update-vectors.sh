#!/usr/bin/env bash
# Writes the conformance vectors of the format version this code implements
# (conformance/vectors/v<N>/) with conformance/tools/make_vectors: files from
# the encoder and from writers that follow the spec's syntax.
#
# A released version's vectors are frozen (a FROZEN file in their directory):
# they are never rewritten, since every decoder must go on decoding them as
# they are. The script then writes to a scratch directory and says whether
# today's tools would write the same files; after an intended change to the
# encoder they will not, which is harmless (the frozen files remain valid
# files of their version). A format change is a new version: it raises
# kFormatVersion and gets its own directory, keeping the old ones.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
version="$(sed -n 's/^constexpr uint16_t kFormatVersion = \([0-9]*\);.*/\1/p' bitstream/container.h)"
dir="conformance/vectors/v$version"
if [ -e "$dir/FROZEN" ]; then
  scratch="$(mktemp -d)"
  mkdir -p "$scratch/valid" "$scratch/invalid"
  build/conformance/tools/make_vectors . "$scratch"
  if diff -rq "$dir/valid" "$scratch/valid" >/dev/null && diff -rq "$dir/invalid" "$scratch/invalid" >/dev/null; then
    echo "$dir is frozen; today's tools write the same vectors"
  else
    echo "$dir is frozen and left as it is; today's tools would write different vectors ($scratch)"
  fi
  exit 0
fi
rm -rf "$dir/valid" "$dir/invalid"
mkdir -p "$dir/valid" "$dir/invalid"
build/conformance/tools/make_vectors . "$dir"
echo "vectors written to $dir: $(wc -l < "$dir/valid/expected.txt") valid hashes, $(wc -l < "$dir/invalid/expected.txt") invalid vectors"
