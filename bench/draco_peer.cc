#include "draco_peer.h"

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
