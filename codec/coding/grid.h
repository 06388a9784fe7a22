// The one integer quantization grid shared by every chunk of a file
// (spec/vdpm-format.md, "Quantization grid"): q = round((p - origin) / step),
// p' = origin + q * step, each q in [0, 2^bits - 1].
#pragma once

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "bitstream/status.h"
#include "codec/io/mesh.h"

namespace vdpm {

using GridPos = std::array<int32_t, 3>;

struct Grid {
  Vec3 origin{0, 0, 0};
  double step = 1;
  int bits = 12;

  // The grid whose largest bounding-box side spans 2^bits - 1 steps. It may
  // be unable to carry the positions: see CheckForEncoding.
  static Grid Fit(const std::vector<Vec3>& positions, int bits);
  int32_t max_value() const { return (int32_t(1) << bits) - 1; }
  // The nearest grid point, clamped to the grid; NaN goes to 0 (the cast of
  // a NaN or out-of-range double to an integer would be undefined).
  GridPos Quantize(const Vec3& p) const {
    GridPos q;
    for (int k = 0; k < 3; ++k) {
      const double v = std::floor((p[k] - origin[k]) / step + 0.5);
      q[k] = !(v >= 0) ? 0 : v >= max_value() ? max_value() : static_cast<int32_t>(v);
    }
    return q;
  }
  Vec3 Dequantize(const GridPos& q) const {
    return {origin[0] + q[0] * step, origin[1] + q[1] * step, origin[2] + q[2] * step};
  }

  // Decoders output positions as binary32: ok if every grid point
  // origin + q * step (each q in 0 .. 2^bits - 1, the whole grid, not only
  // the points a file uses) is finite and at most FLT_MAX in magnitude.
  // Decoders reject a hierarchy whose grid is not.
  Status CheckDecodesToFloat() const;
  // What the encoder needs of a fitted grid: a step that is a normal double
  // (a bounding box whose side overflows a double gives an infinite step,
  // one too small a step of 0 or a denormal), and CheckDecodesToFloat.
  Status CheckForEncoding() const;
};

namespace grid_internal {
inline std::string Number(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", v);
  return s;
}
}  // namespace grid_internal

inline Status Grid::CheckDecodesToFloat() const {
  for (int k = 0; k < 3; ++k)
    for (const double end : {origin[k], origin[k] + max_value() * step})
      if (!(std::fabs(end) <= FLT_MAX))
        return Status::Error("grid reaches " + grid_internal::Number(end) + ", past the float range of decoded positions (" +
                             grid_internal::Number(FLT_MAX) + ")");
  return Status();
}

inline Status Grid::CheckForEncoding() const {
  if (!std::isfinite(step))
    return Status::Error("coordinates span more than a double can hold: the grid step overflows");
  if (!std::isnormal(step))
    return Status::Error("coordinates span too little for a " + std::to_string(bits) + "-bit grid: its step underflows (to " +
                         grid_internal::Number(step) + ")");
  return CheckDecodesToFloat().Context("coordinates too large");
}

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
