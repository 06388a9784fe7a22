// The vertex map chunk (spec/vdpm-format-v2.md, "Vertex map chunk"): for
// every vertex of every leaf at full resolution, the index of the input
// vertex it came from, so that an application can re-attach data the codec
// does not carry (ids, labels, per-vertex fields) to any decoded selection.
//
// Entries are listed leaf by leaf, local ids in order (spec section 9), so a
// leaf's entries start at an offset the hierarchy alone gives, and every
// decoded vertex (a coarse selection's vertices are full-resolution vertices
// too) has one. A joint-boundary vertex is listed in each leaf that has it,
// with the same index. Optional (`vdpm encode --vertex-map`): it costs about
// log2(input vertices) bits a vertex in the file (the cow: 4742 bytes) and,
// in a transmission, only its directory entry: it is the last chunk and no
// view needs it.
#pragma once

#include <cstdint>
#include <vector>

#include "bitstream/status.h"
#include "codec/coding/hierarchy.h"

namespace vdpm {

struct VertexMap {
  uint32_t input_vertex_count = 0;
  // entries[leaf_offset[leaf] + local id]: the input vertex index.
  std::vector<uint32_t> entries;
  std::vector<uint64_t> leaf_offset;  // leaf_count + 1 values

  uint32_t InputVertex(uint32_t leaf, uint32_t local_id) const { return entries[leaf_offset[leaf] + local_id]; }
};

// Bits per entry: the smallest b with 2^b >= input_vertex_count (0 for one
// input vertex).
int VertexMapEntryBits(uint32_t input_vertex_count);

// The chunk's payload. `entries` in the order above; each below
// `input_vertex_count` (>= 1).
std::vector<uint8_t> EncodeVertexMap(uint32_t input_vertex_count, const std::vector<uint32_t>& entries);

// Parses and validates a vertex map chunk against `h` (its leaves' full
// vertex counts give the number of entries). Untrusted input: the chunk's
// length is compared with what the hierarchy implies before anything is
// allocated, so the work and memory are linear in the chunk's size; every
// entry is checked against input_vertex_count, and the padding bits must be
// zero.
StatusOr<VertexMap> DecodeVertexMap(const Hierarchy& h, const uint8_t* data, size_t size);

}  // namespace vdpm
