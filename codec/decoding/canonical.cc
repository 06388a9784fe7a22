#include "codec/decoding/canonical.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <vector>

namespace vdpm {

std::string CanonicalHash(const DecodedMesh& mesh) {
  // One record per face: leaf (then its material, when materials are
  // output), then the three corners, each its position's
  // float32 bit patterns followed by its attributes' (normals, colours,
  // texture coordinates; version 2, spec/vdpm-format-v2.md section 22),
  // rotated so the corner sequence is lexicographically smallest (comparing
  // bit patterns as unsigned integers); records sorted, then hashed.
  struct Source {
    const std::vector<float>* values;
    size_t components;
  };
  std::vector<Source> sources{{&mesh.positions, 3}};
  if (!mesh.normals.empty()) sources.push_back({&mesh.normals, 3});
  if (!mesh.colors.empty()) sources.push_back({&mesh.colors, size_t(mesh.color_components)});
  if (!mesh.texcoords.empty()) sources.push_back({&mesh.texcoords, 2});
  size_t width = 0;  // u32 per corner
  for (const Source& src : sources) width += src.components;
  using Record = std::vector<uint32_t>;
  std::vector<Record> records(mesh.face_count());
  std::vector<uint32_t> corner[3];
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      corner[k].clear();
      const size_t v = mesh.indices[3 * f + k];
      for (const Source& src : sources)
        for (size_t j = 0; j < src.components; ++j) {
          uint32_t bits;
          std::memcpy(&bits, &(*src.values)[src.components * v + j], 4);
          corner[k].push_back(bits);
        }
    }
    auto rotated = [&](int r) {
      Record seq;
      for (int k = 0; k < 3; ++k) seq.insert(seq.end(), corner[(r + k) % 3].begin(), corner[(r + k) % 3].end());
      return seq;
    };
    Record best = rotated(0);
    for (int r = 1; r < 3; ++r) best = std::min(best, rotated(r));
    Record& rec = records[f];
    rec.reserve(2 + 3 * width);
    rec.push_back(mesh.face_leaf[f]);
    if (!mesh.face_material.empty()) rec.push_back(mesh.face_material[f]);  // version 2, section 23
    rec.insert(rec.end(), best.begin(), best.end());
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
