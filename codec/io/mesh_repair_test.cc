#include "codec/io/mesh_repair.h"

#include <gtest/gtest.h>

#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

Mesh Square() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(MeshRepair, WeldsIdenticalPositionsAndDropsDegenerateFaces) {
  Mesh m = Square();
  m.positions.push_back({1, 1, 0});  // duplicate of vertex 2
  m.triangles = {{0, 1, 4}, {0, 2, 3}, {2, 4, 1}};
  RepairReport r;
  auto out = RepairMesh(m, &r);
  ASSERT_TRUE(out.ok()) << out.status().message();
  EXPECT_EQ(r.welded_vertices, 1u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(out->positions.size(), 4u);
  EXPECT_EQ(out->triangles.size(), 2u);
  EXPECT_EQ(r.warnings().size(), 2u);
}

TEST(MeshRepair, DropsDuplicateFacesAndFixesOrientation) {
  Mesh m = Square();
  m.triangles = {{0, 1, 2}, {0, 3, 2}, {2, 1, 0}};  // second flipped, third duplicate
  RepairReport r;
  auto out = RepairMesh(m, &r);
  ASSERT_TRUE(out.ok()) << out.status().message();
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.flipped_faces, 1u);
  EXPECT_EQ(out->triangles[1], (Triangle{0, 2, 3}));
}

TEST(MeshRepair, RejectsNonManifoldEdge) {
  Mesh m = Square();
  m.positions.push_back({0.5, 0.5, 1});
  m.triangles.push_back({0, 2, 4});
  RepairReport r;
  auto out = RepairMesh(m, &r);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.status().message().find("non-manifold edge"), std::string::npos);
}

TEST(MeshRepair, RejectsMoebiusStrip) {
  Mesh m;
  const int n = 8;
  for (int i = 0; i < n; ++i) {
    double a = 2 * M_PI * i / n;
    m.positions.push_back({std::cos(a) * 2, std::sin(a) * 2, 0.5 * std::cos(a / 2)});
    m.positions.push_back({std::cos(a) * 2.5, std::sin(a) * 2.5, -0.5 * std::cos(a / 2)});
  }
  for (int i = 0; i < n; ++i) {
    uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    m.triangles.push_back({a, b, d});
    m.triangles.push_back({a, d, c});
  }
  RepairReport r;
  auto out = RepairMesh(m, &r);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.status().message().find("non-orientable"), std::string::npos);
}

TEST(MeshRepair, SplitsPinchedVertex) {
  // Two triangles that touch only at vertex 0.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  RepairReport r;
  auto out = RepairMesh(m, &r);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(r.split_vertices, 1u);
  EXPECT_EQ(out->positions.size(), 6u);
  EXPECT_NE(out->triangles[0][0], out->triangles[1][0]);
}

TEST(MeshRepair, EmptyMeshIsAnError) {
  Mesh m;
  RepairReport r;
  EXPECT_EQ(RepairMesh(m, &r).status().message(), "empty mesh: no faces");
  m.positions = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  m.triangles = {{0, 1, 2}};
  EXPECT_EQ(RepairMesh(m, &r).status().message(), "empty mesh: every face is degenerate");
}

TEST(MeshRepair, CowIsClosedAfterRepair) {
  RepairReport r;
  auto out = RepairMesh(test::Cow(), &r);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->triangles.size(), 5804u);
  DecodedMesh d;
  for (const Vec3& p : out->positions)
    for (double c : p) d.positions.push_back(float(c));
  for (const Triangle& t : out->triangles) d.indices.insert(d.indices.end(), t.begin(), t.end());
  test::EdgeUse e = test::CountEdgeUse(d);
  EXPECT_EQ(e.one, 0u);
  EXPECT_EQ(e.more, 0u);
}

}  // namespace
}  // namespace vdpm
