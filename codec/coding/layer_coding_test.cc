#include "codec/coding/layer_coding.h"

#include <gtest/gtest.h>

namespace vdpm {
namespace {

// Two fans of `rim` faces glued at their rim: vertex 0 on top, rim + 1 below,
// rim vertices 1 .. rim on a circle. Vertex 0 lies in `rim` faces.
LeafMesh DoubleFan(uint32_t rim) {
  std::vector<GridPos> p = {{2048, 2048, 3000}};
  std::vector<Triangle> f;
  for (uint32_t i = 0; i < rim; ++i) {
    const double a = 2 * M_PI * i / rim;
    p.push_back({int32_t(2048 + 1500 * std::cos(a)), int32_t(2048 + 1500 * std::sin(a)), 2048});
  }
  p.push_back({2048, 2048, 1000});
  for (uint32_t i = 1; i <= rim; ++i) {
    const uint32_t next = i % rim + 1;
    f.push_back({0, i, next});
    f.push_back({rim + 1, next, i});
  }
  LeafMesh m;
  EXPECT_TRUE(m.Init(p, f));
  return m;
}

// Codes one split of vertex 0 (wedge of half its fan) and decodes it on a
// fresh copy of the mesh.
Status SplitTopAndDecode(uint32_t rim, LeafMesh* decoded) {
  LeafMesh encoding = DoubleFan(rim);
  PlannedSplit s;
  s.vs = 0;
  s.vl = 1;
  s.vr = rim / 2 + 1;
  s.position = {2048, 2100, 2950};
  LayerModels encoder_models, decoder_models;
  auto bytes = EncodeLayer({{s}}, &encoding, &encoder_models);
  if (!bytes.ok()) return bytes.status();
  *decoded = DoubleFan(rim);
  return DecodeLayer(bytes->data(), bytes->size(), 12, rim + 3, decoded, &decoder_models, nullptr);
}

TEST(LayerCoding, DecodesWhatItEncodes) {
  LeafMesh decoded;
  Status st = SplitTopAndDecode(12, &decoded);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(decoded.vertex_count(), 12u + 3);
  EXPECT_EQ(decoded.positions().back(), (GridPos{2048, 2100, 2950}));
  EXPECT_EQ(decoded.FaceCount(0), 12u / 2 + 2);
}

TEST(LayerCoding, SplitVertexMayLieInAtMost32768Faces) {
  LeafMesh decoded;
  Status st = SplitTopAndDecode(kMaxSplitFaces, &decoded);
  EXPECT_TRUE(st.ok()) << st.message();
  st = SplitTopAndDecode(kMaxSplitFaces + 2, &decoded);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("more than 32768 faces"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace vdpm
