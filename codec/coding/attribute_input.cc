#include "codec/coding/attribute_input.h"

#include <algorithm>
#include <map>
#include <string>

namespace vdpm {

StatusOr<PreparedAttributes> PrepareAttributes(const Mesh& input, const Mesh& repaired,
                                               const std::vector<uint32_t>& source_face, const AttributeOptions& options) {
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
  // Materials: the used ones, in input order, then (for faces naming none)
  // a default one; a material attribute when faces differ.
  MeshAttribute material_source;
  if ((!input.materials.empty() || !input.face_material.empty()) && !options.materials) {
    out.warnings.push_back(std::to_string(std::max<size_t>(input.materials.size(), 1)) +
                           " materials dropped, as asked (--no-materials)");
  } else if (!input.materials.empty() || !input.face_material.empty()) {
    const size_t input_materials = input.materials.size();
    std::vector<uint32_t> face_input(input.triangles.size(), 0);  // input face -> input material (input_materials: none)
    for (size_t f = 0; f < face_input.size(); ++f)
      face_input[f] = input.face_material.empty() ? 0
                      : input.face_material[f] < input_materials ? input.face_material[f]
                                                                 : static_cast<uint32_t>(input_materials);
    if (input_materials == 0) face_input.assign(face_input.size(), 0);
    std::vector<uint32_t> renumbered(input_materials + 1, UINT32_MAX);
    std::vector<uint8_t> used(input_materials + 1, 0);
    for (uint32_t m : face_input) used[m] = 1;
    std::vector<int> image_of(input.textures.size(), -1);
    for (uint32_t m = 0; m <= input_materials; ++m) {
      if (!used[m]) continue;
      renumbered[m] = static_cast<uint32_t>(out.materials.materials.size());
      Material material = m < input_materials ? input.materials[m] : Material{};
      if (m == input_materials) material.name = "default";
      const int t = material.base_color_texture;
      material.base_color_texture = -1;
      if (t >= 0 && size_t(t) < input.textures.size()) {
        const MeshTexture& image = input.textures[t];
        if (image.mime_type != "image/png" && image.mime_type != "image/jpeg") {
          out.warnings.push_back("material '" + material.name + "': texture of type '" + image.mime_type +
                                 "' dropped (the format keeps PNG and JPEG)");
        } else {
          if (image_of[t] < 0) {
            image_of[t] = static_cast<int>(out.images.size());
            out.images.push_back(image);
          }
          material.base_color_texture = image_of[t];
        }
      }
      SanitizeMaterial(&material, static_cast<uint32_t>(out.images.size()), &out.warnings);
      out.materials.materials.push_back(std::move(material));
    }
    out.materials.image_count = static_cast<uint32_t>(out.images.size());
    if (out.materials.materials.size() > kMaxMaterials) return Status::Error("more than 65536 materials");
    if (out.materials.materials.size() >= 2) {
      AttributeInfo info;
      info.kind = AttributeKind::kMaterial;
      info.components = 1;
      info.domain = 1;
      info.material_count = static_cast<uint32_t>(out.materials.materials.size());
      info.bits = 1;
      while ((uint64_t(1) << info.bits) < info.material_count) ++info.bits;
      material_source.components = 1;
      for (uint32_t m = 0; m < info.material_count; ++m) material_source.values.push_back(static_cast<float>(m));
      material_source.corners.resize(3 * input.triangles.size());
      for (size_t f = 0; f < face_input.size(); ++f)
        for (int k = 0; k < 3; ++k) material_source.corners[3 * f + k] = renumbered[face_input[f]];
      sources.push_back({&material_source, info});
    }
  }
  if (sources.empty()) return out;

  for (const Source& src : sources) {
    AttributeInfo info = src.info;
    const size_t c = info.components;
    // Every repaired corner's quantized value: a repaired face is its input
    // face (flipped, perhaps), its corners found by position.
    const size_t corners = 3 * repaired.triangles.size();
    std::vector<int32_t> corner_value(c * corners, 0);
    for (size_t f = 0; f < repaired.triangles.size(); ++f) {
      const uint32_t input_face = f < source_face.size() ? source_face[f] : static_cast<uint32_t>(f);
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = repaired.positions[repaired.triangles[f][k]];
        int from = 0;
        for (int j = 0; j < 3; ++j)
          if (input.positions[input.triangles[input_face][j]] == p) from = j;
        QuantizeAttribute(info, src.attribute->Value(src.attribute->ValueIndex(input.triangles, input_face, from)),
                          &corner_value[c * (3 * f + k)]);
      }
    }
    // Per vertex, where every corner of each vertex agrees (or as asked).
    std::vector<int32_t> values(c * repaired.positions.size(), 0);
    std::vector<uint8_t> state(repaired.positions.size(), 0);  // 0 unset, 1 set, 2 set and disagreed
    for (size_t corner = 0; corner < corners; ++corner) {
      const uint32_t v = repaired.triangles[corner / 3][corner % 3];
      const int32_t* q = &corner_value[c * corner];
      if (state[v] == 0) {
        std::copy_n(q, c, &values[c * v]);
        state[v] = 1;
      } else if (state[v] == 1 && !std::equal(q, q + c, &values[c * v])) {
        state[v] = 2;
      }
    }
    size_t disagreeing = 0;
    for (uint8_t st : state) disagreeing += st == 2;
    std::vector<uint32_t> ids;
    // A material is always per corner (every corner its face's).
    const bool per_face = info.kind == AttributeKind::kMaterial;
    if ((disagreeing && options.per_corner) || per_face) {
      // Per corner: a table of the distinct values, each corner its index.
      info.domain = 1;
      std::map<std::vector<int32_t>, uint32_t> id_of;
      values.clear();
      ids.resize(corners);
      for (size_t corner = 0; corner < corners; ++corner) {
        std::vector<int32_t> key(&corner_value[c * corner], &corner_value[c * (corner + 1)]);
        auto [it, inserted] = id_of.emplace(key, static_cast<uint32_t>(id_of.size()));
        if (inserted) values.insert(values.end(), key.begin(), key.end());
        ids[corner] = it->second;
      }
    } else if (disagreeing) {
      out.warnings.push_back(std::string(info.name()) + ": " + std::to_string(disagreeing) +
                             " vertices carry several values (texture seams or hard edges); each keeps the value of "
                             "its first corner, as asked (per-vertex attributes)");
    }
    out.info.push_back(info);
    out.values.push_back(std::move(values));
    out.corner_ids.push_back(std::move(ids));
  }
  return out;
}

}  // namespace vdpm
