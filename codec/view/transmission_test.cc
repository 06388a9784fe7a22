#include "codec/view/transmission.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "codec/decoding/decoder.h"
#include "bitstream/packet.h"
#include "codec/view/server.h"
#include "codec/decoding/stream_decoder.h"
#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

// The thesis's Fig. 3.9 hierarchy: K=2, L=3, every leaf 5 layers.
Hierarchy ThesisFig39() {
  Hierarchy h;
  h.tree = Tree{2, 3};
  h.nodes.resize(h.tree.node_count());
  for (NodeInfo& n : h.nodes) n.base_face_count = 1;
  h.leaf_layers.assign(8, std::vector<LayerInfo>(6, LayerInfo{3, 1, 0}));
  return h;
}

std::vector<LeafDecision> Decisions(const std::vector<int>& visible_r) {
  std::vector<LeafDecision> d;
  for (int r : visible_r) d.push_back({r >= 0 ? 0.5 + r / 10.0 : -0.5, r >= 0, static_cast<uint32_t>(std::max(r, 0))});
  return d;
}

TEST(Transmission, StaticMergeMatchesThesisFigure39) {
  Hierarchy h = ThesisFig39();
  // Leaves 1, 4, 5, 6, 7 visible; 0, 2, 3 invisible.
  auto d = Decisions({-1, 3, -1, -1, 2, 4, 1, 5});
  TransmissionPlan p = PlanTransmission(h, d, ReceiverState::Empty(h));
  EXPECT_TRUE(p.send_header);
  // Visible first: leaf 1 (node 8) and node 2 (leaves 4-7); then leaf 0
  // (node 7) and node 4 (leaves 2-3), as the thesis transmits "0 and 1 at
  // level 3, 1 at level 2 and 1 at level 1".
  EXPECT_EQ(p.base_nodes, (std::vector<uint32_t>{8, 2, 7, 4}));
  EXPECT_EQ(p.merged_visible, (std::vector<uint32_t>{2}));
  EXPECT_EQ(p.merged_invisible, (std::vector<uint32_t>{4}));
  // Layers: visible leaves only, each up to its R, layer 1 of all before layer 2.
  std::vector<uint32_t> sent(8, 0);
  uint32_t last_layer = 0;
  for (const auto& [leaf, layer] : p.layers) {
    EXPECT_EQ(layer, sent[leaf] + 1);
    EXPECT_GE(layer, last_layer);
    last_layer = layer;
    sent[leaf] = layer;
  }
  EXPECT_EQ(sent, (std::vector<uint32_t>{0, 3, 0, 0, 2, 4, 1, 5}));
}

// The thesis's count (Table 4.4) takes each transmitted piece's vertices:
// a merged base once, two sibling bases each with their own.
TEST(Transmission, PiecesCountEachTransmittedBaseAndTheSplitsAskedFor) {
  Hierarchy h = ThesisFig39();
  for (NodeInfo& n : h.nodes) n.base_vertex_count = 10;
  h.nodes[0].base_vertex_count = 50;  // fewer than 8 leaves x 10: shared boundaries counted once
  std::vector<LeafDecision> d = Decisions({1, 1, 1, 1, 1, 1, 1, -1});
  for (LeafDecision& x : d) x.splits = x.visible ? 7 : 0;
  d[7] = {-0.5, false, 0, 0};
  // Leaves 0-6 visible, 7 not: no single node covers them all.
  TransmissionPlan split_up = PlanTransmission(h, d, ReceiverState::Empty(h));
  PieceCounts a = CountTransmittedPieces(h, split_up, d);
  uint64_t base_vertices = 0, base_faces = 0;
  for (uint32_t n : split_up.base_nodes) base_vertices += h.nodes[n].base_vertex_count, base_faces += h.nodes[n].base_face_count;
  EXPECT_EQ(a.vertices, base_vertices + 7 * 7);
  EXPECT_EQ(a.faces, base_faces + 2 * 7 * 7);
  // All visible: one root base; what the receiver already holds is not counted.
  d[7] = d[6];
  TransmissionPlan root = PlanTransmission(h, d, ReceiverState::Empty(h));
  ASSERT_EQ(root.base_nodes, (std::vector<uint32_t>{0}));
  PieceCounts b = CountTransmittedPieces(h, root, d, std::vector<uint32_t>(8, 5));
  EXPECT_EQ(b.vertices, 50u + 8 * 2);
}

TEST(Transmission, AllVisibleMergesIntoTheRoot) {
  Hierarchy h = ThesisFig39();
  TransmissionPlan p = PlanTransmission(h, Decisions({1, 1, 1, 1, 1, 1, 1, 1}), ReceiverState::Empty(h));
  EXPECT_EQ(p.base_nodes, (std::vector<uint32_t>{0}));
}

