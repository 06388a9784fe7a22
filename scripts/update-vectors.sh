#!/usr/bin/env bash
# Regenerates conformance/vectors/ from the current encoder. Vectors are
# frozen: run this only for an intended change to the format (with a new
# spec version and changelog entry) or to the encoder's output, and commit
# the result with that change.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
rm -rf conformance/vectors/valid conformance/vectors/invalid
mkdir -p conformance/vectors/valid conformance/vectors/invalid
build/conformance/tools/make_vectors . conformance/vectors
echo "vectors written: $(wc -l < conformance/vectors/valid/expected.txt) valid hashes, $(wc -l < conformance/vectors/invalid/expected.txt) invalid vectors"
