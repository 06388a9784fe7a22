#include "codec/stream_decoder.h"

#include <map>

#include "bitstream/crc32c.h"

namespace vdpm {

// Chunks received so far, keyed by (kind, node, layer).
class StreamDecoder::Received : public ChunkFetcher {
 public:
  bool Available(const ChunkEntry& e) const override { return chunks_.count(Key(e.kind, e.node, e.layer)) > 0; }
  Status Fetch(const ChunkEntry& e, std::vector<uint8_t>* bytes) override {
    auto it = chunks_.find(Key(e.kind, e.node, e.layer));
    if (it == chunks_.end()) return Status::Error("not received");
    *bytes = it->second;
    return Status();
  }
  void Add(ChunkKind kind, uint32_t node, uint32_t layer, std::vector<uint8_t> bytes) {
    chunks_[Key(kind, node, layer)] = std::move(bytes);
  }
  bool Has(ChunkKind kind, uint32_t node, uint32_t layer) const { return chunks_.count(Key(kind, node, layer)) > 0; }

 private:
  static std::tuple<int, uint32_t, uint32_t> Key(ChunkKind k, uint32_t n, uint32_t l) { return {int(k), n, l}; }
  std::map<std::tuple<int, uint32_t, uint32_t>, std::vector<uint8_t>> chunks_;
};

StreamDecoder::StreamDecoder() : pending_(std::make_unique<Received>()) { received_ = pending_.get(); }
StreamDecoder::~StreamDecoder() = default;

void StreamDecoder::Feed(const uint8_t* data, size_t size) {
  reader_.Push(data, size);
  Packet packet;
  std::string problem;
  for (;;) {
    PacketReader::Result r = reader_.Next(&packet, &problem);
    if (r == PacketReader::Result::kNeedMore) break;
    if (r == PacketReader::Result::kDamaged) problems_.push_back("packet rejected: " + problem);
    else Apply(std::move(packet));
  }
}

void StreamDecoder::Finish() {
  if (reader_.Finish(nullptr)) Feed(nullptr, 0);
  reader_ = PacketReader();  // the next stream starts clean
}

void StreamDecoder::Apply(Packet packet) {
  if (!fatal_.ok()) return;
  const std::string what = "packet (type " + std::to_string(packet.type) + ", node " + std::to_string(packet.node) +
                           ", layer " + std::to_string(packet.layer) + ")";
  const ChunkKind kind = static_cast<ChunkKind>(packet.type);
  if (kind == ChunkKind::kHierarchy) {
    if (decoder_) {
      if (packet.payload != header_payload_)
        fatal_ = Status::Error("stream header from a different file than the first stream's");
      return;  // a repeat of the header we have
    }
    const std::vector<uint8_t>& p = packet.payload;
    auto index = ParseContainerIndex(p.data(), p.size(), 0);
    if (!index.ok()) {
      problems_.push_back(what + " rejected: " + index.status().message());
      return;
    }
    const ChunkEntry& h = index->chunks[0];
    if (h.offset + h.length != p.size()) {
      problems_.push_back(what + " rejected: header packet does not end with the hierarchy chunk");
      return;
    }
    std::vector<uint8_t> hierarchy(p.begin() + static_cast<std::ptrdiff_t>(h.offset), p.end());
    auto decoder = Decoder::OpenIndexed(std::move(index.value()), hierarchy, std::move(pending_));
    if (!decoder.ok()) {
      fatal_ = decoder.status();
      return;
    }
    decoder_ = std::move(decoder.value());
    header_payload_ = std::move(packet.payload);
    damaged_.assign(decoder_->leaf_count(), false);
    Refresh();
    return;
  }
  if (decoder_) {
    // Check against the file's directory before keeping it.
    const ContainerIndex& index = decoder_->index();
    const ChunkEntry* entry = nullptr;
    for (const ChunkEntry& e : index.chunks)
      if (e.kind == kind && e.node == packet.node && e.layer == packet.layer) entry = &e;
    if (!entry) {
      problems_.push_back(what + " rejected: the file has no such chunk");
      return;
    }
    Status ok = VerifyChunk(*entry, packet.payload.data(), packet.payload.size());
    if (!ok.ok()) {
      problems_.push_back(what + " rejected: " + ok.message() + " against the file's directory");
      return;
    }
  }
  received_->Add(kind, packet.node, packet.layer, std::move(packet.payload));
  if (decoder_) Refresh();
}

// Brings every leaf to what has been received: present once a base is
// available, with the layers received contiguously from 1.
void StreamDecoder::Refresh() {
  const Hierarchy& h = decoder_->hierarchy();
  const Tree& tree = h.tree;
  std::vector<int> want(tree.leaf_count(), Decoder::kAbsent);
  for (uint32_t leaf = 0; leaf < tree.leaf_count(); ++leaf) {
    if (damaged_[leaf]) continue;
    bool base = h.leaf_layers[leaf][0].face_count == 0;
    for (uint32_t node = tree.LeafNode(leaf);; node = tree.Parent(node)) {
      base = base || received_->Has(ChunkKind::kBase, node, 0);
      if (node == 0) break;
    }
    if (!base) continue;
    uint32_t layers = 0;
    while (layers < h.layer_count(leaf) && received_->Has(ChunkKind::kLayer, tree.LeafNode(leaf), layers + 1)) ++layers;
    want[leaf] = static_cast<int>(layers);
  }
  Status st = decoder_->Select(want);
  if (st.ok()) return;
  // Leaves that failed are left out by the decoder; stop retrying them.
  for (uint32_t leaf = 0; leaf < tree.leaf_count(); ++leaf)
    if (want[leaf] != Decoder::kAbsent && decoder_->selected(leaf) == Decoder::kAbsent) {
      damaged_[leaf] = true;
      ++leaves_failed_;
    }
  problems_.push_back(st.message());
  ++leaf_problem_lines_;
}

DecodedMesh StreamDecoder::Mesh() const { return decoder_ ? decoder_->Mesh() : DecodedMesh(); }

}  // namespace vdpm