TEST(Transmission, SplitSendsOnlyWhatTheNewViewAdds) {
  Hierarchy h = ThesisFig39();
  ReceiverState r = ReceiverState::Empty(h);
  TransmissionPlan first = PlanTransmission(h, Decisions({-1, 3, -1, -1, 2, 4, 1, 5}), r);
  r.Receive(h, ChunkKind::kHierarchy, 0, 0);
  for (uint32_t n : first.base_nodes) r.Receive(h, ChunkKind::kBase, n, 0);
  for (const auto& [leaf, layer] : first.layers) r.Receive(h, ChunkKind::kLayer, h.tree.LeafNode(leaf), layer);
  // New view: leaf 0 now wants 2, leaf 1 fewer than it has, leaf 5 one more.
  TransmissionPlan second = PlanTransmission(h, Decisions({2, 1, -1, -1, 2, 5, 1, 5}), r);
  EXPECT_FALSE(second.send_header);
  EXPECT_TRUE(second.base_nodes.empty());
  EXPECT_EQ(second.layers, (std::vector<std::pair<uint32_t, uint32_t>>{{0, 1}, {0, 2}, {5, 5}}));
  // Split nodes: merged nodes held whose leaves got more: node 2 (leaves 4-7).
  EXPECT_EQ(second.split_nodes, (std::vector<uint32_t>{2}));
}

class StreamTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { file_ = new std::vector<uint8_t>(test::EncodeOrDie(test::Cow(), 2, 4)); }
  static void TearDownTestSuite() { delete file_; }
  static std::vector<uint8_t>* file_;
};
std::vector<uint8_t>* StreamTest::file_ = nullptr;

View Direction(double x, double y, double z) {
  View v;
  v.direction = Vec3{x, y, z};
  return v;
}

TEST_F(StreamTest, StaticThenDynamicEqualsFileDecodeAndSendsNothingTwice) {
  auto server = Server::Open(*file_).value();
  const Hierarchy& h = server->hierarchy();
  auto s1 = server->Transmit(Direction(0, 0, 1), ViewingMode::kStatic, DecisionSource::kVertexNormals,
                             ReceiverState::Empty(h));
  ASSERT_TRUE(s1.ok()) << s1.status().message();
  auto state = server->StateAfter({s1->stream});
  ASSERT_TRUE(state.ok());
  auto s2 = server->Transmit(Direction(1, 0, -1), ViewingMode::kDynamic, DecisionSource::kVertexNormals, state.value());
  ASSERT_TRUE(s2.ok());
  auto fresh = server->Transmit(Direction(1, 0, -1), ViewingMode::kDynamic, DecisionSource::kVertexNormals,
                                ReceiverState::Empty(h));
  ASSERT_TRUE(fresh.ok());

  StreamDecoder dec;
  dec.Feed(s1->stream.data(), s1->stream.size());
  dec.Finish();
  // Feed the second stream in small pieces: packets apply as they complete.
  for (size_t i = 0; i < s2->stream.size(); i += 97) dec.Feed(s2->stream.data() + i, std::min<size_t>(97, s2->stream.size() - i));
  dec.Finish();
  ASSERT_TRUE(dec.status().ok());
  EXPECT_TRUE(dec.problems().empty());

  std::vector<int> sel(h.tree.leaf_count());
  for (uint32_t leaf = 0; leaf < sel.size(); ++leaf) {
    EXPECT_GE(dec.decoder().selected(leaf), static_cast<int>(fresh->decisions[leaf].layers)) << leaf;
    sel[leaf] = dec.decoder().selected(leaf);
  }
  auto direct = Decoder::Open(std::make_unique<MemorySource>(file_->data(), file_->size())).value();
  ASSERT_TRUE(direct->Select(sel).ok());
  EXPECT_EQ(test::CanonicalTriangles(dec.Mesh()), test::CanonicalTriangles(direct->Mesh()));

  // No chunk in both streams.
  std::set<std::tuple<int, uint32_t, uint32_t>> seen;
  for (const auto* stream : {&s1->stream, &s2->stream}) {
    PacketReader reader;
    reader.Push(stream->data(), stream->size());
    Packet p;
    std::string problem;
    while (reader.Next(&p, &problem) == PacketReader::Result::kPacket)
      EXPECT_TRUE(seen.insert({p.type, p.node, p.layer}).second) << int(p.type) << " " << p.node << " " << p.layer;
  }
}

