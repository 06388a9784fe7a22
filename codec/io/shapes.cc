#include "codec/io/shapes.h"

#include <cmath>

namespace vdpm::shapes {

Mesh UvSphere(int slices, int stacks) {
  Mesh m;
  m.positions.push_back({0, 0, 1});
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const double theta = M_PI * i / stacks, phi = 2 * M_PI * j / slices;
      m.positions.push_back({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    }
  m.positions.push_back({0, 0, -1});
  const uint32_t south = static_cast<uint32_t>(m.positions.size() - 1);
  auto ring = [&](int i, int j) { return static_cast<uint32_t>(1 + (i - 1) * slices + j % slices); };
  for (int j = 0; j < slices; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  for (int j = 0; j < slices; ++j) m.triangles.push_back({ring(stacks - 1, j), south, ring(stacks - 1, j + 1)});
  return m;
}

Mesh WavyGrid(int n) {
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

Mesh Join(Mesh a, const Mesh& b, double dx) {
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  for (const Vec3& p : b.positions) a.positions.push_back({p[0] + dx, p[1], p[2]});
  for (const Triangle& t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

Mesh Tetrahedron() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}

constexpr double kPi = 3.14159265358979323846;

Mesh SeamedSphere(int slices, int stacks) {
  Mesh m = UvSphere(slices, stacks);
  m.normals.components = 3;
  m.texcoords.components = 2;
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const Triangle& t = m.triangles[f];
    double lon[3], centre[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.positions[t[k]];
      lon[k] = std::atan2(p[1], p[0]);
      for (int i = 0; i < 3; ++i) centre[i] += p[i] / 3;
    }
    // Unwrap: corners more than half a turn from the first move by a turn.
    for (int k = 1; k < 3; ++k) {
      if (lon[k] - lon[0] > kPi) lon[k] -= 2 * kPi;
      if (lon[0] - lon[k] > kPi) lon[k] += 2 * kPi;
    }
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    const Vec3 u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3 n = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double n_len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.positions[t[k]];
      const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      m.texcoords.corners.push_back(static_cast<uint32_t>(m.texcoords.values.size() / 2));
      m.texcoords.values.push_back(float(lon[k] / (2 * kPi)));
      m.texcoords.values.push_back(float(0.5 + 0.5 * p[2] / len));
      m.normals.corners.push_back(static_cast<uint32_t>(m.normals.values.size() / 3));
      const bool flat = centre[2] > 0 && n_len > 0;
      for (int i = 0; i < 3; ++i) m.normals.values.push_back(float(flat ? n[i] / n_len : p[i] / len));
    }
  }
  return m;
}

Mesh BandedSphere(int slices, int stacks) {
  Mesh m = UvSphere(slices, stacks);
  m.materials.resize(3);
  m.materials[0].name = "north";
  m.materials[0].base_color = {1, 0, 0, 1};
  m.materials[1].name = "belt";
  m.materials[1].roughness = 0.25f;
  m.materials[1].base_color_texture = 0;
  m.materials[1].double_sided = true;
  m.materials[2].name = "south";
  m.materials[2].alpha_mode = "MASK";
  m.materials[2].alpha_cutoff = 0.3f;
  m.textures.push_back({"image/png", {0x89, 'P', 'N', 'G', 13, 10, 26, 10, 1, 2, 3}});
  for (const Triangle& t : m.triangles) {
    double z = 0;
    for (uint32_t v : t) z += m.positions[v][2] / 3;
    m.face_material.push_back(z > 0.35 ? 0 : z < -0.35 ? 2 : 1);
  }
  return m;
}

}  // namespace vdpm::shapes
