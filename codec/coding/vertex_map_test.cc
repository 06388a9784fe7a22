#include "codec/coding/vertex_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "bitstream/container.h"
#include "codec/decoding/decoder.h"
#include "codec/coding/encoder.h"
#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

// The cow with its vertices shuffled (so the input order carries no
// structure the codec could preserve by accident) and one vertex repeated at
// the end, unused: repair welds it into its twin, and no output vertex may
// name it. (The cow itself has a welded and a pinched vertex too.)
Mesh ShuffledCow(std::vector<uint32_t>* original_of_input) {
  const Mesh cow = test::Cow();
  std::vector<uint32_t> order(cow.positions.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(7);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<uint32_t> input_of(order.size());
  Mesh m;
  for (uint32_t i = 0; i < order.size(); ++i) {
    m.positions.push_back(cow.positions[order[i]]);
    input_of[order[i]] = i;
  }
  for (const Triangle& t : cow.triangles) m.triangles.push_back({input_of[t[0]], input_of[t[1]], input_of[t[2]]});
  m.positions.push_back(cow.positions[0]);
  *original_of_input = order;
  return m;
}

std::unique_ptr<Decoder> Open(const std::vector<uint8_t>& file) {
  auto d = Decoder::Open(std::make_unique<MemorySource>(file.data(), file.size()));
  EXPECT_TRUE(d.ok()) << d.status().message();
  return d.ok() ? std::move(d.value()) : nullptr;
}

TEST(VertexMap, NamesTheInputVertexOfEveryDecodedVertexAtAnyResolution) {
  std::vector<uint32_t> unused;
  const Mesh input = ShuffledCow(&unused);
  EncodeOptions options;
  options.vertex_map = true;
  EncodeReport report;
  auto file = EncodeMesh(input, options, &report);
  ASSERT_TRUE(file.ok()) << file.status().message();
  auto d = Open(file.value());
  ASSERT_TRUE(d);
  ASSERT_TRUE(d->hierarchy().vertex_map);
  ASSERT_TRUE(d->LoadVertexMap().ok());
  const double tolerance = d->hierarchy().grid.step * 0.5 + 1e-6;
  for (int layers : {0, 2, 1000}) {
    std::vector<int> selection(d->leaf_count());
    for (uint32_t leaf = 0; leaf < d->leaf_count(); ++leaf)
      selection[leaf] = std::min<int>(layers, static_cast<int>(d->layer_count(leaf)));
    ASSERT_TRUE(d->Select(selection).ok());
    const DecodedMesh mesh = d->Mesh();
    ASSERT_EQ(mesh.input_vertex.size(), mesh.vertex_count());
    std::vector<bool> seen(input.positions.size(), false);
    size_t repeats = 0;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      const uint32_t in = mesh.input_vertex[v];
      ASSERT_LT(in, input.positions.size() - 1) << "the welded duplicate or past the input";
      repeats += seen[in];
      seen[in] = true;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(mesh.positions[3 * v + k], input.positions[in][k], tolerance) << v;
    }
    // Only the copies of split pinched vertices name an input vertex twice.
    EXPECT_LE(repeats, report.repair.split_vertices);
    if (layers == 1000) {
      // At full resolution every input vertex appears but those repair
      // welded into others or dropped.
      EXPECT_EQ(repeats, report.repair.split_vertices);
      EXPECT_EQ(std::count(seen.begin(), seen.end(), true),
                static_cast<long>(input.positions.size() - report.repair.welded_vertices - report.repair.unused_vertices));
    }
  }
}

TEST(VertexMap, IsOptionalAndVersion2Only) {
  const Mesh cow = test::Cow();
  EncodeOptions options;
  EncodeReport report;
  auto plain = EncodeMesh(cow, options, &report);
  ASSERT_TRUE(plain.ok());
  auto d = Open(plain.value());
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->hierarchy().vertex_map);
  Status st = d->LoadVertexMap();
  EXPECT_NE(st.message().find("no vertex map"), std::string::npos) << st.message();
  options.vertex_map = true;
  options.format_version = 1;
  EXPECT_FALSE(EncodeMesh(cow, options, &report).ok());
  // The map is the last chunk and changes nothing else: the mesh decodes alike.
  options.format_version = 2;
  auto mapped = EncodeMesh(cow, options, &report);
  ASSERT_TRUE(mapped.ok());
  auto dm = Open(mapped.value());
  ASSERT_TRUE(dm);
  std::vector<int> full(d->leaf_count());
  for (uint32_t leaf = 0; leaf < d->leaf_count(); ++leaf) full[leaf] = static_cast<int>(d->layer_count(leaf));
  ASSERT_TRUE(d->Select(full).ok() && dm->Select(full).ok());
  EXPECT_EQ(test::CanonicalTriangles(d->Mesh()), test::CanonicalTriangles(dm->Mesh()));
  EXPECT_EQ(dm->index().chunks.back().kind, ChunkKind::kVertexMap);
}

TEST(VertexMap, RejectsWhatTheHierarchyDoesNotImply) {
  Hierarchy h;
  h.tree = Tree{1, 0};
  h.leaf_layers = {{{3, 1, 0}, {5, 5, 0}}};  // one leaf of 5 vertices at full resolution
  const std::vector<uint8_t> good = EncodeVertexMap(6, {5, 0, 3, 1, 2});
  ASSERT_EQ(good.size(), 1u + 2);  // 3 bits each: 15 bits, 2 bytes
  auto map = DecodeVertexMap(h, good.data(), good.size());
  ASSERT_TRUE(map.ok()) << map.status().message();
  EXPECT_EQ(map->InputVertex(0, 0), 5u);
  EXPECT_EQ(map->InputVertex(0, 4), 2u);
  std::vector<uint8_t> longer = good;
  longer.push_back(0);
  EXPECT_NE(DecodeVertexMap(h, longer.data(), longer.size()).status().message().find("need 2"), std::string::npos);
  std::vector<uint8_t> padded = good;
  padded.back() |= 0x80;  // the 16th bit: padding
  EXPECT_NE(DecodeVertexMap(h, padded.data(), padded.size()).status().message().find("padding"), std::string::npos);
  const std::vector<uint8_t> too_big = EncodeVertexMap(6, {5, 0, 7, 1, 2});  // 7 fits 3 bits, not below 6
  EXPECT_NE(DecodeVertexMap(h, too_big.data(), too_big.size()).status().message().find("not below 6"),
            std::string::npos);
  const std::vector<uint8_t> zero = {0};
  EXPECT_FALSE(DecodeVertexMap(h, zero.data(), zero.size()).ok());
  for (size_t n = 0; n < good.size(); ++n) EXPECT_FALSE(DecodeVertexMap(h, good.data(), n).ok()) << n;
}

}  // namespace
}  // namespace vdpm