TEST_F(StreamTest, DamagedPacketIsRejectedAndLaterPacketsStillApply) {
  auto server = Server::Open(*file_).value();
  const Hierarchy& h = server->hierarchy();
  auto s1 = server->Transmit(Direction(0, 0, 1), ViewingMode::kStatic, DecisionSource::kVertexNormals,
                             ReceiverState::Empty(h));
  ASSERT_TRUE(s1.ok());
  // Damage the first layer packet (after the header and base packets).
  std::vector<uint8_t> bytes = s1->stream;
  PacketReader reader;
  reader.Push(bytes.data(), bytes.size());
  Packet p;
  std::string problem;
  uint32_t damaged_leaf = UINT32_MAX;
  while (reader.Next(&p, &problem) == PacketReader::Result::kPacket)
    if (p.type == 3) {
      damaged_leaf = p.node - h.tree.first_leaf_node();
      // the packet ended at bytes_consumed(); its payload sits before the CRC
      bytes[reader.bytes_consumed() - 6] ^= 0x33;
      break;
    }
  ASSERT_NE(damaged_leaf, UINT32_MAX);
  StreamDecoder dec;
  dec.Feed(bytes.data(), bytes.size());
  dec.Finish();
  ASSERT_EQ(dec.problems().size(), 1u);
  EXPECT_NE(dec.problems()[0].find("checksum mismatch"), std::string::npos) << dec.problems()[0];
  // The damaged leaf keeps its base (layer 1 lost, so no layers); others get all theirs.
  EXPECT_EQ(dec.decoder().selected(damaged_leaf), 0);
  for (uint32_t leaf = 0; leaf < h.tree.leaf_count(); ++leaf)
    if (leaf != damaged_leaf) {
      EXPECT_EQ(dec.decoder().selected(leaf), static_cast<int>(s1->decisions[leaf].layers)) << leaf;
    }

  // Truncation: every prefix decodes the packets that are complete, never crashes.
  for (size_t n = 0; n < s1->stream.size(); n += 211) {
    StreamDecoder t;
    t.Feed(s1->stream.data(), n);
    t.Finish();
    EXPECT_TRUE(t.status().ok());
  }
}

TEST_F(StreamTest, DecisionsFollowTheView) {
  auto server = Server::Open(*file_).value();
  const Hierarchy& h = server->hierarchy();
  auto front = server->Transmit(Direction(0, 0, 1), ViewingMode::kStatic, DecisionSource::kVertexNormals,
                                ReceiverState::Empty(h));
  auto back = server->Transmit(Direction(0, 0, -1), ViewingMode::kStatic, DecisionSource::kVertexNormals,
                               ReceiverState::Empty(h));
  auto dynamic = server->Transmit(Direction(0, 0, 1), ViewingMode::kDynamic, DecisionSource::kVertexNormals,
                                  ReceiverState::Empty(h));
  auto cones = server->Transmit(Direction(0, 0, 1), ViewingMode::kStatic, DecisionSource::kHierarchy,
                                ReceiverState::Empty(h));
  ASSERT_TRUE(front.ok() && back.ok() && dynamic.ok() && cones.ok());
  size_t agree = 0, visible = 0;
  for (uint32_t leaf = 0; leaf < h.tree.leaf_count(); ++leaf) {
    const LeafDecision &f = front->decisions[leaf], &b = back->decisions[leaf];
    // Opposite views: the mean angles are supplementary.
    EXPECT_NEAR(f.cos_theta, -b.cos_theta, 1e-9);
    EXPECT_GE(dynamic->decisions[leaf].layers, f.layers);
    EXPECT_LE(f.layers, h.layer_count(leaf));
    if (!f.visible) {
      EXPECT_EQ(f.layers, 0u);
    }
    agree += cones->decisions[leaf].visible == f.visible || cones->decisions[leaf].visible;
    visible += f.visible;
  }
  EXPECT_GT(visible, 0u);
  EXPECT_LT(visible, h.tree.leaf_count());
  // The hierarchy-only rule is conservative: it never hides a leaf the vertex rule shows.
  EXPECT_EQ(agree, h.tree.leaf_count());
}

