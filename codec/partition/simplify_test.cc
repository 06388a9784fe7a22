#include "codec/partition/simplify.h"

#include <gtest/gtest.h>

#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

TEST(Simplify, KeepsBoundaryAndShrinksInterior) {
  Mesh grid = test::Grid(12);
  Grid g = Grid::Fit(grid.positions, 12);
  std::vector<GridPos> q;
  for (const Vec3& p : grid.positions) q.push_back(g.Quantize(p));
  SimplifiedLeaf s = SimplifyLeaf(q, grid.triangles, SimplifyOptions());
  ASSERT_FALSE(s.passes.empty());
  size_t removed = 0;
  for (uint32_t v = 0; v < q.size(); ++v) {
    int x = v % 13, y = v / 13;
    bool boundary = x == 0 || y == 0 || x == 12 || y == 12;
    if (boundary) {
      EXPECT_FALSE(s.removed[v]) << v;
    }
    removed += s.removed[v];
  }
  EXPECT_GE(removed, 11u * 11u * 9 / 10);  // nearly every interior vertex collapses away
  size_t collapses = 0;
  for (const auto& pass : s.passes) {
    EXPECT_FALSE(pass.empty());
    collapses += pass.size();
  }
  EXPECT_EQ(collapses, removed);
  EXPECT_EQ(s.base_faces.size(), grid.triangles.size() - 2 * removed);
}

TEST(Simplify, FacesAlreadyFlatOnTheGridDoNotBlockCollapses) {
  // Rows 2j and 2j + 1 of a grid share one y on the grid, so every face
  // between them has zero area, as on a scan quantized coarsely.
  Mesh grid = test::Grid(12);
  std::vector<GridPos> q;
  for (int32_t v = 0; v < 13 * 13; ++v) q.push_back({v % 13 * 10, v / 13 / 2 * 20, 0});
  SimplifiedLeaf s = SimplifyLeaf(q, grid.triangles, SimplifyOptions());
  size_t removed = 0;
  for (bool r : s.removed) removed += r;
  EXPECT_GE(removed, 11u * 11u * 9 / 10);
}

TEST(Simplify, PassesAreIndependent) {
  Mesh sphere = test::UvSphere(24, 14);
  Grid g = Grid::Fit(sphere.positions, 12);
  std::vector<GridPos> q;
  for (const Vec3& p : sphere.positions) q.push_back(g.Quantize(p));
  SimplifiedLeaf s = SimplifyLeaf(q, sphere.triangles, SimplifyOptions());
  for (const auto& pass : s.passes) {
    std::vector<int> uses(q.size(), 0);
    for (const Collapse& c : pass) {
      EXPECT_EQ(++uses[c.v0], 1);
      EXPECT_EQ(++uses[c.v1], 1);
    }
  }
  // A closed sphere ends as a small closed mesh, never below a tetrahedron.
  EXPECT_GE(s.base_faces.size(), 4u);
  EXPECT_LT(s.base_faces.size(), sphere.triangles.size() / 4);
}

// Layer chunks skip the flags of a split vertex's neighbours (spec section
// 11), which is only right if no two kept vertices of a pass are neighbours
// in the mesh the pass leaves.
TEST(Simplify, KeptVerticesOfAPassAreNotNeighbours) {
  Mesh sphere = test::UvSphere(30, 17);
  Grid g = Grid::Fit(sphere.positions, 12);
  std::vector<GridPos> q;
  for (const Vec3& p : sphere.positions) q.push_back(g.Quantize(p));
  SimplifiedLeaf s = SimplifyLeaf(q, sphere.triangles, SimplifyOptions());
  std::vector<Triangle> faces = sphere.triangles;
  size_t checked = 0;
  for (const auto& pass : s.passes) {
    for (const Collapse& c : pass) {
      std::vector<Triangle> kept;
      for (Triangle t : faces) {
        const bool has0 = t[0] == c.v0 || t[1] == c.v0 || t[2] == c.v0;
        const bool has1 = t[0] == c.v1 || t[1] == c.v1 || t[2] == c.v1;
        if (has0 && has1) continue;
        for (uint32_t& v : t)
          if (v == c.v0) v = c.v1;
        kept.push_back(t);
      }
      faces = std::move(kept);
    }
    std::vector<bool> is_kept(q.size(), false);
    for (const Collapse& c : pass) is_kept[c.v1] = true;
    for (const Triangle& t : faces)
      for (int k = 0; k < 3; ++k) {
        EXPECT_FALSE(is_kept[t[k]] && is_kept[t[(k + 1) % 3]]) << t[k] << " " << t[(k + 1) % 3];
        ++checked;
      }
  }
  EXPECT_GT(checked, 0u);
}

}  // namespace
}  // namespace vdpm
