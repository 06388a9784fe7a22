// Hierarchical partitioning (thesis 3.1, spec "Partitioning" is informative):
// at each node, K start vertices from K-means over the node's vertex
// positions, then a multi-seed traversal over faces, nearest first by path
// length between face centroids (geodesic regions), no child running ahead
// of twice the smallest growing one, until every face of the node is
// claimed; then the joint boundaries are smoothed (faces that hang on their
// child by one edge and touch another child by two move to it).
//
// Guarantees: every face belongs to exactly one leaf; a child is connected
// whenever its parent is; a node with fewer than K faces gives its faces to
// its first children and leaves the rest empty (counted in empty_leaves).
#pragma once

#include <cstdint>
#include <vector>

#include "codec/io/mesh.h"
#include "codec/partition/tree.h"

namespace vdpm {

struct Partition {
  Tree tree;
  std::vector<uint32_t> face_leaf;  // leaf index (0..K^L-1) of each face
  uint32_t empty_leaves = 0;
};

// Per face, the face across each edge (edge k joins corners k and k+1), or
// UINT32_MAX on a boundary. The mesh must be edge-manifold.
std::vector<std::array<uint32_t, 3>> FaceNeighbors(const Mesh& mesh);

Partition PartitionMesh(const Mesh& mesh, const Tree& tree);

}  // namespace vdpm
