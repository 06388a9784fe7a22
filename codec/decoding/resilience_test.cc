// Damaged and truncated input: the reason the thesis partitions at all.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "bitstream/packet.h"
#include "codec/decoding/canonical.h"
#include "codec/decoding/decoder.h"
#include "codec/io/mesh_io.h"
#include "codec/view/server.h"
#include "codec/decoding/stream_decoder.h"
#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

std::vector<int> Full(const Decoder& d) {
  std::vector<int> s(d.leaf_count());
  for (uint32_t i = 0; i < d.leaf_count(); ++i) s[i] = d.layer_count(i);
  return s;
}

// Faces of one leaf in a decoded mesh, canonical.
std::vector<test::PositionTriangle> LeafFaces(const DecodedMesh& m, uint32_t leaf) {
  std::vector<float> pos = m.positions;
  std::vector<uint32_t> idx;
  for (size_t f = 0; f < m.face_count(); ++f)
    if (m.face_leaf[f] == leaf) idx.insert(idx.end(), m.indices.begin() + 3 * f, m.indices.begin() + 3 * f + 3);
  return test::CanonicalTriangles(pos, idx);
}

TEST(Resilience, DamageInOneChunkCostsOnlyItsLeaf) {
  const std::vector<uint8_t> file = test::EncodeOrDie(test::UvSphere(24, 14), 2, 2);
  auto clean = Decoder::Open(std::make_unique<MemorySource>(file.data(), file.size())).value();
  ASSERT_TRUE(clean->Select(Full(*clean)).ok());
  const DecodedMesh reference = clean->Mesh();
  const Tree tree = clean->hierarchy().tree;
  for (const ChunkEntry& e : clean->index().chunks) {
    if (e.kind == ChunkKind::kHierarchy || e.length == 0) continue;
    std::vector<uint8_t> damaged = file;
    damaged[e.offset + e.length / 3] ^= 0x80;
    auto d = Decoder::Open(std::make_unique<MemorySource>(damaged.data(), damaged.size())).value();
    Status st = d->Select(Full(*d));
    const DecodedMesh out = d->Mesh();
    // A damaged merged base is replaced by its children's bases, and a full
    // selection never reads a leaf's own base: nothing is lost, but the
    // root's damaged base (the one a full selection reads) is a warning. A
    // damaged layer costs its leaf only, an error.
    const bool layer = e.kind == ChunkKind::kLayer;
    const bool read = layer || (e.kind == ChunkKind::kBase && e.node == 0);
    EXPECT_EQ(st.ok(), !layer) << ChunkKindName(e.kind) << " node " << e.node;
    EXPECT_EQ(d->warnings().empty(), !(read && !layer)) << ChunkKindName(e.kind) << " node " << e.node;
    if (e.kind == ChunkKind::kBase && tree.IsLeafNode(e.node)) {
      // That leaf alone reads its own base chunk first; an ancestor's merged
      // base stands in for it (spec section 13, Damaged chunks), unless
      // fallback is off.
      const uint32_t leaf = e.node - tree.first_leaf_node();
      auto alone = Decoder::Open(std::make_unique<MemorySource>(damaged.data(), damaged.size())).value();
      EXPECT_TRUE(alone->SetLeaf(leaf, 0).ok()) << "leaf " << leaf;
      auto base_only = Decoder::Open(std::make_unique<MemorySource>(file.data(), file.size())).value();
      ASSERT_TRUE(base_only->SetLeaf(leaf, 0).ok());
      EXPECT_EQ(LeafFaces(alone->Mesh(), leaf), LeafFaces(base_only->Mesh(), leaf)) << "leaf " << leaf;
      auto strict = Decoder::Open(std::make_unique<MemorySource>(damaged.data(), damaged.size())).value();
      strict->set_fallback(false);
      Status one = strict->SetLeaf(leaf, 0);
      EXPECT_NE(one.message().find("checksum mismatch"), std::string::npos) << one.message();
    }
    for (uint32_t leaf = 0; leaf < tree.leaf_count(); ++leaf) {
      const bool hit = layer && tree.LeafNode(leaf) == e.node;
      if (hit) {
        EXPECT_EQ(d->selected(leaf), Decoder::kAbsent);
        EXPECT_NE(st.message().find("leaf " + std::to_string(leaf) + ":"), std::string::npos) << st.message();
      } else {
        EXPECT_EQ(LeafFaces(out, leaf), LeafFaces(reference, leaf)) << "leaf " << leaf << " after damage to node " << e.node;
      }
    }
  }
}

