#include "codec/coding/vertex_map.h"

#include <string>

#include "bitstream/byte_io.h"

namespace vdpm {

int VertexMapEntryBits(uint32_t input_vertex_count) {
  int b = 0;
  while (b < 32 && (uint64_t(1) << b) < input_vertex_count) ++b;
  return b;
}

std::vector<uint8_t> EncodeVertexMap(uint32_t input_vertex_count, const std::vector<uint32_t>& entries) {
  ByteWriter w;
  w.Varint(input_vertex_count);
  const int bits = VertexMapEntryBits(input_vertex_count);
  // Entries packed least significant bit first, each entry's bits in order
  // of significance, the last byte padded with zeros.
  uint64_t accumulator = 0;
  int filled = 0;
  for (uint32_t e : entries) {
    accumulator |= uint64_t(e) << filled;
    filled += bits;
    while (filled >= 8) {
      w.U8(static_cast<uint8_t>(accumulator));
      accumulator >>= 8;
      filled -= 8;
    }
  }
  if (filled > 0) w.U8(static_cast<uint8_t>(accumulator));
  return w.Take();
}

StatusOr<VertexMap> DecodeVertexMap(const Hierarchy& h, const uint8_t* data, size_t size) {
  ByteReader r(data, size);
  VertexMap map;
  const uint64_t count = r.VarintAtMost(UINT32_MAX, "input_vertex_count");
  if (!r.ok()) return Status::Error("vertex map: " + r.error());
  if (count == 0) return Status::Error("vertex map: input_vertex_count is 0");
  map.input_vertex_count = static_cast<uint32_t>(count);
  const uint32_t leaves = h.tree.leaf_count();
  map.leaf_offset.resize(leaves + 1);
  uint64_t total = 0;
  for (uint32_t leaf = 0; leaf < leaves; ++leaf) {
    map.leaf_offset[leaf] = total;
    total += h.leaf_layers[leaf].back().vertex_count;
  }
  map.leaf_offset[leaves] = total;
  const int bits = VertexMapEntryBits(map.input_vertex_count);
  // total < 2^48 (65536 leaves of < 2^32 vertices), so total * bits fits.
  const uint64_t need = (total * uint64_t(bits) + 7) / 8;
  if (need != r.remaining())
    return Status::Error("vertex map: " + std::to_string(r.remaining()) + " bytes of entries; the hierarchy's " +
                         std::to_string(total) + " vertices at " + std::to_string(bits) + " bits need " +
                         std::to_string(need));
  const uint8_t* p = data + r.position();
  map.entries.resize(static_cast<size_t>(total));
  uint64_t accumulator = 0;
  int filled = 0;
  size_t next = 0;
  const uint64_t mask = bits == 0 ? 0 : (uint64_t(1) << bits) - 1;
  for (uint64_t i = 0; i < total; ++i) {
    while (filled < bits) {
      accumulator |= uint64_t(p[next++]) << filled;
      filled += 8;
    }
    const uint64_t e = accumulator & mask;
    accumulator >>= bits;
    filled -= bits;
    if (e >= map.input_vertex_count)
      return Status::Error("vertex map: entry " + std::to_string(i) + " is " + std::to_string(e) + ", not below " +
                           std::to_string(map.input_vertex_count));
    map.entries[static_cast<size_t>(i)] = static_cast<uint32_t>(e);
  }
  if (accumulator != 0) return Status::Error("vertex map: padding bits are not zero");
  return map;
}

}  // namespace vdpm