// --thesis's two readings (codec/view/view.h): theta_A over the visible vertices
// only makes every leaf with a visible vertex visible and never lowers its
// cosine; R in splits asks for round(splits * cos) and sends the fewest
// layers holding them.
TEST_F(StreamTest, ThesisReadingsOfTheResolutionRule) {
  auto server = Server::Open(*file_);
  ASSERT_TRUE(server.ok());
  const Hierarchy& h = server.value()->hierarchy();
  View all, visible, splits;
  all.direction = visible.direction = splits.direction = Vec3{0, 0, 1};
  visible.theta_over_visible = true;
  splits.resolution_in_splits = true;
  auto decide = [&](const View& v) {
    return server.value()->Transmit(v, ViewingMode::kStatic, DecisionSource::kVertexNormals, ReceiverState::Empty(h)).value().decisions;
  };
  const auto a = decide(all), b = decide(visible), c = decide(splits);
  uint32_t more_visible = 0;
  for (uint32_t leaf = 0; leaf < h.tree.leaf_count(); ++leaf) {
    EXPECT_GE(b[leaf].cos_theta, a[leaf].cos_theta - 1e-12) << leaf;
    if (a[leaf].visible) {
      EXPECT_TRUE(b[leaf].visible) << leaf;
    }
    more_visible += b[leaf].visible && !a[leaf].visible;
    // Default: the splits of the chosen layers.
    EXPECT_EQ(a[leaf].splits, SplitsInLayers(h, leaf, a[leaf].layers));
    // In splits: same cosine, R counted in splits, the fewest layers that hold them.
    EXPECT_EQ(c[leaf].cos_theta, a[leaf].cos_theta);
    const uint32_t total = SplitsInLayers(h, leaf, h.layer_count(leaf));
    const uint32_t want = c[leaf].visible ? static_cast<uint32_t>(std::lround(total * c[leaf].cos_theta)) : 0;
    EXPECT_EQ(c[leaf].splits, std::min(want, total)) << leaf;
    EXPECT_GE(SplitsInLayers(h, leaf, c[leaf].layers), c[leaf].splits) << leaf;
    if (c[leaf].layers > 0) {
      EXPECT_LT(SplitsInLayers(h, leaf, c[leaf].layers - 1), c[leaf].splits) << leaf;
    }
  }
  EXPECT_GT(more_visible, 0u);  // the cow seen from +z has leaves with some visible vertices and a negative mean
}

// Screen space (codec/view/view.h): a leaf stays at its base only when every one
// of its faces is back-facing, so leaves seen edge-on, whose mean cosine can
// be negative, are refined like the rest.
TEST_F(StreamTest, ScreenSpaceRefinesEveryLeafThatMayShowAFace) {
  auto server = Server::Open(*file_).value();
  const Hierarchy& h = server->hierarchy();
  auto decoder = Decoder::Open(std::make_unique<MemorySource>(file_->data(), file_->size())).value();
  std::vector<int> all(decoder->leaf_count());
  for (uint32_t leaf = 0; leaf < all.size(); ++leaf) all[leaf] = decoder->layer_count(leaf);
  ASSERT_TRUE(decoder->Select(all).ok());
  const DecodedMesh m = decoder->Mesh();
  View v;
  v.eye = Vec3{0.2, 0.1, 3};
  v.fov_degrees = 60;
  v.pixel_error = 1;
  auto t = server->Transmit(v, ViewingMode::kStatic, DecisionSource::kVertexNormals, ReceiverState::Empty(h));
  ASSERT_TRUE(t.ok());
  std::vector<bool> shows(h.tree.leaf_count(), false);
  for (size_t f = 0; f < m.face_count(); ++f) {
    Vec3 p[3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) p[k][c] = m.positions[3 * m.indices[3 * f + k] + c];
    const Vec3 a{p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const Vec3 b{p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const Vec3 n{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const Vec3 e{(*v.eye)[0] - p[0][0], (*v.eye)[1] - p[0][1], (*v.eye)[2] - p[0][2]};
    if (n[0] * e[0] + n[1] * e[1] + n[2] * e[2] > 0) shows[m.face_leaf[f]] = true;
  }
  uint32_t edge_on = 0;
  for (uint32_t leaf = 0; leaf < h.tree.leaf_count(); ++leaf) {
    EXPECT_EQ(t->decisions[leaf].visible, shows[leaf]) << leaf;
    edge_on += t->decisions[leaf].visible && t->decisions[leaf].cos_theta <= 0;
  }
  EXPECT_GT(edge_on, 0u);  // the case the rule is for occurs on the cow
}

TEST_F(StreamTest, ScreenSpaceRefinesWhenZoomingIn) {
  auto server = Server::Open(*file_).value();
  const Hierarchy& h = server->hierarchy();
  auto total_layers = [&](double distance) {
    View v;
    v.eye = Vec3{0, 0, distance};
    v.fov_degrees = 45;
    v.viewport_height = 800;
    v.pixel_error = 1;
    auto t = server->Transmit(v, ViewingMode::kStatic, DecisionSource::kHierarchy, ReceiverState::Empty(h));
    uint32_t sum = 0;
    for (const LeafDecision& d : t->decisions) sum += d.layers;
    return sum;
  };
  const uint32_t near = total_layers(2), far = total_layers(50);
  EXPECT_GT(near, far);
}

}  // namespace
}  // namespace vdpm