TEST(Resilience, EveryPrefixOfAFileIsRejectedCleanly) {
  const std::vector<uint8_t> file = test::EncodeOrDie(test::UvSphere(12, 8), 2, 1);
  for (size_t n = 0; n < file.size(); ++n) {
    auto d = Decoder::Open(std::make_unique<MemorySource>(file.data(), n));
    EXPECT_FALSE(d.ok()) << n;
  }
}

// The stream of the static view (0, 0, 1) from `file`, for an empty receiver.
std::vector<uint8_t> StaticStream(const std::vector<uint8_t>& file) {
  auto server = Server::Open(file).value();
  View v;
  v.direction = Vec3{0, 0, 1};
  auto t = server->Transmit(v, ViewingMode::kStatic, DecisionSource::kVertexNormals,
                            ReceiverState::Empty(server->hierarchy()));
  EXPECT_TRUE(t.ok());
  return t.ok() ? t->stream : std::vector<uint8_t>();
}

// The packets a stream's bytes hold, in order.
std::vector<Packet> PacketsOf(const std::vector<uint8_t>& stream) {
  PacketReader r;
  r.Push(stream.data(), stream.size());
  std::vector<Packet> packets;
  Packet p;
  std::string problem;
  while (r.Next(&p, &problem) == PacketReader::Result::kPacket) packets.push_back(p);
  return packets;
}

TEST(Resilience, EveryPrefixOfAStreamDecodesItsCompletePackets) {
  const std::vector<uint8_t> file = test::EncodeOrDie(test::UvSphere(12, 8), 2, 1);
  auto server = Server::Open(file).value();
  View v;
  v.direction = Vec3{0, 0, 1};
  auto t = server->Transmit(v, ViewingMode::kStatic, DecisionSource::kVertexNormals,
                            ReceiverState::Empty(server->hierarchy()));
  ASSERT_TRUE(t.ok());
  const std::vector<uint8_t>& stream = t->stream;
  // Where each packet ends.
  std::vector<size_t> ends;
  {
    PacketReader r;
    r.Push(stream.data(), stream.size());
    Packet p;
    std::string problem;
    while (r.Next(&p, &problem) == PacketReader::Result::kPacket) ends.push_back(r.bytes_consumed());
  }
  for (size_t n = 0; n <= stream.size(); ++n) {
    StreamDecoder dec;
    dec.Feed(stream.data(), n);
    dec.Finish();
    ASSERT_TRUE(dec.status().ok());
    const size_t complete = std::upper_bound(ends.begin(), ends.end(), n) - ends.begin();
    const bool cut = n > 0 && complete < ends.size() && (complete == 0 ? n > 0 : n > ends[complete - 1]);
    EXPECT_EQ(dec.problems().size(), cut ? 1u : 0u) << n;
    EXPECT_EQ(dec.has_header(), complete >= 1) << n;
    if (complete == ends.size()) {
      // The whole stream: every leaf at the layers sent.
      for (uint32_t leaf = 0; leaf < server->hierarchy().tree.leaf_count(); ++leaf)
        EXPECT_EQ(dec.decoder().selected(leaf), static_cast<int>(t->decisions[leaf].layers));
    }
  }
}

