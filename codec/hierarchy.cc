#include "codec/hierarchy.h"

#include <cmath>

#include "bitstream/byte_io.h"

namespace vdpm {

std::vector<uint8_t> WriteHierarchy(const Hierarchy& h) {
  ByteWriter w;
  w.Varint(h.tree.k);
  w.Varint(h.tree.levels);
  w.U8(static_cast<uint8_t>(h.grid.bits));
  for (double c : h.grid.origin) w.F64(c);
  w.F64(h.grid.step);
  w.Varint(h.vertex_count);
  w.Varint(h.face_count);
  for (const NodeInfo& n : h.nodes) {
    for (float c : n.center) w.F32(c);
    w.F32(n.radius);
    for (float c : n.cone_axis) w.F32(c);
    w.F32(n.cone_cos);
    w.Varint(n.base_vertex_count);
    w.Varint(n.base_face_count);
  }
  for (const auto& layers : h.leaf_layers) {
    w.Varint(layers.size() - 1);
    for (const LayerInfo& l : layers) {
      w.Varint(l.vertex_count);
      w.Varint(l.face_count);
      w.F32(l.geometric_error);
    }
  }
  return w.Take();
}

StatusOr<Hierarchy> ReadHierarchy(const uint8_t* data, size_t size) {
  ByteReader r(data, size);
  Hierarchy h;
  h.tree.k = static_cast<uint32_t>(r.VarintAtMost(kMaxK, "k"));
  h.tree.levels = static_cast<uint32_t>(r.VarintAtMost(64, "levels"));
  if (!r.ok()) return Status::Error("hierarchy: " + r.error());
  if (h.tree.k < 1 || h.tree.k > kMaxK) return Status::Error("hierarchy: k out of range (1.." + std::to_string(kMaxK) + ")");
  if (h.tree.LevelSize(h.tree.levels) > kMaxLeaves)
    return Status::Error("hierarchy: more than " + std::to_string(kMaxLeaves) + " leaves or levels out of range");
  h.grid.bits = r.U8();
  for (double& c : h.grid.origin) c = r.F64();
  h.grid.step = r.F64();
  if (h.grid.bits < kMinQbits || h.grid.bits > kMaxQbits) return Status::Error("hierarchy: qbits out of range (1..23)");
  if (!std::isfinite(h.grid.origin[0]) || !std::isfinite(h.grid.origin[1]) || !std::isfinite(h.grid.origin[2]) ||
      !std::isfinite(h.grid.step) || !(h.grid.step > 0))
    return Status::Error("hierarchy: grid origin or step not finite and positive");
  h.vertex_count = r.VarintAtMost(UINT32_MAX, "vertex_count");
  h.face_count = r.VarintAtMost(UINT32_MAX, "face_count");
  const uint32_t node_count = h.tree.node_count();
  // Every node record takes at least 34 bytes: bound before allocating.
  if (!r.ok()) return Status::Error("hierarchy: " + r.error());
  if (uint64_t(node_count) * 34 > r.remaining()) return Status::Error("hierarchy: truncated node records");
  h.nodes.resize(node_count);
  for (NodeInfo& n : h.nodes) {
    for (float& c : n.center) c = r.F32();
    n.radius = r.F32();
    for (float& c : n.cone_axis) c = r.F32();
    n.cone_cos = r.F32();
    n.base_vertex_count = static_cast<uint32_t>(r.VarintAtMost(UINT32_MAX, "base_vertex_count"));
    n.base_face_count = static_cast<uint32_t>(r.VarintAtMost(UINT32_MAX, "base_face_count"));
    bool finite = std::isfinite(n.radius) && n.radius >= 0 && std::isfinite(n.cone_cos) && n.cone_cos >= -1 &&
                  n.cone_cos <= 1;
    for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(n.center[k]) && std::isfinite(n.cone_axis[k]);
    if (r.ok() && !finite) r.Fail("node bounding sphere or normal cone not finite or out of range");
  }
  const uint32_t leaves = h.tree.leaf_count();
  h.leaf_layers.resize(leaves);
  uint64_t full_faces = 0;
  for (uint32_t leaf = 0; leaf < leaves && r.ok(); ++leaf) {
    uint64_t count = r.VarintAtMost(kMaxLayers, "layer_count");
    if (!r.ok()) break;
    // Each layer record takes at least 6 bytes: bound before allocating.
    if ((count + 1) * 6 > r.remaining()) {
      r.Fail("truncated layer records");
      break;
    }
    auto& layers = h.leaf_layers[leaf];
    layers.resize(count + 1);
    for (uint64_t l = 0; l <= count && r.ok(); ++l) {
      LayerInfo& info = layers[l];
      info.vertex_count = static_cast<uint32_t>(r.VarintAtMost(UINT32_MAX, "layer vertex_count"));
      info.face_count = static_cast<uint32_t>(r.VarintAtMost(UINT32_MAX, "layer face_count"));
      info.geometric_error = r.F32();
      if (!r.ok()) break;
      if (!std::isfinite(info.geometric_error) || info.geometric_error < 0) r.Fail("geometric_error not finite and >= 0");
      if (l > 0) {
        const LayerInfo& prev = layers[l - 1];
        if (info.vertex_count < prev.vertex_count ||
            uint64_t(info.face_count) != uint64_t(prev.face_count) + 2ull * (info.vertex_count - prev.vertex_count))
          r.Fail("leaf " + std::to_string(leaf) + " layer " + std::to_string(l) + " counts inconsistent with vertex splits");
      }
    }
    if (!r.ok()) break;
    const NodeInfo& node = h.nodes[h.tree.LeafNode(leaf)];
    if (layers[0].face_count != node.base_face_count || layers[0].vertex_count != node.base_vertex_count)
      r.Fail("leaf " + std::to_string(leaf) + " base counts differ from its node's");
    full_faces += layers.back().face_count;
  }
  if (r.ok() && !r.at_end()) r.Fail("trailing bytes");
  if (r.ok() && full_faces != h.face_count) r.Fail("leaf face counts do not add up to face_count");
  if (r.ok())
    for (uint32_t n = 0; n < h.tree.first_leaf_node(); ++n) {
      uint64_t sum = 0;
      for (uint32_t c = 0; c < h.tree.k; ++c) sum += h.nodes[h.tree.Child(n, c)].base_face_count;
      if (sum != h.nodes[n].base_face_count) {
        r.Fail("node " + std::to_string(n) + " base face count is not its children's sum");
        break;
      }
    }
  if (!r.ok()) return Status::Error("hierarchy: " + r.error());
  return h;
}

}  // namespace vdpm
