// Enhancement layers (spec/vdpm-format.md, "Layer chunk"): one layer of a
// leaf is a set of vertex splits applied in ascending order of the split
// vertex's local id. Coded as four symbol streams: a split flag per current
// vertex, the index of vl among vs's sorted neighbours, the wedge size minus
// one, and the new vertex's position as a residual from the mean of its
// neighbours after the split.
#pragma once

#include <cstdint>
#include <vector>

#include "bitstream/status.h"
#include "codec/costs.h"
#include "codec/leaf_mesh.h"

namespace vdpm {

// A split in the form the decoder keeps, to re-apply it without decoding.
struct VertexSplit {
  uint32_t vs = 0, vl = 0, wedge = 0;
  GridPos position{0, 0, 0};
};

// The encoder's description of one split: which vertex splits, and the
// vertices of the two faces it re-creates, in local ids.
struct PlannedSplit {
  uint32_t vs = 0, vl = 0, vr = 0;
  GridPos position{0, 0, 0};
};

// Encodes one layer and applies it to `mesh` (the state the decoder will have
// before this layer). `splits` must have distinct vs. Fails if a split is not
// possible on `mesh`.
StatusOr<std::vector<uint8_t>> EncodeLayer(std::vector<PlannedSplit> splits, LeafMesh* mesh);

// Decodes one layer against `mesh`, applies it, and returns the splits in
// application order (with undo records in `undo`). On error `mesh` holds
// the splits applied before the bad one; the caller discards it.
StatusOr<std::vector<VertexSplit>> DecodeLayer(const uint8_t* data, size_t size, int qbits, LeafMesh* mesh,
                                               std::vector<SplitUndo>* undo, ByteCosts* costs);

}  // namespace vdpm
