#include "codec/view/transmission.h"

#include <algorithm>
#include <map>

#include "bitstream/packet.h"

namespace vdpm {

ReceiverState ReceiverState::Empty(const Hierarchy& h) {
  ReceiverState r;
  r.has_base.assign(h.tree.leaf_count(), false);
  r.layers.assign(h.tree.leaf_count(), 0);
  // Empty nodes have no base chunk: their leaves' (empty) bases need nothing.
  for (uint32_t leaf = 0; leaf < h.tree.leaf_count(); ++leaf)
    if (h.leaf_layers[leaf][0].face_count == 0) r.has_base[leaf] = true;
  return r;
}

void ReceiverState::Receive(const Hierarchy& h, ChunkKind kind, uint32_t node, uint32_t layer) {
  if (kind == ChunkKind::kHierarchy) {
    has_header = true;
  } else if (kind == ChunkKind::kBase && node < h.tree.node_count()) {
    const uint32_t first = h.tree.FirstLeafUnder(node);
    for (uint32_t l = first; l < first + h.tree.LeavesUnder(node); ++l) has_base[l] = true;
    base_nodes.push_back(node);
  } else if (kind == ChunkKind::kLayer && h.tree.IsLeafNode(node) && node < h.tree.node_count()) {
    const uint32_t leaf = node - h.tree.first_leaf_node();
    // Layers count only while contiguous from 1: a later layer without the
    // ones before it cannot be applied yet.
    if (layer == layers[leaf] + 1) layers[leaf] = layer;
  }
}

namespace {

// Covers the leaves under `node` that need a base with merged nodes.
void Cover(const Hierarchy& h, uint32_t node, const std::vector<LeafDecision>& d, const ReceiverState& r, bool merge,
           std::vector<uint32_t>* nodes) {
  const uint32_t first = h.tree.FirstLeafUnder(node), count = h.tree.LeavesUnder(node);
  bool all_need = true, any_need = false, same = true;
  for (uint32_t l = first; l < first + count; ++l) {
    all_need = all_need && !r.has_base[l];
    any_need = any_need || !r.has_base[l];
    same = same && d[l].visible == d[first].visible;
  }
  if (!any_need) return;
  if ((merge && all_need && same) || h.tree.IsLeafNode(node)) {
    if (h.nodes[node].base_face_count > 0) nodes->push_back(node);
    return;
  }
  for (uint32_t c = 0; c < h.tree.k; ++c) Cover(h, h.tree.Child(node, c), d, r, merge, nodes);
}

}  // namespace

TransmissionPlan PlanTransmission(const Hierarchy& h, const std::vector<LeafDecision>& d, const ReceiverState& r,
                                  bool merge) {
  TransmissionPlan plan;
  plan.send_header = !r.has_header;
  std::vector<uint32_t> nodes;
  Cover(h, 0, d, r, merge, &nodes);
  // Visible merged bases first, then invisible; within each, node order.
  auto visible = [&](uint32_t node) { return d[h.tree.FirstLeafUnder(node)].visible; };
  std::stable_partition(nodes.begin(), nodes.end(), visible);
  plan.base_nodes = nodes;
  for (uint32_t n : nodes)
    if (!h.tree.IsLeafNode(n)) (visible(n) ? plan.merged_visible : plan.merged_invisible).push_back(n);
  // Layers: round by round over the visible leaves, most facing first.
  std::vector<uint32_t> order;
  for (uint32_t leaf = 0; leaf < d.size(); ++leaf)
    if (d[leaf].visible && d[leaf].layers > r.layers[leaf]) order.push_back(leaf);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return d[a].cos_theta > d[b].cos_theta; });
  uint32_t max_layer = 0;
  for (uint32_t leaf : order) max_layer = std::max(max_layer, d[leaf].layers);
  for (uint32_t l = 1; l <= max_layer; ++l)
    for (uint32_t leaf : order)
      if (l > r.layers[leaf] && l <= d[leaf].layers) plan.layers.push_back({leaf, l});
  // Split nodes: merged nodes the receiver holds whose leaves get more now.
  for (uint32_t n : r.base_nodes) {
    if (h.tree.IsLeafNode(n)) continue;
    const uint32_t first = h.tree.FirstLeafUnder(n);
    for (uint32_t leaf : order)
      if (leaf >= first && leaf < first + h.tree.LeavesUnder(n)) {
        plan.split_nodes.push_back(n);
        break;
      }
  }
  return plan;
}

StatusOr<std::vector<uint8_t>> WriteStream(const std::vector<uint8_t>& file, const ContainerIndex& index,
                                           const Hierarchy& h, const TransmissionPlan& plan) {
  std::map<std::tuple<int, uint32_t, uint32_t>, const ChunkEntry*> entry;
  for (const ChunkEntry& e : index.chunks) entry[{static_cast<int>(e.kind), e.node, e.layer}] = &e;
  std::vector<uint8_t> out;
  auto chunk = [&](ChunkKind kind, uint32_t node, uint32_t layer) -> Status {
    auto it = entry.find({static_cast<int>(kind), node, layer});
    if (it == entry.end()) return Status::Error("internal: plan names a chunk the file lacks");
    const ChunkEntry& e = *it->second;
    Packet p;
    p.type = static_cast<uint8_t>(kind);
    p.node = node;
    p.layer = layer;
    // The header packet carries the file's start: header, directory and the
    // hierarchy chunk (always the first chunk).
    const uint64_t begin = kind == ChunkKind::kHierarchy ? 0 : e.offset;
    p.payload.assign(file.begin() + static_cast<std::ptrdiff_t>(begin),
                     file.begin() + static_cast<std::ptrdiff_t>(e.offset + e.length));
    WritePacket(p, &out);
    return Status();
  };
  if (plan.send_header) VDPM_RETURN_IF_ERROR(chunk(ChunkKind::kHierarchy, 0, 0));
  for (uint32_t n : plan.base_nodes) VDPM_RETURN_IF_ERROR(chunk(ChunkKind::kBase, n, 0));
  for (const auto& [leaf, layer] : plan.layers)
    VDPM_RETURN_IF_ERROR(chunk(ChunkKind::kLayer, h.tree.LeafNode(leaf), layer));
  return out;
}

PieceCounts CountTransmittedPieces(const Hierarchy& h, const TransmissionPlan& plan,
                                   const std::vector<LeafDecision>& decisions,
                                   const std::vector<uint32_t>& splits_held) {
  PieceCounts c;
  for (uint32_t n : plan.base_nodes) c.vertices += h.nodes[n].base_vertex_count, c.faces += h.nodes[n].base_face_count;
  for (uint32_t leaf = 0; leaf < decisions.size(); ++leaf) {
    const uint32_t held = leaf < splits_held.size() ? splits_held[leaf] : 0;
    if (decisions[leaf].visible && decisions[leaf].splits > held) {
      c.vertices += decisions[leaf].splits - held;
      c.faces += 2 * uint64_t(decisions[leaf].splits - held);
    }
  }
  return c;
}

}  // namespace vdpm
