// The one integer quantization grid shared by every chunk of a file
// (spec/vdpm-format.md, "Quantization grid"): q = round((p - origin) / step),
// p' = origin + q * step, each q in [0, 2^bits - 1].
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "codec/mesh.h"

namespace vdpm {

using GridPos = std::array<int32_t, 3>;

struct Grid {
  Vec3 origin{0, 0, 0};
  double step = 1;
  int bits = 12;

  // The grid whose largest bounding-box side spans 2^bits - 1 steps.
  static Grid Fit(const std::vector<Vec3>& positions, int bits);
  int32_t max_value() const { return (int32_t(1) << bits) - 1; }
  GridPos Quantize(const Vec3& p) const {
    GridPos q;
    for (int k = 0; k < 3; ++k) {
      double v = std::floor((p[k] - origin[k]) / step + 0.5);
      q[k] = static_cast<int32_t>(std::min<double>(std::max<double>(v, 0), max_value()));
    }
    return q;
  }
  Vec3 Dequantize(const GridPos& q) const {
    return {origin[0] + q[0] * step, origin[1] + q[1] * step, origin[2] + q[2] * step};
  }
};

inline Grid Grid::Fit(const std::vector<Vec3>& positions, int bits) {
  Grid g;
  g.bits = bits;
  Vec3 lo = positions.empty() ? Vec3{0, 0, 0} : positions[0], hi = lo;
  for (const Vec3& p : positions)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  g.origin = lo;
  g.step = extent > 0 ? extent / g.max_value() : 1.0;
  return g;
}

}  // namespace vdpm
