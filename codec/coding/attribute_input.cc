#include "codec/coding/attribute_input.h"

#include <map>
#include <unordered_map>

namespace vdpm {
namespace {

struct PositionHash {
  size_t operator()(const Vec3& p) const {
    std::hash<double> h;
    return h(p[0]) * 73856093u ^ h(p[1]) * 19349663u ^ h(p[2]) * 83492791u;
  }
};

}  // namespace

StatusOr<PreparedAttributes> PrepareAttributes(const Mesh& input, const Mesh& repaired, const AttributeOptions& options) {
  PreparedAttributes out;
  struct Source {
    const MeshAttribute* attribute;
    AttributeInfo info;
  };
  std::vector<Source> sources;
  auto check_bits = [](const char* flag, int bits, int lowest) -> Status {
    if (bits < lowest || bits > kMaxAttributeBits)
      return Status::Error(std::string(flag) + " must be between " + std::to_string(lowest) + " and 16");
    return Status();
  };
  VDPM_RETURN_IF_ERROR(check_bits("--qnormal", options.normal_bits, 2));
  VDPM_RETURN_IF_ERROR(check_bits("--qcolor", options.color_bits, 1));
  VDPM_RETURN_IF_ERROR(check_bits("--qtex", options.texcoord_bits, 1));
  if (!options.keep) return out;
  if (input.normals.present()) {
    AttributeInfo info;
    info.kind = AttributeKind::kNormal;
    info.components = 2;
    info.bits = static_cast<uint8_t>(options.normal_bits);
    sources.push_back({&input.normals, info});
  }
  if (input.colors.present()) {
    AttributeInfo info;
    info.kind = AttributeKind::kColor;
    info.components = static_cast<uint8_t>(input.colors.components);
    info.bits = static_cast<uint8_t>(options.color_bits);
    sources.push_back({&input.colors, info});
  }
  if (input.texcoords.present())
    sources.push_back({&input.texcoords, FitTexCoords(input.texcoords.values, options.texcoord_bits)});
  if (!input.face_material.empty())
    out.warnings.push_back("materials dropped: the format does not code them yet (per-face material indices)");
  if (sources.empty()) return out;

  // The repaired vertex of each input position (the repair welds equal
  // positions; copies of a split pinched vertex share one, and any of them
  // takes the value).
  std::unordered_map<Vec3, uint32_t, PositionHash> vertex_at;
  vertex_at.reserve(repaired.positions.size());
  for (uint32_t v = 0; v < repaired.positions.size(); ++v) vertex_at.emplace(repaired.positions[v], v);

  for (const Source& src : sources) {
    const AttributeInfo& info = src.info;
    const size_t c = info.components;
    std::vector<int32_t> values(c * repaired.positions.size(), 0);
    std::vector<uint8_t> state(repaired.positions.size(), 0);  // 0 unset, 1 set, 2 set and disagreed
    int32_t q[4];
    for (size_t f = 0; f < input.triangles.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        auto it = vertex_at.find(input.positions[input.triangles[f][k]]);
        if (it == vertex_at.end()) continue;  // a face the repair dropped
        const uint32_t v = it->second;
        QuantizeAttribute(info, src.attribute->Value(src.attribute->ValueIndex(input.triangles, f, k)), q);
        if (state[v] == 0) {
          for (size_t i = 0; i < c; ++i) values[c * v + i] = q[i];
          state[v] = 1;
        } else if (state[v] == 1) {
          for (size_t i = 0; i < c; ++i)
            if (values[c * v + i] != q[i]) state[v] = 2;
        }
      }
    size_t disagreeing = 0;
    for (uint8_t s : state) disagreeing += s == 2;
    if (disagreeing)
      out.warnings.push_back(std::string(info.name()) + ": " + std::to_string(disagreeing) +
                             " vertices carry several values (texture seams or hard edges); each keeps the value of "
                             "its first corner: per-corner values are not coded yet");
    out.info.push_back(info);
    out.values.push_back(std::move(values));
  }
  return out;
}

}  // namespace vdpm
