#include "codec/coding/leaf_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "codec/io/shapes.h"

namespace vdpm {
namespace {

// A hexagon fan around vertex 0; splitting 0 between 1 and 4 moves two faces.
LeafMesh Fan() {
  LeafMesh m;
  std::vector<GridPos> p = {{10, 10, 0}, {20, 10, 0}, {15, 20, 0}, {5, 20, 0}, {0, 10, 0}, {5, 0, 0}, {15, 0, 0}};
  std::vector<Triangle> f;
  for (uint32_t i = 1; i <= 6; ++i) f.push_back({0, i, i % 6 + 1});
  EXPECT_TRUE(m.Init(p, f));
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

TEST(LeafMesh, InitFindsBorderVerticesAndDirectedEdgesTwice) {
  LeafMesh m = Fan();  // an open hexagon fan: the rim is the border
  EXPECT_FALSE(m.OnBaseBorder(0));
  for (uint32_t v = 1; v <= 6; ++v) EXPECT_TRUE(m.OnBaseBorder(v)) << v;
  // Closing it over the rim with a second, reversed fan (an octahedron-like
  // double cover) leaves no border.
  std::vector<GridPos> p = m.positions();
  p.push_back({10, 10, 10});
  std::vector<Triangle> f = m.faces();
  for (uint32_t i = 1; i <= 6; ++i) f.push_back({7, i % 6 + 1, i});
  LeafMesh closed;
  ASSERT_TRUE(closed.Init(p, f));
  for (uint32_t v = 0; v < 8; ++v) EXPECT_FALSE(closed.OnBaseBorder(v)) << v;
  // One face turned over: its edge 0 -> 2 now runs like its neighbour's.
  std::swap(f[1][0], f[1][1]);
  EXPECT_FALSE(closed.Init(p, f));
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

TEST(LeafMesh, PredictionWeighsVsTheVertexAcrossAndTheRest) {
  LeafMesh m = Fan();
  uint32_t vr;
  ASSERT_TRUE(m.ApplySplit(0, 1, 3, {0, 0, 0}, &vr));
  // vs = 0 (10,10); the walk b_0..b_3 = 1 (20,10), 2 (15,20), 3 (5,20),
  // 4 (0,10); across = b_1 = 2; the others sum to (40, 60) over n = 4.
  // Weights 4,1,5: x = ((40 + 15) * 4 + 200 + 20) / 40 = 11,
  // y = ((40 + 20) * 4 + 300 + 20) / 40 = 14.
  EXPECT_EQ(m.PredictLastSplit({4, 1, 5}), (GridPos{11, 14, 0}));
  // Weights 5,5,0: the midpoint of vs and across, (12.5, 15) rounded up.
  EXPECT_EQ(m.PredictLastSplit({5, 5, 0}), (GridPos{13, 15, 0}));
  // Weights 0,0,10: the mean of the others, (10, 15).
  EXPECT_EQ(m.PredictLastSplit({0, 0, 10}), (GridPos{10, 15, 0}));
}

TEST(LeafMesh, NeighboursRankByTheDistanceOfTheirWedgeFromVs) {
  LeafMesh m = Fan();
  ASSERT_EQ(m.PrepareSplit(0), 6u);
  // Wedges of 2 faces: from u the inner vertex is u + 1. Squared distances
  // from vertex 0: 1 and 4 are 100 away, the others 125. So the starts rank
  // 1, 2, 4, 5 (inner vertex at 125, by id), then 3, 6.
  EXPECT_EQ(m.PreparedNeighborByRank(0, 2), 1u);
  EXPECT_EQ(m.PreparedNeighborByRank(2, 2), 4u);
  EXPECT_EQ(m.PreparedNeighborByRank(4, 2), 3u);
  EXPECT_EQ(m.PreparedRankOf(6, 2), 5u);
  EXPECT_EQ(m.PreparedNeighborByRank(6, 2), UINT32_MAX);
  // A wedge of the whole fan ends where it started: no start is possible,
  // so all rank equal, by id, and the split fails.
  EXPECT_EQ(m.PreparedNeighborByRank(0, 6), 1u);
  uint32_t vr;
  EXPECT_FALSE(m.ApplyPreparedSplit(1, 6, {0, 0, 0}, &vr));
  EXPECT_TRUE(m.ApplyPreparedSplit(4, 2, {0, 0, 0}, &vr));
  EXPECT_EQ(vr, 6u);
  // The fan is spent after a split.
  EXPECT_FALSE(m.ApplyPreparedSplit(4, 2, {0, 0, 0}, &vr));
}

// Every vertex's corner list names exactly the faces that contain it.
void ExpectListsMatchFaces(const LeafMesh& m) {
  std::vector<std::vector<uint32_t>> want(m.vertex_count());
  for (uint32_t f = 0; f < m.faces().size(); ++f)
    for (uint32_t v : m.faces()[f]) want[v].push_back(f);
  for (uint32_t v = 0; v < m.vertex_count(); ++v) {
    std::vector<uint32_t> got;
    m.ForEachFace(v, [&](uint32_t f) { got.push_back(f); });
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, want[v]) << "vertex " << v;
    ASSERT_EQ(m.FaceCount(v), want[v].size()) << "vertex " << v;
  }
}

// A ring of n vertices (radius 10) joined to two apexes: two vertices of
// valence n, whose lists are far longer than their neighbours'.
Mesh Bicone(uint32_t n) {
  Mesh m;
  for (uint32_t i = 0; i < n; ++i)
    m.positions.push_back({10 * std::cos(2 * M_PI * i / n), 10 * std::sin(2 * M_PI * i / n), 0});
  m.positions.push_back({0, 0, 10});
  m.positions.push_back({0, 0, -10});
  for (uint32_t i = 0; i < n; ++i) {
    m.triangles.push_back({i, (i + 1) % n, n});
    m.triangles.push_back({(i + 1) % n, i, n + 1});
  }
  return m;
}

TEST(LeafMesh, CornerListsStayConsistentThroughSplitsAndUndos) {
  // Random splits of interior vertices (closed fans, the path that keeps
  // lists in cycle order) and of open-fan vertices of a grid, interleaved
  // with undos; after each, the lists match the faces, and redoing an
  // undone split reproduces the faces exactly. The bicone's apexes take the
  // undo's short cut (RemoveCorner looking in the neighbours' lists).
  for (const Mesh& shape : {shapes::UvSphere(12, 8), shapes::WavyGrid(6), Bicone(48)}) {
    LeafMesh m;
    std::vector<GridPos> p;
    for (const Vec3& v : shape.positions) p.push_back({int32_t(v[0] * 100), int32_t(v[1] * 100), int32_t(v[2] * 100)});
    ASSERT_TRUE(m.Init(p, shape.triangles));
    std::mt19937 rng(7);
    int applied = 0;
    for (int step = 0; step < 400; ++step) {
      const uint32_t vs = rng() % m.vertex_count();
      const uint32_t faces = m.FaceCount(vs);
      if (faces < 2) continue;
      const uint32_t wedge = 1 + rng() % (faces - 1);
      const GridPos at = m.positions()[vs];  // the new vertex starts on vs
      const uint32_t neighbors = m.PrepareSplit(vs);
      const uint32_t vl = m.PreparedNeighborByRank(rng() % neighbors, wedge);
      const auto before = m.faces();
      uint32_t vr;
      if (!m.ApplyPreparedSplit(vl, wedge, at, &vr)) continue;
      ++applied;
      ExpectListsMatchFaces(m);
      const auto after = m.faces();
      if (rng() % 3 == 0) {
        m.UndoLastSplit();
        ASSERT_EQ(m.faces(), before);
        ExpectListsMatchFaces(m);
        ASSERT_TRUE(m.ApplySplit(vs, vl, wedge, at, &vr));
        ASSERT_EQ(m.faces(), after);
      }
    }
    EXPECT_GT(applied, 100);
    while (m.applied_splits() > 0) m.UndoLastSplit();
    EXPECT_EQ(m.vertex_count(), p.size());
    ExpectListsMatchFaces(m);
  }
}

// The spec's walk (section 12) and rank (section 11, step 5) computed
// naively from the face list, to check LeafMesh's fast paths against.
struct NaiveSplit {
  static int64_t Walk(const LeafMesh& m, uint32_t vs, uint32_t vl, uint32_t w, uint32_t* vr) {
    std::vector<uint32_t> used;
    uint32_t next = vl;
    int64_t score = 0;
    for (uint32_t i = 0; i < w; ++i) {
      uint32_t face = UINT32_MAX, third = 0;
      for (uint32_t f = 0; f < m.faces().size(); ++f)
        for (int c = 0; c < 3; ++c)
          if (m.faces()[f][c] == vs && m.faces()[f][(c + 1) % 3] == next) face = f, third = m.faces()[f][(c + 2) % 3];
      if (face == UINT32_MAX || std::find(used.begin(), used.end(), face) != used.end()) return -1;
      used.push_back(face);
      if (i + 1 < w)
        for (int k = 0; k < 3; ++k) {
          const int64_t d = m.positions()[third][k] - m.positions()[vs][k];
          score += d * d;
        }
      next = third;
    }
    *vr = next;
    return next == vl ? -1 : score;
  }
  // Neighbours in rank order.
  static std::vector<uint32_t> Ranked(const LeafMesh& m, uint32_t vs, uint32_t w) {
    std::vector<uint32_t> nb;
    m.SortedNeighbors(vs, &nb);
    std::vector<std::pair<int64_t, uint32_t>> scored;
    for (uint32_t u : nb) {
      uint32_t vr;
      scored.push_back({-Walk(m, vs, u, w, &vr), u});
    }
    std::sort(scored.begin(), scored.end());
    std::vector<uint32_t> out;
    for (const auto& s : scored) out.push_back(s.second);
    return out;
  }
};

// Two cones sharing their apex 0 (a pinched vertex with two closed fans)
// beside an open strip: fans of every kind.
Mesh PinchedAndOpen() {
  Mesh m;
  m.positions.push_back({0, 0, 0});
  for (int cone = 0; cone < 2; ++cone) {
    const uint32_t first = static_cast<uint32_t>(m.positions.size());
    for (int i = 0; i < 6; ++i) {
      const double a = 2 * M_PI * i / 6, z = cone ? -1 : 1;
      m.positions.push_back({std::cos(a), std::sin(a), z});
    }
    m.positions.push_back({0, 0, cone ? -2.0 : 2.0});
    const uint32_t tip = first + 6;
    for (uint32_t i = 0; i < 6; ++i) {
      const uint32_t a = first + i, b = first + (i + 1) % 6;
      if (cone) {
        m.triangles.push_back({0, b, a});
        m.triangles.push_back({tip, a, b});
      } else {
        m.triangles.push_back({0, a, b});
        m.triangles.push_back({tip, b, a});
      }
    }
  }
  Mesh grid = shapes::WavyGrid(5);
  const uint32_t offset = static_cast<uint32_t>(m.positions.size());
  for (const Vec3& p : grid.positions) m.positions.push_back({p[0] + 5, p[1], p[2]});
  for (const Triangle& t : grid.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return m;
}

TEST(LeafMesh, WalksAndRanksMatchTheSpecOnEveryKindOfFan) {
  // Random splits of any vertex (border, pinched and interior alike, as
  // hostile input may ask), compared with the naive reading of the spec.
  const Mesh shape = PinchedAndOpen();
  LeafMesh m;
  std::vector<GridPos> p;
  for (const Vec3& v : shape.positions) p.push_back({int32_t(v[0] * 97 + 600), int32_t(v[1] * 89 + 600), int32_t(v[2] * 83 + 600)});
  ASSERT_TRUE(m.Init(p, shape.triangles));
  std::mt19937 rng(11);
  int applied = 0, failed = 0;
  for (int step = 0; step < 600; ++step) {
    const uint32_t vs = step % 3 == 0 ? 0 : rng() % m.vertex_count();  // often the pinched apex
    const uint32_t faces = m.FaceCount(vs);
    if (faces == 0) continue;
    const uint32_t wedge = 1 + rng() % faces;
    const std::vector<uint32_t> want = NaiveSplit::Ranked(m, vs, wedge);
    ASSERT_EQ(m.PrepareSplit(vs), want.size()) << "vs " << vs;
    if (step % 2 == 0) {
      for (uint32_t r = 0; r < want.size(); ++r) {
        ASSERT_EQ(m.PreparedRankOf(want[r], wedge), r) << "vs " << vs << " wedge " << wedge;
        ASSERT_EQ(m.PreparedNeighborByRank(r, wedge), want[r]) << "vs " << vs << " wedge " << wedge << " rank " << r;
      }
    } else {
      // As the decoder asks: one rank, then the split (which may reuse the
      // rank's walk start, and must not when vl is another neighbour).
      const uint32_t r = rng() % 2 ? 0 : rng() % want.size();
      ASSERT_EQ(m.PreparedNeighborByRank(r, wedge), want[r]) << "vs " << vs << " wedge " << wedge << " rank " << r;
    }
    const uint32_t vl = want[rng() % 3 ? 0 : rng() % want.size()];
    uint32_t want_vr = 0, vr = 0;
    const bool possible = NaiveSplit::Walk(m, vs, vl, wedge, &want_vr) >= 0;
    const GridPos at = m.positions()[vs];
    ASSERT_EQ(m.ApplyPreparedSplit(vl, wedge, at, &vr), possible) << "vs " << vs << " vl " << vl << " wedge " << wedge;
    if (possible) {
      EXPECT_EQ(vr, want_vr);
      ++applied;
      ExpectListsMatchFaces(m);
    } else {
      ++failed;
    }
  }
  EXPECT_GT(applied, 100);
  EXPECT_GT(failed, 20);
}

}  // namespace
}  // namespace vdpm
