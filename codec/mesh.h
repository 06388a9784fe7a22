// The triangle mesh the encoder reads and the decoder writes.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace vdpm {

using Vec3 = std::array<double, 3>;
using Triangle = std::array<uint32_t, 3>;

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
};

}  // namespace vdpm