// A refused stream header counts for nothing wherever it comes, before or
// after the accepted one (packets are accepted in any order; spec section
// 16, errata E13); only a header that would be accepted and differs names
// another file.
TEST(Resilience, RefusedHeadersAreIgnoredInAnyOrderAnotherFilesHeaderIsFatal) {
  const std::vector<Packet> packets = PacketsOf(StaticStream(test::EncodeOrDie(test::UvSphere(12, 8), 2, 1)));
  ASSERT_FALSE(packets.empty());
  ASSERT_EQ(packets.front().type, 1);
  const auto decode = [](const std::vector<Packet>& ps, StreamDecoder* dec) {
    std::vector<uint8_t> bytes;
    for (const Packet& p : ps) WritePacket(p, &bytes);
    dec->Feed(bytes.data(), bytes.size());
    dec->Finish();
  };
  StreamDecoder clean;
  decode(packets, &clean);
  ASSERT_TRUE(clean.status().ok());
  const std::string want = CanonicalHash(clean.Mesh());
  // The header with its hierarchy chunk damaged (the packet's own checksum fresh).
  Packet bad = packets.front();
  bad.payload[bad.payload.size() - 3] ^= 0x10;
  for (size_t at : {size_t(0), size_t(1), packets.size()}) {
    std::vector<Packet> ps = packets;
    ps.insert(ps.begin() + static_cast<std::ptrdiff_t>(at), bad);
    StreamDecoder dec;
    decode(ps, &dec);
    EXPECT_TRUE(dec.status().ok()) << at << ": " << dec.status().message();
    EXPECT_EQ(dec.packets_rejected(), 1u) << at;
    EXPECT_EQ(CanonicalHash(dec.Mesh()), want) << at;
  }
  // A valid header of another file after the accepted one: the set is rejected.
  const std::vector<Packet> other = PacketsOf(StaticStream(test::EncodeOrDie(test::UvSphere(10, 7), 2, 1)));
  ASSERT_FALSE(other.empty());
  ASSERT_EQ(other.front().type, 1);
  std::vector<Packet> ps = packets;
  ps.insert(ps.begin() + 1, other.front());
  StreamDecoder dec;
  decode(ps, &dec);
  EXPECT_FALSE(dec.status().ok());
}

// Every prefix of every valid conformance vector: files are rejected cleanly,
// streams decode without a fatal error (the complete packets apply).
TEST(Resilience, TruncationSweepOverTheConformanceVectors) {
  const std::string dir = std::string(VDPM_SOURCE_DIR) + "/conformance/vectors/v1/valid/";
  std::ifstream list(dir + "expected.txt");
  ASSERT_TRUE(list) << "no conformance vectors";
  std::set<std::string> files;
  std::string line;
  while (std::getline(list, line)) {
    std::string name = line.substr(0, line.find(' '));
    for (size_t plus; (plus = name.find('+')) != std::string::npos; name = name.substr(plus + 1)) files.insert(name.substr(0, plus));
    files.insert(name);
  }
  ASSERT_GE(files.size(), 10u);
  size_t prefixes = 0;
  for (const std::string& name : files) {
    auto bytes = ReadFileBytes(dir + name);
    ASSERT_TRUE(bytes.ok()) << name;
    const std::vector<uint8_t>& b = bytes.value();
    const bool stream = name.size() > 5 && name.substr(name.size() - 5) == ".vdps";
    const size_t step = stream ? std::max<size_t>(1, b.size() / 400) : 1;
    for (size_t n = 0; n < b.size(); n += step, ++prefixes) {
      if (stream) {
        StreamDecoder dec;
        dec.Feed(b.data(), n);
        dec.Finish();
        EXPECT_TRUE(dec.status().ok()) << name << " prefix " << n;
      } else {
        EXPECT_FALSE(Decoder::Open(std::make_unique<MemorySource>(b.data(), n)).ok()) << name << " prefix " << n;
      }
    }
  }
  EXPECT_GT(prefixes, 100000u);
}

}  // namespace
}  // namespace vdpm
