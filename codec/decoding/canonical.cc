#include "codec/decoding/canonical.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <vector>

namespace vdpm {

std::string CanonicalHash(const DecodedMesh& mesh) {
  // One record per face: leaf, then the three corners' float32 bit patterns,
  // rotated so the corner sequence is lexicographically smallest (comparing
  // bit patterns as unsigned integers); records sorted, then hashed.
  using Record = std::array<uint32_t, 10>;
  std::vector<Record> records(mesh.face_count());
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    std::array<std::array<uint32_t, 3>, 3> c;
    for (int k = 0; k < 3; ++k)
      std::memcpy(c[k].data(), &mesh.positions[3 * mesh.indices[3 * f + k]], 12);
    int best = 0;
    for (int r = 1; r < 3; ++r) {
      std::array<std::array<uint32_t, 3>, 3> a = {c[r], c[(r + 1) % 3], c[(r + 2) % 3]};
      std::array<std::array<uint32_t, 3>, 3> b = {c[best], c[(best + 1) % 3], c[(best + 2) % 3]};
      if (a < b) best = r;
    }
    Record& rec = records[f];
    rec[0] = mesh.face_leaf[f];
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) rec[1 + 3 * k + j] = c[(best + k) % 3][j];
  }
  std::sort(records.begin(), records.end());
  uint64_t h = 0xcbf29ce484222325ull;
  for (const Record& rec : records)
    for (uint32_t word : rec)
      for (int byte = 0; byte < 4; ++byte) {
        h ^= (word >> (8 * byte)) & 0xFF;
        h *= 0x100000001b3ull;
      }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace vdpm
