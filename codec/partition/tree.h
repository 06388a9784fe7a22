// The partition hierarchy's shape (spec/vdpm-format.md, "Node numbering"): a
// complete K-ary tree of L levels below the root, nodes numbered breadth
// first (root 0; children of node n are n*K+1 .. n*K+K), leaves numbered
// 0..K^L-1 left to right, as in the thesis's tables.
#pragma once

#include <algorithm>
#include <cstdint>

namespace vdpm {

struct Tree {
  uint32_t k = 2;
  uint32_t levels = 3;

  // K^level, saturating at 2^40 (far above any valid tree) so that checks
  // on hostile K and L cannot be fooled by overflow.
  uint64_t LevelSize(uint32_t level) const {
    uint64_t n = 1;
    for (uint32_t i = 0; i < level && n <= (uint64_t(1) << 40); ++i) n *= k;
    return std::min<uint64_t>(n, uint64_t(1) << 40);
  }
  uint64_t FirstNodeOfLevel(uint32_t level) const {
    uint64_t first = 0;
    for (uint32_t i = 0; i < level; ++i) first += LevelSize(i);
    return first;
  }
  uint32_t node_count() const { return static_cast<uint32_t>(FirstNodeOfLevel(levels + 1)); }
  uint32_t leaf_count() const { return static_cast<uint32_t>(LevelSize(levels)); }
  uint32_t first_leaf_node() const { return static_cast<uint32_t>(FirstNodeOfLevel(levels)); }
  uint32_t LeafNode(uint32_t leaf) const { return first_leaf_node() + leaf; }
  bool IsLeafNode(uint32_t node) const { return node >= first_leaf_node(); }
  uint32_t Level(uint32_t node) const {
    uint32_t level = 0;
    while (FirstNodeOfLevel(level + 1) <= node) ++level;
    return level;
  }
  uint32_t Child(uint32_t node, uint32_t c) const { return node * k + 1 + c; }
  uint32_t Parent(uint32_t node) const { return (node - 1) / k; }
  // Leaves under a node form the range [FirstLeafUnder, FirstLeafUnder + LeavesUnder).
  uint32_t LeavesUnder(uint32_t node) const { return static_cast<uint32_t>(LevelSize(levels - Level(node))); }
  uint32_t FirstLeafUnder(uint32_t node) const {
    uint32_t level = Level(node);
    return static_cast<uint32_t>((node - FirstNodeOfLevel(level)) * LevelSize(levels - level));
  }
};

}  // namespace vdpm
