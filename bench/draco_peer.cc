#include "draco_peer.h"

#include <array>
#include <map>

#include "draco/compression/encode.h"
#include "draco/mesh/mesh.h"

std::vector<char> DracoEncodeMesh(const vdpm::Mesh& m, int level, int qbits) {
  draco::Mesh dm;
  dm.set_num_points(static_cast<uint32_t>(m.positions.size()));
  draco::GeometryAttribute pos;
  pos.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 12, 0);
  int id = dm.AddAttribute(pos, true, static_cast<uint32_t>(m.positions.size()));
  for (uint32_t i = 0; i < m.positions.size(); ++i) {
    float p[3] = {float(m.positions[i][0]), float(m.positions[i][1]), float(m.positions[i][2])};
    dm.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(i), p);
  }
  for (const vdpm::Triangle& t : m.triangles)
    dm.AddFace({draco::PointIndex(t[0]), draco::PointIndex(t[1]), draco::PointIndex(t[2])});
  draco::Encoder enc;
  enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  enc.SetSpeedOptions(10 - level, 10 - level);
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, qbits);
  draco::EncoderBuffer buf;
  if (!enc.EncodeMeshToBuffer(dm, &buf).ok()) return {};
  return std::vector<char>(buf.data(), buf.data() + buf.size());
}

std::vector<char> DracoEncodeMeshWithAttributes(const vdpm::Mesh& m, int level, int qbits) {
  // Points: each corner's (vertex, value index of each attribute present).
  const vdpm::MeshAttribute* attributes[3] = {&m.normals, &m.colors, &m.texcoords};
  std::map<std::array<uint32_t, 4>, uint32_t> point_of;
  std::vector<std::array<uint32_t, 4>> points;
  std::vector<uint32_t> corner_point(3 * m.triangles.size());
  for (size_t f = 0; f < m.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      std::array<uint32_t, 4> key = {m.triangles[f][k], 0, 0, 0};
      for (int a = 0; a < 3; ++a)
        if (attributes[a]->present()) key[1 + a] = attributes[a]->ValueIndex(m.triangles, f, k);
      auto [it, inserted] = point_of.emplace(key, static_cast<uint32_t>(points.size()));
      if (inserted) points.push_back(key);
      corner_point[3 * f + k] = it->second;
    }
  draco::Mesh dm;
  dm.set_num_points(static_cast<uint32_t>(points.size()));
  auto add = [&](draco::GeometryAttribute::Type type, int components, auto&& value_of) {
    draco::GeometryAttribute g;
    g.Init(type, nullptr, components, draco::DT_FLOAT32, false, 4 * components, 0);
    const int id = dm.AddAttribute(g, true, static_cast<uint32_t>(points.size()));
    float v[4];
    for (uint32_t p = 0; p < points.size(); ++p) {
      value_of(points[p], v);
      dm.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(p), v);
    }
  };
  add(draco::GeometryAttribute::POSITION, 3, [&](const std::array<uint32_t, 4>& key, float* v) {
    for (int c = 0; c < 3; ++c) v[c] = float(m.positions[key[0]][c]);
  });
  const draco::GeometryAttribute::Type types[3] = {draco::GeometryAttribute::NORMAL, draco::GeometryAttribute::COLOR,
                                                   draco::GeometryAttribute::TEX_COORD};
  for (int a = 0; a < 3; ++a) {
    if (!attributes[a]->present()) continue;
    add(types[a], attributes[a]->components, [&](const std::array<uint32_t, 4>& key, float* v) {
      const float* value = attributes[a]->Value(key[1 + a]);
      for (int c = 0; c < attributes[a]->components; ++c) v[c] = value[c];
    });
  }
  for (size_t f = 0; f < m.triangles.size(); ++f)
    dm.AddFace({draco::PointIndex(corner_point[3 * f]), draco::PointIndex(corner_point[3 * f + 1]),
                draco::PointIndex(corner_point[3 * f + 2])});
  // As Draco's own readers leave a mesh for draco_encoder: equal values and
  // equal points merged, so copies of a vertex at one position share it.
  dm.DeduplicateAttributeValues();
  dm.DeduplicatePointIds();
  draco::Encoder enc;
  enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  enc.SetSpeedOptions(10 - level, 10 - level);
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, qbits);
  enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 10);
  enc.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, 12);
  enc.SetAttributeQuantization(draco::GeometryAttribute::COLOR, 8);
  draco::EncoderBuffer buf;
  if (!enc.EncodeMeshToBuffer(dm, &buf).ok()) return {};
  return std::vector<char>(buf.data(), buf.data() + buf.size());
}
