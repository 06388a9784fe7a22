#include "codec/hierarchy.h"

#include <gtest/gtest.h>

#include "bitstream/byte_io.h"

namespace vdpm {
namespace {

Hierarchy Small() {
  Hierarchy h;
  h.tree = Tree{2, 1};
  h.grid.bits = 10;
  h.grid.step = 0.5;
  h.nodes.resize(3);
  h.nodes[0].base_face_count = 6;
  h.nodes[1].base_face_count = 2;
  h.nodes[2].base_face_count = 4;
  h.nodes[0].base_vertex_count = 8;
  h.nodes[1].base_vertex_count = 4;
  h.nodes[2].base_vertex_count = 6;
  h.leaf_layers = {{{4, 2, 0.5f}, {5, 4, 0}}, {{6, 4, 0}}};
  h.face_count = 8;
  h.vertex_count = 9;
  return h;
}

TEST(Hierarchy, RoundTrips) {
  Hierarchy h = Small();
  std::vector<uint8_t> bytes = WriteHierarchy(h);
  auto back = ReadHierarchy(bytes.data(), bytes.size());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->tree.k, 2u);
  EXPECT_EQ(back->layer_count(0), 1u);
  EXPECT_EQ(back->leaf_layers[0][1].face_count, 4u);
  EXPECT_EQ(back->grid.step, 0.5);
}

TEST(Hierarchy, RejectsInconsistentCounts) {
  Hierarchy h = Small();
  h.leaf_layers[0][1].face_count = 5;  // one split must add exactly two faces
  std::vector<uint8_t> bytes = WriteHierarchy(h);
  EXPECT_NE(ReadHierarchy(bytes.data(), bytes.size()).status().message().find("inconsistent"), std::string::npos);
  h = Small();
  h.nodes[0].base_face_count = 7;  // not the children's sum
  bytes = WriteHierarchy(h);
  EXPECT_FALSE(ReadHierarchy(bytes.data(), bytes.size()).ok());
}

TEST(Hierarchy, RejectsHostileShapesQuickly) {
  // k = 64 with a huge level count once overflowed the leaf-count check and
  // hung the decoder (found by fuzz_stream).
  for (uint64_t levels : {uint64_t(16), uint64_t(4000000000u), uint64_t(1) << 40}) {
    ByteWriter w;
    w.Varint(64);
    w.Varint(levels);
    w.U8(12);
    for (int i = 0; i < 4; ++i) w.F64(1.0);
    w.Varint(0);
    w.Varint(0);
    auto h = ReadHierarchy(w.bytes().data(), w.size());
    EXPECT_FALSE(h.ok()) << levels;
  }
  std::vector<uint8_t> truncated = WriteHierarchy(Small());
  for (size_t n = 0; n < truncated.size(); ++n) EXPECT_FALSE(ReadHierarchy(truncated.data(), n).ok()) << n;
}

}  // namespace
}  // namespace vdpm
