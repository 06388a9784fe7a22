// libFuzzer target: any bytes as a base chunk (spec section 10), the Draco
// path included. The first byte picks the node's leaf count (1 to 8) and the
// grid bits; the face count the hierarchy would declare is taken from the
// chunk's own Draco header, so that mutations reach Draco itself rather than
// stopping at the hierarchy comparison. Each input is decoded as a chunk of
// a version-1 file and of a version-2 file (they differ in the faces-per-
// byte bound only); what version 2 accepts, version 1 must accept alike.
// Run with an allocation cap
// (scripts/fuzz.sh: -malloc_limit_mb): Draco may allocate about 9 KB per
// byte of a chunk for what its header declares (decoder.h), so a 4 KB input
// stays under 40 MB, and anything above the cap is a finding.
#include <cstddef>
#include <cstdint>

#include "bitstream/byte_io.h"
#include "codec/coding/base_layer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint32_t leaf_count = 1 + (data[0] & 7);
  const int qbits = 1 + (data[0] >> 3) % 23;
  // draco_size, then Draco's 12-byte header to the traversal type, then
  // num_encoded_vertices and num_faces.
  vdpm::ByteReader in(data + 1, size - 1);
  in.Varint();
  in.Bytes(12);
  in.Varint();
  const uint64_t faces = in.Varint();
  const uint64_t declared = in.ok() ? faces : 0;
  auto base = vdpm::DecodeBaseChunk(data + 1, size - 1, leaf_count, qbits, declared, 1, nullptr);
  auto base_v2 = vdpm::DecodeBaseChunk(data + 1, size - 1, leaf_count, qbits, declared, 2, nullptr);
  if (base_v2.ok() && (!base.ok() || base_v2->faces != base->faces)) __builtin_trap();
  if (base.ok()) {
    // A decoded base splits into its leaves without fault.
    std::vector<vdpm::LeafBase> leaves = vdpm::SplitBaseByLeaf(base.value(), leaf_count);
    size_t faces_out = 0;
    for (const vdpm::LeafBase& l : leaves) faces_out += l.faces.size();
    if (faces_out != base->faces.size()) __builtin_trap();
  }
  return 0;
}
