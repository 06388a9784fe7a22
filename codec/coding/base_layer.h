// Base layers (spec/vdpm-format.md, "Base chunk" and "Vertex keys").
//
// A base chunk holds the merged base layer of one node: the union of the
// base layers of the leaves under it, so each joint-boundary vertex between
// those leaves is coded once. Connectivity and positions are a Draco
// Edgebreaker mesh on the file's grid. Draco reorders vertices and faces, so
// vertex identity never relies on Draco's order: every base vertex has a key
// (its grid position and a tie rank t, nonzero only where several base
// vertices of the file share a grid position), the chunk carries the nonzero
// ranks, and each leaf numbers its base vertices in key order.
#pragma once

#include <cstdint>
#include <tuple>
#include <vector>

#include "bitstream/status.h"
#include "codec/coding/attributes.h"
#include "codec/coding/costs.h"
#include "codec/coding/grid.h"
#include "codec/coding/hierarchy.h"
#include "codec/io/mesh.h"

namespace vdpm {

struct VertexKey {
  GridPos q{0, 0, 0};
  uint32_t t = 0;
  bool operator<(const VertexKey& o) const { return std::tie(q, t) < std::tie(o.q, o.t); }
  bool operator==(const VertexKey& o) const { return q == o.q && t == o.t; }
};

// A node's merged base: distinct vertices, faces, and each face's leaf
// relative to the node's first leaf.
struct BaseMesh {
  std::vector<VertexKey> vertices;
  std::vector<Triangle> faces;
  std::vector<uint32_t> face_leaf;
  // Version 2 (spec section 22): per attribute of attribute_info (the
  // hierarchy's, in its order), `components` integers per vertex, in the
  // order of `vertices` (domain 0), or per corner 3 f + k of `faces`
  // (domain 1). Empty without attributes.
  std::vector<AttributeInfo> attribute_info;
  std::vector<std::vector<int32_t>> attributes;
};

// One leaf's base in the spec's local numbering: vertices sorted by key.
struct LeafBase {
  std::vector<VertexKey> vertices;
  std::vector<Triangle> faces;
  std::vector<std::vector<int32_t>> attributes;  // as BaseMesh's, by local id (empty: not read)
};

// Whether some directed edge (a then b, in a face's corner order) lies in
// two of `faces` (spec section 10 makes such a base invalid). Faces must
// index below vertex_count. Linear time.
bool HasDirectedEdgeTwice(const std::vector<Triangle>& faces, uint32_t vertex_count);

// Splits a node's base into its `leaf_count` leaves' bases.
std::vector<LeafBase> SplitBaseByLeaf(const BaseMesh& base, uint32_t leaf_count);

// How a base chunk's Draco mesh holds grid positions (spec section 10):
// decoders read both; the encoder writes integers, 17 bytes a chunk shorter.
enum class DracoPositions { kInteger, kQuantizedFloat };

// The most base faces a Draco mesh may code per byte (spec section 10) in a
// file of `format_version`. The most regular meshes Draco codes take about
// 16 (a flat 700 x 700 grid at 12 bits). Version 1 allows 256, which lets a
// hostile face count make Draco allocate about 9 KB per byte of the chunk
// (34 bytes a face); version 2 allows 32, about 1.1 KB.
constexpr uint64_t MaxBaseFacesPerDracoByte(uint16_t format_version) { return format_version >= 2 ? 32 : 256; }

// Encodes a base chunk payload for a file of `format_version`. `leaf_count`
// is the number of leaves under the node (1 for a leaf node: no face_leaf
// stream is written). Fails on a vertex off the qbits grid, and on a base
// that Draco codes in fewer bytes than the version's faces-per-byte bound
// allows (never seen: the bound is twice the densest mesh measured).
StatusOr<std::vector<uint8_t>> EncodeBaseChunk(const BaseMesh& base, uint32_t leaf_count, int qbits,
                                               uint16_t format_version, DracoPositions positions = DracoPositions::kInteger);

// Decodes and validates a base chunk payload for a node whose hierarchy
// record declares `expected_faces` base faces: checked against the Draco
// header and the chunk's size before Draco allocates anything. `costs`, if
// given, receives the chunk's bytes by category. `attributes`: the
// hierarchy's (version 2), which the Draco mesh must carry after its
// position, each value in range and equal on every Draco copy of a vertex;
// attributes whose bit in `read_mask` (bit i: record i) is clear are
// checked as present but their values not read (left empty).
StatusOr<BaseMesh> DecodeBaseChunk(const uint8_t* data, size_t size, uint32_t leaf_count, int qbits,
                                   uint64_t expected_faces, uint16_t format_version, ByteCosts* costs,
                                   const std::vector<AttributeInfo>& attributes = {}, uint32_t read_mask = ~0u);

// Decodes node `node`'s base chunk and checks everything spec section 10
// requires of it against the hierarchy: the Draco header, the node's vertex
// and face counts, each leaf's vertex_count(0) and face_count(0). Returns
// the bases of the node's leaves (local ids). The one check of a base chunk
// that the decoder, `info` and the server all use.
StatusOr<std::vector<LeafBase>> DecodeNodeBase(const Hierarchy& h, uint32_t node, const uint8_t* data, size_t size,
                                               ByteCosts* costs, uint32_t read_mask = ~0u);

}  // namespace vdpm
