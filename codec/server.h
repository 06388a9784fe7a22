// The sending side of view-dependent transmission, as `vdpm plan` and
// `vdpm stream` use it: holds a .vdpm file, decides each leaf's resolution
// for a view, plans the transmission against what the receiver holds, and
// cuts the stream.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "codec/decoder.h"
#include "codec/transmission.h"
#include "codec/view.h"

namespace vdpm {

enum class DecisionSource { kVertexNormals, kHierarchy };

struct Transmission {
  std::vector<LeafDecision> decisions;
  TransmissionPlan plan;
  std::vector<uint8_t> stream;  // the packets
  ReceiverState after;          // what the receiver holds once it has the stream
};

// Promises (issue 14): the server sends no chunk it has not validated:
// Open checks every chunk of the file as a receiver would decode it (the
// decoder's checks, leaf base chunks included; see InspectFile) and fails on
// the first that breaks the spec. StateAfter counts as held only what the
// receiver accepted: the file's own bytes for a chunk (a packet whose own
// checksum holds but whose bytes differ is lacking, and sent again).
// Memory and time: Open as InspectFile (the Decoder's bound, decoder.h, for
// the whole file); StateAfter linear in the streams' bytes; a transmission
// linear in the file's size.
class Server {
 public:
  // Takes the file's bytes, validated in full as described above.
  static StatusOr<std::unique_ptr<Server>> Open(std::vector<uint8_t> file);

  const Hierarchy& hierarchy() const { return decoder_->hierarchy(); }
  const ContainerIndex& index() const { return decoder_->index(); }

  // What the receiver holds after the streams in `have` (their bytes).
  StatusOr<ReceiverState> StateAfter(const std::vector<std::vector<uint8_t>>& have) const;

  // `merge` false sends every leaf's own base (Yang's flat scheme).
  StatusOr<Transmission> Transmit(const View& view, ViewingMode mode, DecisionSource source,
                                  const ReceiverState& receiver, bool merge = true);
  // The same for decisions made elsewhere.
  StatusOr<Transmission> TransmitDecisions(std::vector<LeafDecision> decisions, const ReceiverState& receiver,
                                           bool merge = true);
  // The whole mesh at full resolution to an empty receiver: the merged root
  // base and every layer (the reference for a transmission's gain).
  StatusOr<Transmission> TransmitAll();

  // Vertex and face counts of the mesh a receiver in `state` decodes.
  StatusOr<std::pair<size_t, size_t>> DecodedCounts(const ReceiverState& state) const;

 private:
  std::vector<uint8_t> file_;
  std::unique_ptr<Decoder> decoder_;
  std::vector<LeafVertices> leaf_vertices_;  // computed on first use
};

}  // namespace vdpm
