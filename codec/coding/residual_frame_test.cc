#include "codec/coding/residual_frame.h"

#include <gtest/gtest.h>

#include <random>

namespace vdpm {
namespace {

// A hexagonal ring around (cx, cy, cz) in the plane through it spanned by
// u and v (integer vectors).
std::vector<GridPos> Ring(GridPos c, std::array<int, 3> u, std::array<int, 3> v) {
  const int du[6] = {2, 1, -1, -2, -1, 1}, dv[6] = {0, 2, 2, 0, -2, -2};
  std::vector<GridPos> out;
  for (int i = 0; i < 6; ++i)
    out.push_back({c[0] + du[i] * u[0] + dv[i] * v[0], c[1] + du[i] * u[1] + dv[i] * v[1], c[2] + du[i] * u[2] + dv[i] * v[2]});
  return out;
}

const std::vector<uint32_t> kRing = {0, 1, 2, 3, 4, 5};

TEST(ResidualFrame, AResidualInAFlatRingsPlaneCodesNoNormalPart) {
  // The plane z = 100: the normal is the z axis and nothing is sheared.
  ResidualFrame f = ResidualFrame::FromRing(Ring({100, 100, 100}, {10, 0, 0}, {0, 10, 0}), kRing);
  EXPECT_EQ(f.d, 2);
  EXPECT_EQ(f.ToCoded({3, -2, 0}), (std::array<int64_t, 3>{3, -2, 0}));
  // The plane x + z = const, normal (1, 0, 1): the tie goes to x. A step
  // within the plane, (1, 0, -1), has no normal part once sheared.
  ResidualFrame g = ResidualFrame::FromRing(Ring({100, 100, 100}, {10, 0, -10}, {0, 10, 0}), kRing);
  EXPECT_EQ(g.d, 0);
  EXPECT_EQ(g.a, 1);
  EXPECT_EQ(g.b, 2);
  EXPECT_EQ(g.ToCoded({1, 5, -1}), (std::array<int64_t, 3>{5, -1, 0}));
  EXPECT_EQ(g.ToCoded({7, 0, -5}), (std::array<int64_t, 3>{0, -5, 2}));  // 2 steps off the plane along x
}

TEST(ResidualFrame, CodingIsExactlyInvertible) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pos(0, (1 << 23) - 1), res(-(1 << 23), 1 << 23), len(3, 12);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<GridPos> p(len(rng));
    for (GridPos& q : p) q = {pos(rng), pos(rng), pos(rng)};
    std::vector<uint32_t> ring(p.size());
    for (uint32_t i = 0; i < ring.size(); ++i) ring[i] = i;
    const ResidualFrame f = ResidualFrame::FromRing(p, ring);
    const std::array<int64_t, 3> r = {res(rng), res(rng), res(rng)};
    EXPECT_EQ(f.FromCoded(f.ToCoded(r)), r);
  }
}

TEST(ResidualFrame, DegenerateAndHugeRingsGetTheIdentity) {
  std::vector<GridPos> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  ResidualFrame f = ResidualFrame::FromRing(line, {0, 1, 2});
  EXPECT_EQ(f.ToCoded({4, 5, 6}), (std::array<int64_t, 3>{5, 6, 4}));  // d = 0 (all ties), no shear
  std::vector<GridPos> many(ResidualFrame::kMaxRing + 1, GridPos{0, 0, 0});
  for (size_t i = 0; i < many.size(); ++i) many[i] = {int32_t(i % 100), int32_t(i % 77), int32_t(i % 13)};
  std::vector<uint32_t> ring(many.size());
  for (uint32_t i = 0; i < ring.size(); ++i) ring[i] = i;
  ResidualFrame g = ResidualFrame::FromRing(many, ring);
  EXPECT_EQ(g.ToCoded({4, 5, 6}), (std::array<int64_t, 3>{5, 6, 4}));
}

}  // namespace
}  // namespace vdpm
