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

// A flat n x n grid of cells on the grid points (128 x, 128 y, 0): every
// collapse is free geometrically, so the attribute term alone tells them
// apart. Vertex v is column v % (n + 1), row v / (n + 1).
void FlatGrid(int n, std::vector<GridPos>* q, std::vector<Triangle>* faces) {
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) q->push_back({128 * i, 128 * j, 0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      faces->push_back({a, b, c});
      faces->push_back({a, c, d});
    }
}

// Whether two simplifications made the same collapses in the same passes.
bool SameCollapses(const SimplifiedLeaf& a, const SimplifiedLeaf& b) {
  if (a.passes.size() != b.passes.size()) return false;
  for (size_t p = 0; p < a.passes.size(); ++p) {
    if (a.passes[p].size() != b.passes[p].size()) return false;
    for (size_t i = 0; i < a.passes[p].size(); ++i)
      if (a.passes[p][i].v0 != b.passes[p][i].v0 || a.passes[p][i].v1 != b.passes[p][i].v1) return false;
  }
  return a.base_faces == b.base_faces;
}

TEST(Simplify, AttributesWithoutWeightChangeNothing) {
  std::vector<GridPos> q;
  std::vector<Triangle> faces;
  FlatGrid(12, &q, &faces);
  std::vector<double> values;
  for (size_t v = 0; v < q.size(); ++v) values.push_back(v % 7 == 0);
  SimplifyAttribute colour;
  colour.components = 1;
  colour.values = &values;
  EXPECT_TRUE(SameCollapses(SimplifyLeaf(q, faces, SimplifyOptions(), {colour}), SimplifyLeaf(q, faces, SimplifyOptions())));
  colour.weight = 1;
  EXPECT_FALSE(SameCollapses(SimplifyLeaf(q, faces, SimplifyOptions(), {colour}), SimplifyLeaf(q, faces, SimplifyOptions())));
}

// Values linear in position cost nothing, so the collapses of a plane stay
// the geometry's (dyadic values and positions: the fit is exact). A
// colour edge along the grid's diagonal edges (0 where x <= y, 1 beyond)
// makes each vertex beside it collapse along it, not across, while it
// can: geometry alone takes either. Both through the per-vertex path and the per-corner one (a value
// id per vertex: no seams).
TEST(Simplify, CollapsesKeepToAColourEdge) {
  const int n = 16;
  std::vector<GridPos> q;
  std::vector<Triangle> faces;
  FlatGrid(n, &q, &faces);
  std::vector<double> linear, edge;
  for (size_t v = 0; v < q.size(); ++v) {
    const int x = int(v % (n + 1)), y = int(v / (n + 1));
    linear.insert(linear.end(), {x / 128.0 + y / 64.0, y / 32.0});
    edge.push_back(x > y);
  }
  std::vector<uint32_t> vertex_ids;
  for (const Triangle& t : faces) vertex_ids.insert(vertex_ids.end(), t.begin(), t.end());
  // Collapses across the edge in the first half of the passes.
  auto across = [&](const SimplifiedLeaf& s) {
    size_t count = 0;
    for (size_t p = 0; p < s.passes.size() / 2; ++p)
      for (const Collapse& c : s.passes[p]) count += edge[c.v0] != edge[c.v1];
    return count;
  };
  const SimplifiedLeaf plain = SimplifyLeaf(q, faces, SimplifyOptions());
  EXPECT_GT(across(plain), 9u);
  for (bool per_corner : {false, true}) {
    SimplifyAttribute a;
    a.components = 2;
    a.weight = 1e3;
    a.values = &linear;
    if (per_corner) a.corner_ids = &vertex_ids;
    EXPECT_TRUE(SameCollapses(SimplifyLeaf(q, faces, SimplifyOptions(), {a}), plain)) << per_corner;
    a.components = 1;
    a.values = &edge;
    const SimplifiedLeaf aware = SimplifyLeaf(q, faces, SimplifyOptions(), {a});
    // Measured: 15 across without the term, 1 with it (a vertex whose
    // neighbours along the edge went earlier).
    EXPECT_LE(5 * across(aware), across(plain)) << per_corner;
    EXPECT_LT(aware.base_faces.size(), faces.size() / 4) << per_corner;  // the leaf still simplifies
  }
}
}  // namespace
}  // namespace vdpm
