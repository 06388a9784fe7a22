#include "surface_distance.h"

#include <algorithm>
#include <cmath>

namespace vdpm::bench {
namespace {

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

double PointTriangle2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 ab = Sub(b, a), ac = Sub(c, a), ap = Sub(p, a);
  double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  auto at = [&](const Vec3& q) { Vec3 d = Sub(p, q); return Dot(d, d); };
  if (d1 <= 0 && d2 <= 0) return at(a);
  Vec3 bp = Sub(p, b);
  double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return at(b);
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    return at({a[0] + v * ab[0], a[1] + v * ab[1], a[2] + v * ab[2]});
  }
  Vec3 cp = Sub(p, c);
  double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return at(c);
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    return at({a[0] + w * ac[0], a[1] + w * ac[1], a[2] + w * ac[2]});
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    Vec3 bc = Sub(c, b);
    return at({b[0] + w * bc[0], b[1] + w * bc[1], b[2] + w * bc[2]});
  }
  double denom = 1 / (va + vb + vc), v = vb * denom, w = vc * denom;
  return at({a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w});
}

TriangleGrid::TriangleGrid(const std::vector<Vec3>& corners, const Vec3& lo, double cell)
    : corners_(corners), lo_(lo), cell_(cell) {
  for (size_t t = 0; t + 2 < corners.size(); t += 3) {
    int a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      double mn = std::min({corners[t][k], corners[t + 1][k], corners[t + 2][k]});
      double mx = std::max({corners[t][k], corners[t + 1][k], corners[t + 2][k]});
      a[k] = Cell(mn, k);
      b[k] = Cell(mx, k);
    }
    for (int x = a[0]; x <= b[0]; ++x)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int z = a[2]; z <= b[2]; ++z) cells_[Key(x, y, z)].push_back(static_cast<uint32_t>(t));
  }
}
TriangleGrid TriangleGrid::Fitted(const std::vector<Vec3>& corners) {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const Vec3& p : corners)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-9});
  return TriangleGrid(corners, lo, extent / std::max(8.0, std::cbrt(double(corners.size() / 3)) * 2));
}

double TriangleGrid::Nearest2(const Vec3& p) const {
  const int c[3] = {Cell(p[0], 0), Cell(p[1], 1), Cell(p[2], 2)};
  double best = INFINITY;
  for (int r = 0; r < 64; ++r) {
    // Shell r: cells at Chebyshev distance r. Stop once no closer cell remains.
    for (int x = -r; x <= r; ++x)
      for (int y = -r; y <= r; ++y)
        for (int z = -r; z <= r; ++z) {
          if (std::max({std::abs(x), std::abs(y), std::abs(z)}) != r) continue;
          auto it = cells_.find(Key(c[0] + x, c[1] + y, c[2] + z));
          if (it == cells_.end()) continue;
          for (uint32_t t : it->second)
            best = std::min(best, PointTriangle2(p, corners_[t], corners_[t + 1], corners_[t + 2]));
        }
    if (best < INFINITY && std::sqrt(best) <= r * cell_) break;
  }
  return best;
}

int TriangleGrid::Cell(double v, int k) const { return static_cast<int>(std::floor((v - lo_[k]) / cell_)); }
uint64_t TriangleGrid::Key(int x, int y, int z) {
  return (uint64_t(uint32_t(x + (1 << 20))) << 42) | (uint64_t(uint32_t(y + (1 << 20))) << 21) | uint32_t(z + (1 << 20));
}
}  // namespace vdpm::bench
