// The frame a new vertex's position residual is coded in (spec section 11,
// step 7): from the ring of the new vertex (its neighbours in
// counterclockwise order), the integer Newell normal n picks the dominant
// axis d; the two other axes a < b keep their residual components, and the
// one along d is sheared by them, r_d + round((n_a r_a + n_b r_b) / n_d),
// which is (up to the factor |n| / |n_d|) the residual's distance from the
// ring's plane: the small component. The shear is exactly invertible in
// integers, so the coding stays lossless.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "codec/coding/grid.h"

namespace vdpm {

struct ResidualFrame {
  int d = 0, a = 1, b = 2;      // dominant axis, then the other two in increasing order
  int64_t na = 0, nb = 0, nd = 0;  // the normal's components on a, b, d, scaled below 2^24; nd == 0: no shear

  // From grid positions and the ring (at most kMaxRing vertices are used:
  // a longer ring gets the identity frame, so the sums stay in 64 bits).
  static ResidualFrame FromRing(const std::vector<GridPos>& positions, const std::vector<uint32_t>& ring);
  static constexpr size_t kMaxRing = 32768;

  // residual (x, y, z) -> coded values (r_a, r_b, sheared r_d), and back.
  std::array<int64_t, 3> ToCoded(const std::array<int64_t, 3>& residual) const;
  std::array<int64_t, 3> FromCoded(const std::array<int64_t, 3>& coded) const;

 private:
  int64_t Shear(int64_t ra, int64_t rb) const;
};

}  // namespace vdpm
