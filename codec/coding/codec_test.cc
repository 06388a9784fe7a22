// End-to-end: encode, decode at full resolution, compare with the repaired
// input on the grid.
#include <gtest/gtest.h>

#include "codec/decoding/decoder.h"
#include "codec/coding/encoder.h"
#include "codec/coding/grid.h"
#include "codec/io/mesh_repair.h"
#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

// The repaired input's triangles with positions snapped to the file's grid,
// as float: what a full-resolution decode must return exactly.
std::vector<test::PositionTriangle> ExpectedFull(const Mesh& input, const Grid& grid) {
  RepairReport report;
  auto repaired = RepairMesh(input, &report);
  EXPECT_TRUE(repaired.ok());
  std::vector<float> positions;
  for (const Vec3& p : repaired->positions)
    for (double c : grid.Dequantize(grid.Quantize(p))) positions.push_back(static_cast<float>(c));
  std::vector<uint32_t> indices;
  for (const Triangle& t : repaired->triangles) indices.insert(indices.end(), t.begin(), t.end());
  return test::CanonicalTriangles(positions, indices);
}

std::unique_ptr<Decoder> OpenOrDie(const std::vector<uint8_t>& bytes) {
  auto d = Decoder::Open(std::make_unique<MemorySource>(bytes.data(), bytes.size()));
  EXPECT_TRUE(d.ok()) << d.status().message();
  return d.ok() ? std::move(d.value()) : nullptr;
}

std::vector<int> Full(const Decoder& d) {
  std::vector<int> s(d.leaf_count());
  for (uint32_t i = 0; i < d.leaf_count(); ++i) s[i] = d.layer_count(i);
  return s;
}

void ExpectRoundTrip(const Mesh& mesh, uint32_t k, uint32_t levels, int qbits = 12) {
  std::vector<uint8_t> bytes = test::EncodeOrDie(mesh, k, levels, qbits);
  auto d = OpenOrDie(bytes);
  ASSERT_TRUE(d);
  Status selected = d->Select(Full(*d));
  ASSERT_TRUE(selected.ok()) << selected.message();
  DecodedMesh out = d->Mesh();
  EXPECT_EQ(test::CanonicalTriangles(out), ExpectedFull(mesh, d->hierarchy().grid));
  EXPECT_EQ(out.vertex_count(), d->hierarchy().vertex_count);
  // Positions within half a grid step of the input.
  RepairReport report;
  auto repaired = RepairMesh(mesh, &report);
  const double half = d->hierarchy().grid.step / 2 * (1 + 1e-6);
  Vec3 lo = repaired->positions[0], hi = lo;
  for (const Vec3& p : repaired->positions)
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  for (size_t v = 0; v < out.vertex_count(); ++v)
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(out.positions[3 * v + c], lo[c] - half - 1e-5);
      EXPECT_LE(out.positions[3 * v + c], hi[c] + half + 1e-5);
    }
}

TEST(Codec, RoundTripsSphereAtFullResolution) { ExpectRoundTrip(test::UvSphere(38, 21), 3, 3); }
TEST(Codec, RoundTripsCow) { ExpectRoundTrip(test::Cow(), 2, 5); }
TEST(Codec, RoundTripsOpenGrid) { ExpectRoundTrip(test::Grid(20), 2, 3); }
TEST(Codec, RoundTripsTwoComponents) { ExpectRoundTrip(test::TwoSpheres(), 2, 2); }
TEST(Codec, RoundTripsSingleLeaf) { ExpectRoundTrip(test::UvSphere(16, 9), 2, 0); }
TEST(Codec, RoundTripsChainOfSingleChildren) { ExpectRoundTrip(test::UvSphere(16, 9), 1, 3); }
TEST(Codec, RoundTripsWideTree) { ExpectRoundTrip(test::UvSphere(20, 12), 9, 1); }
TEST(Codec, RoundTripsCoarseGrid) { ExpectRoundTrip(test::Cow(), 2, 3, 6); }

TEST(Codec, TinyMeshGivesEmptyLeavesNotACrash) {
  Mesh tetra;
  tetra.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tetra.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  EncodeOptions options;
  options.k = 2;
  options.levels = 3;  // 8 leaves, 4 faces
  EncodeReport report;
  auto bytes = EncodeMesh(tetra, options, &report);
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  EXPECT_EQ(report.empty_leaves, 4u);
  ExpectRoundTrip(tetra, 2, 3);
}

