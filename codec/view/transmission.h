// What a transmission sends (thesis 3.4, 3.5; spec/vdpm-format.md section
// 17): given each leaf's decision for a view and what the receiver already
// holds, the chunks to send and their order.
//
// Merge (static viewing): leaves that still need a base are covered by the
// highest nodes all of whose leaves need one and share one visibility, so
// joint boundaries inside those nodes travel once; visible leaves then get
// their enhancement layers up to their R, invisible ones none.
// Split (dynamic viewing): after a change of view each leaf gets the layers
// its new R needs beyond those the receiver holds (eq. 3.11); nothing the
// receiver holds is sent again.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "bitstream/container.h"
#include "bitstream/status.h"
#include "codec/coding/hierarchy.h"
#include "codec/view/view.h"

namespace vdpm {

// What the receiver holds: built from the packets of streams it received.
struct ReceiverState {
  bool has_header = false;
  std::vector<bool> has_base;          // per leaf (its own or an ancestor's base)
  std::vector<uint32_t> layers;        // per leaf: layers 1..layers[leaf] held
  std::vector<uint32_t> base_nodes;    // nodes whose base chunks it holds
  static ReceiverState Empty(const Hierarchy& h);
  // Records that the chunk (kind, node, layer) has been received.
  void Receive(const Hierarchy& h, ChunkKind kind, uint32_t node, uint32_t layer);
};

struct TransmissionPlan {
  bool send_header = false;
  std::vector<uint32_t> base_nodes;                     // in send order: visible first
  std::vector<std::pair<uint32_t, uint32_t>> layers;    // (leaf, layer) in send order
  std::vector<uint32_t> merged_visible, merged_invisible;  // base nodes above the leaf level
  std::vector<uint32_t> split_nodes;  // held merged nodes some of whose leaves now get layers
};

// `merge` false: every leaf's base is sent on its own (Yang's flat scheme,
// the thesis's baseline), so joint boundaries travel once per leaf.
TransmissionPlan PlanTransmission(const Hierarchy& h, const std::vector<LeafDecision>& decisions,
                                  const ReceiverState& receiver, bool merge = true);

// The thesis's count of what a transmission carries (its Tables 4.4 and
// 4.8): the vertices and faces of every transmitted piece, a merged base
// counting its own joint boundaries once, plus one vertex and two faces for
// each vertex split the decisions ask for beyond `splits_held` (per leaf;
// empty for a receiver that holds none). A vertex shared by two pieces is
// counted in each, so this is not the decoded mesh's size.
struct PieceCounts {
  uint64_t vertices = 0, faces = 0;
};
PieceCounts CountTransmittedPieces(const Hierarchy& h, const TransmissionPlan& plan,
                                   const std::vector<LeafDecision>& decisions,
                                   const std::vector<uint32_t>& splits_held = {});

// The stream's bytes: packets for the plan's chunks, cut from the file.
StatusOr<std::vector<uint8_t>> WriteStream(const std::vector<uint8_t>& file, const ContainerIndex& index,
                                           const Hierarchy& h, const TransmissionPlan& plan);

}  // namespace vdpm
