// The hierarchy chunk (spec/vdpm-format.md, "Hierarchy chunk"): the tree's
// shape, the quantization grid, and per node and per leaf layer the figures a
// client needs to choose what to fetch (bounding sphere, normal cone, counts,
// geometric error) without decoding any geometry.
#pragma once

#include <cstdint>
#include <vector>

#include "bitstream/status.h"
#include "codec/grid.h"
#include "codec/tree.h"

namespace vdpm {

struct NodeInfo {
  float center[3] = {0, 0, 0};  // bounding sphere, model units
  float radius = 0;
  float cone_axis[3] = {0, 0, 1};  // normal cone: unit axis and cos(half angle)
  float cone_cos = -1;             // -1: normals point every way (or no faces)
  uint32_t base_vertex_count = 0;  // of the node's merged base
  uint32_t base_face_count = 0;
};

struct LayerInfo {
  uint32_t vertex_count = 0;  // of the leaf with this many layers applied
  uint32_t face_count = 0;
  float geometric_error = 0;  // model units; 0 at full resolution
};

struct Hierarchy {
  Tree tree;
  Grid grid;
  uint64_t vertex_count = 0;  // of the whole mesh at full resolution
  uint64_t face_count = 0;
  std::vector<NodeInfo> nodes;                   // node_count, breadth first
  std::vector<std::vector<LayerInfo>> leaf_layers;  // per leaf: [0] base .. [layer_count]

  uint32_t layer_count(uint32_t leaf) const { return static_cast<uint32_t>(leaf_layers[leaf].size() - 1); }
};

// Limits a decoder enforces (spec "Limits").
constexpr uint32_t kMaxK = 64;
constexpr uint32_t kMaxLeaves = 1u << 16;
constexpr uint32_t kMaxLayers = 255;
constexpr int kMinQbits = 1;
constexpr int kMaxQbits = 23;  // Draco cannot carry 24-bit grid values exactly (spec section 8)

std::vector<uint8_t> WriteHierarchy(const Hierarchy& h);
StatusOr<Hierarchy> ReadHierarchy(const uint8_t* data, size_t size);

}  // namespace vdpm
