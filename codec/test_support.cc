#include "codec/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "codec/encoder.h"
#include "codec/mesh_io.h"

namespace vdpm::test {

Mesh UvSphere(int slices, int stacks) {
  Mesh m;
  m.positions.push_back({0, 0, 1});
  for (int i = 1; i < stacks; ++i) {
    double theta = M_PI * i / stacks;
    for (int j = 0; j < slices; ++j) {
      double phi = 2 * M_PI * j / slices;
      m.positions.push_back({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    }
  }
  m.positions.push_back({0, 0, -1});
  const uint32_t south = static_cast<uint32_t>(m.positions.size() - 1);
  auto ring = [&](int i, int j) { return static_cast<uint32_t>(1 + (i - 1) * slices + (j % slices)); };
  for (int j = 0; j < slices; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  for (int j = 0; j < slices; ++j) m.triangles.push_back({ring(stacks - 1, j), south, ring(stacks - 1, j + 1)});
  return m;
}

Mesh Cow() {
  auto mesh = ReadMeshFile(std::string(VDPM_SOURCE_DIR) + "/data/cow.off");
  EXPECT_TRUE(mesh.ok()) << mesh.status().message();
  return mesh.ok() ? mesh.value() : Mesh();
}

Mesh TwoSpheres() {
  Mesh a = UvSphere(12, 8), b = UvSphere(10, 7);
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  for (Vec3 p : b.positions) a.positions.push_back({p[0] + 3, p[1], p[2]});
  for (Triangle t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

Mesh Grid(int n) {
  Mesh m;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.positions.push_back({double(x), double(y), 0.1 * std::sin(x * 0.7) * std::cos(y * 0.5)});
  auto id = [&](int x, int y) { return static_cast<uint32_t>(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      m.triangles.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1)});
      m.triangles.push_back({id(x, y), id(x + 1, y + 1), id(x, y + 1)});
    }
  return m;
}

std::vector<PositionTriangle> CanonicalTriangles(const std::vector<float>& positions,
                                                 const std::vector<uint32_t>& indices) {
  std::vector<PositionTriangle> out;
  for (size_t f = 0; f + 2 < indices.size(); f += 3) {
    PositionTriangle t;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) t[k][c] = positions[3 * indices[f + k] + c];
    // the lexicographically smallest rotation (orientation kept)
    PositionTriangle best = t;
    for (int m = 1; m < 3; ++m) best = std::min(best, PositionTriangle{t[m], t[(m + 1) % 3], t[(m + 2) % 3]});
    out.push_back(best);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<PositionTriangle> CanonicalTriangles(const DecodedMesh& mesh) {
  return CanonicalTriangles(mesh.positions, mesh.indices);
}

EdgeUse CountEdgeUse(const DecodedMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> use;
  for (size_t f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = mesh.indices[3 * f + k], b = mesh.indices[3 * f + (k + 1) % 3];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  EdgeUse e;
  for (const auto& [edge, n] : use) (n == 1 ? e.one : n == 2 ? e.two : e.more)++;
  return e;
}

std::vector<uint8_t> EncodeOrDie(const Mesh& mesh, uint32_t k, uint32_t levels, int qbits) {
  EncodeOptions options;
  options.k = k;
  options.levels = levels;
  options.qbits = qbits;
  EncodeReport report;
  auto bytes = EncodeMesh(mesh, options, &report);
  EXPECT_TRUE(bytes.ok()) << bytes.status().message();
  return bytes.ok() ? bytes.value() : std::vector<uint8_t>();
}

}  // namespace vdpm::test
