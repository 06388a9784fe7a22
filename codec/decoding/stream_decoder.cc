#include "codec/decoding/stream_decoder.h"

#include <map>
#include <new>

#include "bitstream/crc32c.h"

namespace vdpm {

// Chunks received so far, keyed by (kind, node, layer): only chunks that
// matched the file's directory.
class StreamDecoder::Received : public ChunkFetcher {
 public:
  bool Available(const ChunkEntry& e) const override { return chunks_.count(Key(e.kind, e.node, e.layer)) > 0; }
  Status Fetch(const ChunkEntry& e, std::vector<uint8_t>* bytes) override {
    auto it = chunks_.find(Key(e.kind, e.node, e.layer));
    if (it == chunks_.end()) return Status::Error("not received");
    *bytes = it->second;
    return Status();
  }
  // False (nothing changed) when the chunk is held already.
  bool Add(ChunkKind kind, uint32_t node, uint32_t layer, std::vector<uint8_t> bytes) {
    return chunks_.emplace(Key(kind, node, layer), std::move(bytes)).second;
  }
  bool Has(ChunkKind kind, uint32_t node, uint32_t layer) const { return chunks_.count(Key(kind, node, layer)) > 0; }

 private:
  static std::tuple<int, uint32_t, uint32_t> Key(ChunkKind k, uint32_t n, uint32_t l) { return {int(k), n, l}; }
  std::map<std::tuple<int, uint32_t, uint32_t>, std::vector<uint8_t>> chunks_;
};

StreamDecoder::StreamDecoder() = default;
StreamDecoder::~StreamDecoder() = default;

void StreamDecoder::Feed(const uint8_t* data, size_t size) {
  try {
    reader_.Push(data, size);
    Packet packet;
    std::string problem;
    for (;;) {
      PacketReader::Result r = reader_.Next(&packet, &problem);
      if (r == PacketReader::Result::kNeedMore) break;
      if (r == PacketReader::Result::kDamaged) problems_.push_back("packet rejected: " + problem);
      else Apply(std::move(packet));
    }
  } catch (const std::bad_alloc&) {
    if (fatal_.ok()) fatal_ = Status::Error("out of memory");
  }
}

void StreamDecoder::Finish() {
  if (reader_.Finish(nullptr)) Feed(nullptr, 0);
  reader_ = PacketReader();  // the next stream starts clean
}

std::string StreamDecoder::Describe(const Packet& packet) {
  return "packet (type " + std::to_string(packet.type) + ", node " + std::to_string(packet.node) + ", layer " +
         std::to_string(packet.layer) + ")";
}

// A header packet is refused (reported, then ignored) when its node or
// layer is not 0 or its payload breaks sections 3, 4 and 8 (spec section
// 16, errata E3); otherwise it opens the file's decoder, with its Received
// source in *received.
StatusOr<std::unique_ptr<Decoder>> StreamDecoder::JudgeHeader(const Packet& packet, Received** received) {
  if (packet.node != 0 || packet.layer != 0) return Status::Error("a stream header's node and layer are 0");
  const std::vector<uint8_t>& p = packet.payload;
  auto index = ParseContainerIndex(p.data(), p.size(), 0);
  if (!index.ok()) return index.status();
  const ChunkEntry& h = index->chunks[0];
  if (h.offset + h.length != p.size()) return Status::Error("header packet does not end with the hierarchy chunk");
  std::vector<uint8_t> hierarchy(p.begin() + static_cast<std::ptrdiff_t>(h.offset), p.end());
  auto source = std::make_unique<Received>();
  *received = source.get();
  return Decoder::OpenIndexed(std::move(index.value()), hierarchy, std::move(source));
}

void StreamDecoder::Apply(Packet packet) {
  if (!fatal_.ok()) return;
  const ChunkKind kind = static_cast<ChunkKind>(packet.type);
  if (kind == ChunkKind::kHierarchy) {
    const std::string what = Describe(packet);
    if (decoder_) {
      if (packet.payload == header_payload_ && packet.node == 0 && packet.layer == 0) return;  // a repeat
      // A refused header counts for nothing wherever it comes (errata E13:
      // before or after the accepted one alike, since packets are accepted
      // in any order); only a header that would be accepted names another
      // file.
      Received* unused;
      auto other = JudgeHeader(packet, &unused);
      if (!other.ok()) problems_.push_back(what + " rejected: " + other.status().message());
      else fatal_ = Status::Error("stream header from a different file than the first stream's");
      return;
    }
    Received* r = nullptr;
    auto decoder = JudgeHeader(packet, &r);
    if (!decoder.ok()) {  // refused; a later good header still counts (spec section 16, errata E3)
      problems_.push_back(what + " rejected: " + decoder.status().message());
      return;
    }
    decoder_ = std::move(decoder.value());
    received_ = r;
    header_payload_ = std::move(packet.payload);
    // The packets held until now are judged against the directory like any
    // other; then every leaf is brought up to date once.
    std::vector<Packet> held = std::move(held_);
    held_.clear();
    for (Packet& q : held) Accept(std::move(q));
    std::vector<uint32_t> all(decoder_->leaf_count());
    for (uint32_t leaf = 0; leaf < all.size(); ++leaf) all[leaf] = leaf;
    Refresh(all);
    return;
  }
  if (!decoder_) {
    // Before the header nothing can be judged: hold it (spec section 16:
    // packets arrive in any order).
    held_.push_back(std::move(packet));
    return;
  }
  const uint32_t node = packet.node;
  if (!Accept(std::move(packet))) return;
  // Only the leaves the chunk serves can change.
  const Tree& tree = decoder_->hierarchy().tree;
  std::vector<uint32_t> touched;
  if (kind == ChunkKind::kBase) {
    for (uint32_t l = tree.FirstLeafUnder(node), end = l + tree.LeavesUnder(node); l < end; ++l) touched.push_back(l);
  } else {
    touched.push_back(node - tree.first_leaf_node());  // Accept: a layer chunk is a leaf's
  }
  Refresh(touched);
}

bool StreamDecoder::Accept(Packet packet) {
  const std::string what = Describe(packet);
  const ChunkKind kind = static_cast<ChunkKind>(packet.type);
  const ChunkEntry* entry = decoder_->FindChunk(kind, packet.node, packet.layer);
  if (!entry) {
    problems_.push_back(what + " rejected: the file has no such chunk");
    return false;
  }
  Status ok = VerifyChunk(*entry, packet.payload.data(), packet.payload.size());
  if (!ok.ok()) {
    // Rejected, so not held: a later good copy of the chunk is accepted.
    problems_.push_back(what + " rejected: " + ok.message() + " against the file's directory");
    return false;
  }
  return received_->Add(kind, packet.node, packet.layer, std::move(packet.payload));  // a repeat changes nothing
}

uint32_t StreamDecoder::WantedLayers(uint32_t leaf) const {
  const Hierarchy& h = decoder_->hierarchy();
  const uint32_t node = h.tree.LeafNode(leaf);
  uint32_t layers = 0;
  while (layers < h.layer_count(leaf) && decoder_->ChunkUsable(ChunkKind::kLayer, node, layers + 1)) ++layers;
  return layers;
}

// Brings `leaves` to what has been received: present once a base is
// available, with the layers received contiguously from 1. A leaf whose
// chunk fails is left out by the decoder and that chunk is rejected; the
// leaf is then tried once more without it (it may keep fewer layers, or
// take its base from another chunk).
void StreamDecoder::Refresh(const std::vector<uint32_t>& leaves) {
  std::vector<uint32_t> todo = leaves;
  for (int attempt = 0; attempt < 2 && !todo.empty(); ++attempt) {
    std::vector<std::pair<uint32_t, int>> changes;
    for (uint32_t leaf : todo) {
      const int want = decoder_->BaseAvailable(leaf) ? static_cast<int>(WantedLayers(leaf)) : Decoder::kAbsent;
      if (want != decoder_->selected(leaf)) changes.push_back({leaf, want});
    }
    if (changes.empty()) return;
    Status st = decoder_->SelectLeaves(changes);
    problems_.insert(problems_.end(), decoder_->warnings().begin(), decoder_->warnings().end());
    leaf_problem_lines_ += decoder_->warnings().size();
    if (st.ok()) return;
    problems_.push_back(st.message());
    ++leaf_problem_lines_;
    todo.clear();
    for (const auto& [leaf, want] : changes)
      if (decoder_->selected(leaf) != want) todo.push_back(leaf);
    // A leaf whose received chunks did not decode, counted once.
    failed_.resize(decoder_->leaf_count(), false);
    for (uint32_t leaf : todo)
      if (!failed_[leaf]) failed_[leaf] = true, ++leaves_failed_;
  }
}

DecodedMesh StreamDecoder::Mesh() const { return decoder_ ? decoder_->Mesh() : DecodedMesh(); }

}  // namespace vdpm