TEST(Codec, EncodingIsDeterministic) {
  Mesh cow = test::Cow();
  EXPECT_EQ(test::EncodeOrDie(cow, 2, 3), test::EncodeOrDie(cow, 2, 3));
}

TEST(Codec, OutputDoesNotDependOnThreadCount) {
  Mesh cow = test::Cow();
  std::vector<std::vector<uint8_t>> outputs;
  for (unsigned threads : {1u, 2u, 5u}) {
    EncodeOptions options;
    options.levels = 4;
    options.threads = threads;
    EncodeReport report;
    auto bytes = EncodeMesh(cow, options, &report);
    ASSERT_TRUE(bytes.ok()) << bytes.status().message();
    outputs.push_back(bytes.value());
  }
  EXPECT_EQ(outputs[0], outputs[1]);
  EXPECT_EQ(outputs[0], outputs[2]);
}

TEST(Codec, GroupRoundsGrowsGeometrically) {
  // 10 base vertices, rounds of 10, 20, ..., 70 splits (full = 290).
  std::vector<size_t> rounds = {10, 20, 30, 40, 50, 60, 70};
  std::vector<size_t> ends = GroupRounds(10, rounds, 3);
  ASSERT_EQ(ends.size(), 3u);
  EXPECT_EQ(ends.back(), rounds.size());
  // targets 10 * 29^(1/3) = 30.7, 94.4: layer 1 ends after 2 rounds (40), layer 2 after 4 (110)
  EXPECT_EQ(ends[0], 2u);
  EXPECT_EQ(ends[1], 4u);
  EXPECT_EQ(GroupRounds(10, rounds, 20).size(), rounds.size());  // never more layers than rounds
  EXPECT_TRUE(GroupRounds(10, {}, 8).empty());
}

TEST(Codec, LeavesHaveSeveralLayersAndSmallBases) {
  std::vector<uint8_t> bytes = test::EncodeOrDie(test::Cow(), 2, 3);
  auto d = OpenOrDie(bytes);
  ASSERT_TRUE(d);
  for (uint32_t leaf = 0; leaf < d->leaf_count(); ++leaf) {
    const auto& layers = d->hierarchy().leaf_layers[leaf];
    EXPECT_GE(d->layer_count(leaf), 3u) << "leaf " << leaf;
    EXPECT_LT(layers[0].vertex_count * 2, layers.back().vertex_count) << "leaf " << leaf;
    for (size_t l = 1; l < layers.size(); ++l) EXPECT_LE(layers[l].error_q, layers[l - 1].error_q);
    EXPECT_EQ(layers.back().error_q, 0u);
    EXPECT_GT(layers[0].error_q, 0u);
  }
}

TEST(Codec, NodeSpheresHoldTheirVerticesAndConesTheirNormals) {
  std::vector<uint8_t> bytes = test::EncodeOrDie(test::Cow(), 2, 3);
  auto d = OpenOrDie(bytes);
  ASSERT_TRUE(d);
  ASSERT_TRUE(d->Select(Full(*d)).ok());
  DecodedMesh m = d->Mesh();
  const Hierarchy& h = d->hierarchy();
  double worst_cone = 1;  // smallest margin dot(n, axis) - cos over all faces
  for (size_t f = 0; f < m.face_count(); ++f) {
    const NodeInfo& node = h.nodes[h.tree.LeafNode(m.face_leaf[f])];
    const Vec3 c = SphereCenter(h.grid, node), axis = ConeAxis(node);
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) {
      const float* q = &m.positions[3 * m.indices[3 * f + k]];
      p[k] = {q[0], q[1], q[2]};
      const double dist = std::sqrt((p[k][0] - c[0]) * (p[k][0] - c[0]) + (p[k][1] - c[1]) * (p[k][1] - c[1]) +
                                    (p[k][2] - c[2]) * (p[k][2] - c[2]));
      EXPECT_LE(dist, SphereRadius(h.grid, node)) << "face " << f;
    }
    const Vec3 u{p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const Vec3 w{p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const Vec3 n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len == 0) continue;
    worst_cone = std::min(worst_cone, (n[0] * axis[0] + n[1] * axis[1] + n[2] * axis[2]) / len - ConeCos(node));
  }
  // The encoder bounds the normals of the mesh on the grid, as decoded.
  EXPECT_GE(worst_cone, -1e-6);
}

}  // namespace
}  // namespace vdpm
