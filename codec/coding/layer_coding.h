// Enhancement layers (spec/vdpm-format.md section 11): one layer of a leaf
// is a sequence of rounds; a round is a set of independent vertex splits
// applied in ascending order of the split vertex's local id, no two of whose
// split vertices are neighbours. Coded as one range-coded piece: the chunk's
// position predictor, then per vertex a split flag (none for the neighbours
// of a vertex that split earlier in the round; rounds and the layer end
// where the hierarchy's vertex count says), and per split the wedge size
// (as an offset from half of vs's face count), vl by its geometric rank
// among vs's neighbours, and the new vertex's position as a residual from
// the predictor's weighting of vs, the vertex across the new ring and the
// rest of the ring, coded in the ring's frame (codec/coding/residual_frame.h).
#pragma once

#include <cstdint>
#include <vector>

#include "bitstream/range_coder.h"
#include "bitstream/status.h"
#include "codec/coding/attributes.h"
#include "codec/coding/costs.h"
#include "codec/coding/leaf_mesh.h"

namespace vdpm {

// The encoder's description of one split: which vertex splits, and the
// vertices of the two faces it re-creates, in local ids.
struct PlannedSplit {
  uint32_t vs = 0, vl = 0, vr = 0;
  GridPos position{0, 0, 0};
  uint32_t tag = 0;  // the caller's: per-corner attributes find the split's values by it
};

// The adaptive models of a leaf's layer chunks (spec section 11). Layer 1
// starts with them all at one half; each later layer starts where the
// leaf's previous layer left them (its statistics are the best prior there
// is, and layer l needs layer l - 1 decoded anyway): the cow's file -2.1%.
struct LayerModels {
  // Split flags by a context both sides know before the flag: base border
  // vertices (locked in the encoder, they rarely split), then interior
  // vertices by face count.
  static constexpr int kFlagContexts = 7;
  BitModel flag[kFlagContexts];
  // vl_rank by the bit length of the neighbour count, as a tree up to
  // TreeModel::kMaxTreeBits bits (longer ones are coded directly).
  TreeModel vl[TreeModel::kMaxTreeBits + 1];
  // The wedge by the split vertex's face count (spec: wedge class).
  static constexpr int kWedgeClasses = 4;
  SIntModel wedge[kWedgeClasses];
  // The residual in the ring's frame: two components along the surface
  // (alike, so one model), one across it.
  SIntModel tangent, normal;
};

// Encodes one layer of `rounds` with whichever predictor gives the shortest
// chunk, and applies it to `mesh` (the state the decoder will have before
// this layer). `models` holds the state the leaf's previous layer left
// (fresh for layer 1) and is left as this layer leaves it. Each round must
// be nonempty with distinct vs, no two of them neighbours in `mesh` as the
// round starts. Fails if a split is not possible on `mesh` or breaks that
// rule.
// `rings`, if given, receives each split's ring (for the attribute streams).
StatusOr<std::vector<uint8_t>> EncodeLayer(const std::vector<std::vector<PlannedSplit>>& rounds, LeafMesh* mesh,
                                           LayerModels* models, LayerRings* rings = nullptr);

// The most vertex splits a layer chunk of `size` bytes may hold (spec
// section 13, Limits); DecodeLayer rejects a layer that the hierarchy says
// adds more vertices.
constexpr uint64_t kMaxSplitsPerLayerByte = 160;
inline uint64_t MaxSplitsInLayerChunk(size_t size) { return kMaxSplitsPerLayerByte * (uint64_t(size) + kRangeTailBytes); }

// The most faces a split vertex may lie in (spec section 11, step 4): it
// keeps every vl score (a sum of squared grid distances, each below 2^48)
// below 2^63.
constexpr uint32_t kMaxSplitFaces = 32768;

// Decodes one layer against `mesh` and applies it (mesh->UndoLastSplit()
// undoes its splits one by one, mesh->LastSplit() describes each). The layer
// must bring the leaf to `expected_vertex_count` vertices (the hierarchy's
// figure). `models` as for EncodeLayer: the state the leaf's previous layer
// left, updated. On error `mesh` holds the splits applied before the bad
// one and `models` is spent; the caller undoes or discards both.
// `rings`, if given, receives each split's ring.
Status DecodeLayer(const uint8_t* data, size_t size, int qbits, uint32_t expected_vertex_count, LeafMesh* mesh,
                   LayerModels* models, ByteCosts* costs, LayerRings* rings = nullptr);

// A leaf's attribute values and the models of their streams (version 2).
struct LeafAttributes {
  // Per attribute: `components` integers per local id (domain 0), or per
  // corner 3 f + k of the leaf's faces (domain 1).
  std::vector<std::vector<int32_t>> values;
  std::vector<AttributeModels> models;        // per attribute, carried from layer to layer
  // The encoder's, per attribute of domain 1: each planned split's values
  // of its new vertex, by PlannedSplit::tag.
  std::vector<PlannedFanValues> planned;
};

// A layer chunk of a file with attributes (spec/vdpm-format-v2.md section
// 22): the geometry stream (everything above, as version 1's layer chunk),
// then one range-coded stream per attribute, each stream but the last
// preceded by its size (varint). Without attributes the chunk is the
// geometry stream alone.
struct LayerStream {
  const uint8_t* data;
  size_t size;
};
StatusOr<std::vector<LayerStream>> SplitLayerStreams(const uint8_t* data, size_t size, size_t attribute_count);
std::vector<uint8_t> JoinLayerStreams(const std::vector<std::vector<uint8_t>>& streams);

// EncodeLayer plus the attribute streams: leaf_attributes->values must hold
// every value up to the layer's last new vertex (local ids); its models are
// carried as LayerModels are.
StatusOr<std::vector<uint8_t>> EncodeLayerChunk(const std::vector<std::vector<PlannedSplit>>& rounds, LeafMesh* mesh,
                                                LayerModels* models, const std::vector<AttributeInfo>& attributes,
                                                LeafAttributes* leaf_attributes);
// DecodeLayer plus the attribute streams: those whose bit in `decode_mask`
// (bit i: record i) is set are decoded, and leaf_attributes->values[i] grow
// by the layer's new vertices; the others are skipped (their framing is
// checked). On error, as DecodeLayer.
Status DecodeLayerChunk(const uint8_t* data, size_t size, int qbits, const std::vector<AttributeInfo>& attributes,
                        uint32_t decode_mask, uint32_t expected_vertex_count, LeafMesh* mesh, LayerModels* models,
                        LeafAttributes* leaf_attributes, ByteCosts* costs);

}  // namespace vdpm
