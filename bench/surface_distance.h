// Point-to-surface distances for the benchmark tools: the squared distance
// from a point to a triangle, and nearest-triangle queries through a
// uniform grid.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "codec/io/mesh.h"

namespace vdpm::bench {

// Squared distance from p to triangle abc (Ericson, Real-Time Collision
// Detection, 5.1.5).
double PointTriangle2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Triangles as consecutive corner triples, bucketed into cubic cells.
class TriangleGrid {
 public:
  // `corners` must outlive the grid; `lo` is a corner of the region and
  // `cell` the cell size.
  TriangleGrid(const std::vector<Vec3>& corners, const Vec3& lo, double cell);
  // Fitted to the corners' bounding box, with about two cells per triangle
  // along each side's cube root (at least 8 across).
  static TriangleGrid Fitted(const std::vector<Vec3>& corners);
  // Squared distance from p to the nearest triangle.
  double Nearest2(const Vec3& p) const;

 private:
  int Cell(double v, int k) const;
  static uint64_t Key(int x, int y, int z);
  const std::vector<Vec3>& corners_;
  Vec3 lo_;
  double cell_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

}  // namespace vdpm::bench
