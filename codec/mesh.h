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

// A view of vertex ids held elsewhere, for range-for (valid while its
// owner is unchanged).
struct VertexRange {
  const uint32_t *first, *last;
  const uint32_t* begin() const { return first; }
  const uint32_t* end() const { return last; }
};

}  // namespace vdpm
