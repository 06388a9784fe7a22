#include "codec/coding/residual_frame.h"

#include <algorithm>
#include <cstdlib>

namespace vdpm {
namespace {
// floor(p / q) for q > 0, without a branch on the sign (the remainder is
// negative exactly when p is and q does not divide it).
int64_t FloorDiv(int64_t p, int64_t q) { return p / q - (p % q < 0); }

// floor(p / 2^shift), shift < 63.
int64_t FloorShift(int64_t p, int shift) {
  static_assert((int64_t(-3) >> 1) == -2, "needs an arithmetic right shift");
  return p >> shift;
}

// The number of bits of x >= 0 (0 for 0).
int BitLength(uint64_t x) {
#if defined(__GNUC__)
  return x == 0 ? 0 : 64 - __builtin_clzll(x);
#else
  int bits = 0;
  for (; x != 0; x >>= 1) ++bits;
  return bits;
#endif
}
}  // namespace

ResidualFrame ResidualFrame::FromRing(const std::vector<GridPos>& positions, const std::vector<uint32_t>& ring) {
  ResidualFrame f;
  if (ring.size() < 3 || ring.size() > kMaxRing) return f;
  // Newell's normal of the closed polygon, relative to its first point o:
  // summed over the edges it is the sum of the cross products u_i x u_(i+1)
  // (u = p - o), in which the two edges at o vanish. With coordinates below
  // 2^23 each term is below 2^47 in magnitude, so kMaxRing terms fit.
  const GridPos& o = positions[ring[0]];
  int64_t n[3] = {0, 0, 0};
  const GridPos* p = &positions[ring[1]];
  int64_t ux = int64_t((*p)[0]) - o[0], uy = int64_t((*p)[1]) - o[1], uz = int64_t((*p)[2]) - o[2];
  for (size_t i = 2; i < ring.size(); ++i) {
    p = &positions[ring[i]];
    const int64_t vx = int64_t((*p)[0]) - o[0], vy = int64_t((*p)[1]) - o[1], vz = int64_t((*p)[2]) - o[2];
    n[0] += uy * vz - uz * vy;
    n[1] += uz * vx - ux * vz;
    n[2] += ux * vy - uy * vx;
    ux = vx, uy = vy, uz = vz;
  }
  int d = 0;
  for (int k = 1; k < 3; ++k)
    if (std::llabs(n[k]) > std::llabs(n[d])) d = k;
  // Scale below 2^24 (floor division by a power of two), so that the shear's
  // products stay far inside 64 bits.
  // t = 2^shift is the smallest power of two with |n[d]| / t < 2^24.
  const int shift = std::max(0, BitLength(static_cast<uint64_t>(std::llabs(n[d]))) - 24);
  f.d = d;
  f.a = d == 0 ? 1 : 0;
  f.b = d == 2 ? 1 : 2;
  f.na = FloorShift(n[f.a], shift);
  f.nb = FloorShift(n[f.b], shift);
  f.nd = FloorShift(n[d], shift);
  return f;
}

int64_t ResidualFrame::Shear(int64_t ra, int64_t rb) const {
  if (nd == 0) return 0;
  // round(num / nd), halves up: floor((2 num + nd) / (2 nd)) with nd > 0.
  int64_t num = na * ra + nb * rb, den = nd;
  if (den < 0) num = -num, den = -den;
  return FloorDiv(2 * num + den, 2 * den);
}

std::array<int64_t, 3> ResidualFrame::ToCoded(const std::array<int64_t, 3>& r) const {
  return {r[a], r[b], r[d] + Shear(r[a], r[b])};
}

std::array<int64_t, 3> ResidualFrame::FromCoded(const std::array<int64_t, 3>& c) const {
  std::array<int64_t, 3> r;
  r[a] = c[0];
  r[b] = c[1];
  r[d] = c[2] - Shear(c[0], c[1]);
  return r;
}

}  // namespace vdpm
