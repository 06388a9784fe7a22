#include "codec/partition/partition.h"

#include <gtest/gtest.h>

#include <set>

#include "codec/io/mesh_repair.h"
#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

// Number of connected components (through shared edges) of the faces in `set`.
int Components(const Mesh& mesh, const std::vector<uint32_t>& set) {
  auto nb = FaceNeighbors(mesh);
  std::set<uint32_t> in(set.begin(), set.end()), seen;
  int components = 0;
  for (uint32_t f : set) {
    if (seen.count(f)) continue;
    ++components;
    std::vector<uint32_t> stack = {f};
    seen.insert(f);
    while (!stack.empty()) {
      uint32_t g = stack.back();
      stack.pop_back();
      for (uint32_t h : nb[g])
        if (h != UINT32_MAX && in.count(h) && !seen.count(h)) seen.insert(h), stack.push_back(h);
    }
  }
  return components;
}

TEST(Partition, EveryFaceInOneLeafAndLeavesConnected) {
  RepairReport r;
  Mesh cow = RepairMesh(test::Cow(), &r).value();
  Tree tree{2, 5};
  Partition p = PartitionMesh(cow, tree);
  ASSERT_EQ(p.face_leaf.size(), cow.triangles.size());
  std::vector<std::vector<uint32_t>> leaves(tree.leaf_count());
  for (uint32_t f = 0; f < cow.triangles.size(); ++f) {
    ASSERT_LT(p.face_leaf[f], tree.leaf_count());
    leaves[p.face_leaf[f]].push_back(f);
  }
  EXPECT_EQ(p.empty_leaves, 0u);
  for (uint32_t leaf = 0; leaf < tree.leaf_count(); ++leaf) EXPECT_EQ(Components(cow, leaves[leaf]), 1) << leaf;
  // Growth keeps siblings within a few times of each other: at every split
  // the largest child holds at most 4 times the smallest plus 32 faces (the
  // rule is 2 times plus 16 while the smallest can still grow).
  std::vector<size_t> sizes;
  for (const auto& l : leaves) sizes.push_back(l.size());
  while (sizes.size() > 1) {
    std::vector<size_t> parents;
    for (size_t i = 0; i < sizes.size(); i += tree.k) {
      const size_t lo = std::min(sizes[i], sizes[i + 1]), hi = std::max(sizes[i], sizes[i + 1]);
      EXPECT_LE(hi, 4 * lo + 32) << "children " << sizes[i] << " and " << sizes[i + 1];
      parents.push_back(sizes[i] + sizes[i + 1]);
    }
    sizes.swap(parents);
  }
}

TEST(Partition, JointBoundariesHaveNoTeeth) {
  // After smoothing no face hangs on its leaf by one edge while two of its
  // edges border one sibling leaf (such a face lengthens the joint boundary
  // and adds a locked vertex to both bases).
  RepairReport r;
  Mesh cow = RepairMesh(test::Cow(), &r).value();
  Tree tree{2, 3};
  Partition p = PartitionMesh(cow, tree);
  auto nb = FaceNeighbors(cow);
  int teeth = 0;
  for (uint32_t f = 0; f < cow.triangles.size(); ++f) {
    const uint32_t own = p.face_leaf[f];
    uint32_t in_own = 0, in_sibling = 0;
    for (uint32_t g : nb[f]) {
      if (g == UINT32_MAX) continue;
      if (p.face_leaf[g] == own) ++in_own;
      else if (p.face_leaf[g] / tree.k == own / tree.k) ++in_sibling;
    }
    teeth += in_own <= 1 && in_sibling >= 2;
  }
  EXPECT_EQ(teeth, 0);
}

TEST(Partition, InnerNodesAreUnionsOfTheirLeaves) {
  // Leaves under one level-1 node must be connected as a group too.
  RepairReport r;
  Mesh sphere = RepairMesh(test::UvSphere(38, 21), &r).value();
  Tree tree{3, 3};
  Partition p = PartitionMesh(sphere, tree);
  for (uint32_t node = 1; node <= 3; ++node) {
    std::vector<uint32_t> faces;
    uint32_t first = tree.FirstLeafUnder(node), count = tree.LeavesUnder(node);
    for (uint32_t f = 0; f < sphere.triangles.size(); ++f)
      if (p.face_leaf[f] >= first && p.face_leaf[f] < first + count) faces.push_back(f);
    EXPECT_EQ(Components(sphere, faces), 1);
  }
}

TEST(Partition, DisconnectedInputAndTooFewFaces) {
  RepairReport r;
  Mesh two = RepairMesh(test::TwoSpheres(), &r).value();
  Partition p = PartitionMesh(two, Tree{2, 1});
  std::vector<uint32_t> a, b;
  for (uint32_t f = 0; f < two.triangles.size(); ++f) (p.face_leaf[f] ? b : a).push_back(f);
  EXPECT_FALSE(a.empty());
  EXPECT_FALSE(b.empty());
  Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  Partition q = PartitionMesh(tri, Tree{4, 2});
  EXPECT_EQ(q.empty_leaves, 15u);
  EXPECT_EQ(q.face_leaf[0], 0u);
}

TEST(Partition, TreeNumbering) {
  Tree t{2, 3};
  EXPECT_EQ(t.node_count(), 15u);
  EXPECT_EQ(t.first_leaf_node(), 7u);
  EXPECT_EQ(t.Level(6), 2u);
  EXPECT_EQ(t.Child(2, 1), 6u);
  EXPECT_EQ(t.Parent(6), 2u);
  EXPECT_EQ(t.FirstLeafUnder(2), 4u);
  EXPECT_EQ(t.LeavesUnder(2), 4u);
  // Hostile K and L cannot overflow the size checks.
  EXPECT_GT((Tree{64, 16}.LevelSize(16)), uint64_t(1) << 32);
  EXPECT_GT((Tree{64, 4000000000u}.LevelSize(4000000000u)), uint64_t(1) << 32);
  Tree chain{1, 3};
  EXPECT_EQ(chain.node_count(), 4u);
  EXPECT_EQ(chain.leaf_count(), 1u);
  EXPECT_EQ(chain.FirstLeafUnder(2), 0u);
}

}  // namespace
}  // namespace vdpm
