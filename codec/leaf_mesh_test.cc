#include "codec/leaf_mesh.h"

#include <gtest/gtest.h>

namespace vdpm {
namespace {

// A hexagon fan around vertex 0; splitting 0 between 1 and 4 moves two faces.
LeafMesh Fan() {
  LeafMesh m;
  std::vector<GridPos> p = {{10, 10, 0}, {20, 10, 0}, {15, 20, 0}, {5, 20, 0}, {0, 10, 0}, {5, 0, 0}, {15, 0, 0}};
  std::vector<Triangle> f;
  for (uint32_t i = 1; i <= 6; ++i) f.push_back({0, i, i % 6 + 1});
  m.Init(p, f);
  return m;
}

TEST(LeafMesh, SplitMovesTheWedgeAndUndoRestores) {
  LeafMesh m = Fan();
  const auto before = m.faces();
  uint32_t vr = 0;
  ASSERT_TRUE(m.ApplySplit(0, 1, 3, {12, 15, 0}, &vr));
  EXPECT_EQ(vr, 4u);
  EXPECT_EQ(m.vertex_count(), 8u);
  EXPECT_EQ(m.faces().size(), 8u);
  EXPECT_EQ(m.applied_splits(), 1u);
  EXPECT_EQ(m.faces()[6], (Triangle{7, 0, 1}));
  EXPECT_EQ(m.faces()[7], (Triangle{0, 7, 4}));
  EXPECT_EQ(m.WedgeSize(0, 4, 1), 3u);  // the rest of the fan, from vr back to vl
  std::vector<uint32_t> nb;
  m.SortedNeighbors(7, &nb);
  EXPECT_EQ(nb, (std::vector<uint32_t>{0, 1, 2, 3, 4}));
  m.UndoLastSplit();
  EXPECT_EQ(m.faces(), before);
  EXPECT_EQ(m.vertex_count(), 7u);
}

TEST(LeafMesh, RejectsImpossibleSplits) {
  LeafMesh m = Fan();
  uint32_t vr;
  EXPECT_FALSE(m.ApplySplit(9, 1, 1, {0, 0, 0}, &vr));  // no such vertex
  EXPECT_FALSE(m.ApplySplit(0, 1, 0, {0, 0, 0}, &vr));  // empty wedge
  EXPECT_FALSE(m.ApplySplit(0, 1, 6, {0, 0, 0}, &vr));  // whole fan: vr == vl
  EXPECT_FALSE(m.ApplySplit(1, 0, 2, {0, 0, 0}, &vr));  // walk leaves the boundary fan
  EXPECT_EQ(m.applied_splits(), 0u);
  EXPECT_EQ(m.vertex_count(), 7u);
  EXPECT_EQ(m.faces().size(), 6u);
}

TEST(LeafMesh, PredictionIsRoundedNeighbourMean) {
  LeafMesh m = Fan();
  EXPECT_EQ(m.PredictPosition(0), (GridPos{10, 10, 0}));
  EXPECT_EQ(m.PredictPosition(1), (GridPos{13, 10, 0}));  // mean of 0, 2, 6 = (40/3, 30/3)
}

}  // namespace
}  // namespace vdpm
