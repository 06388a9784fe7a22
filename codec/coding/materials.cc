#include "codec/coding/materials.h"

#include <cmath>
#include <string>

namespace vdpm {

namespace {

// A material record's `present` byte (spec section 23): which fields
// follow (the others are glTF's defaults), double-sidedness and the alpha
// mode.
constexpr uint8_t kBaseColor = 1, kMetallic = 2, kRoughness = 4, kEmissive = 8, kAlphaCutoff = 16, kDoubleSided = 32;
constexpr int kAlphaModeShift = 6;
constexpr uint8_t kAlphaModeMask = 3 << kAlphaModeShift;
const char* const kAlphaModes[] = {"OPAQUE", "MASK", "BLEND"};
constexpr uint8_t kAlphaModeCount = 3;

int AlphaModeValue(const std::string& mode) {
  for (int i = 0; i < kAlphaModeCount; ++i)
    if (mode == kAlphaModes[i]) return i;
  return -1;
}

bool UnitFactor(float f) { return f >= 0 && f <= 1; }  // false for NaN

}  // namespace

void WriteMaterialTable(const MaterialTable& table, ByteWriter& out) {
  const Material defaults;
  out.Varint(table.materials.size());
  out.Varint(table.image_count);
  for (const Material& m : table.materials) {
    out.Varint(m.name.size());
    out.Bytes(m.name.data(), m.name.size());
    const int mode = AlphaModeValue(m.alpha_mode);
    const uint8_t present = (m.base_color != defaults.base_color ? kBaseColor : 0) |
                            (m.metallic != defaults.metallic ? kMetallic : 0) |
                            (m.roughness != defaults.roughness ? kRoughness : 0) |
                            (m.emissive != defaults.emissive ? kEmissive : 0) |
                            (m.alpha_cutoff != defaults.alpha_cutoff ? kAlphaCutoff : 0) |
                            (m.double_sided ? kDoubleSided : 0) | ((mode < 0 ? 0 : mode) << kAlphaModeShift);
    out.U8(present);
    if (present & kBaseColor)
      for (float c : m.base_color) out.F32(c);
    if (present & kMetallic) out.F32(m.metallic);
    if (present & kRoughness) out.F32(m.roughness);
    if (present & kEmissive)
      for (float c : m.emissive) out.F32(c);
    if (present & kAlphaCutoff) out.F32(m.alpha_cutoff);
    out.Varint(m.base_color_texture < 0 ? 0 : uint64_t(m.base_color_texture) + 1);
  }
}

StatusOr<MaterialTable> ReadMaterialTable(ByteReader& in) {
  MaterialTable table;
  const uint64_t count = in.VarintAtMost(kMaxMaterials, "material_count");
  const uint64_t images = in.VarintAtMost(kMaxMaterials, "image_count");
  if (!in.ok()) return Status::Error(in.error());
  if (count == 0) return Status::Error("material table with no materials");
  if (images > count) return Status::Error("more images (" + std::to_string(images) + ") than materials");
  if (count * kMinMaterialRecordBytes > in.remaining()) return Status::Error("truncated material records");
  table.image_count = static_cast<uint32_t>(images);
  table.materials.resize(count);
  for (uint64_t i = 0; i < count; ++i) {
    Material& m = table.materials[i];  // glTF's defaults where a field is absent
    const std::string which = "material " + std::to_string(i);
    const uint64_t name_length = in.VarintAtMost(kMaxMaterialNameBytes, "material name_length");
    if (!in.ok()) return Status::Error(in.error());
    const uint8_t* name = in.Bytes(static_cast<size_t>(name_length));
    if (!in.ok()) return Status::Error(in.error());
    m.name.assign(reinterpret_cast<const char*>(name), static_cast<size_t>(name_length));
    const uint8_t present = in.U8();
    if (present & kBaseColor)
      for (float& c : m.base_color) c = in.F32();
    if (present & kMetallic) m.metallic = in.F32();
    if (present & kRoughness) m.roughness = in.F32();
    if (present & kEmissive)
      for (float& c : m.emissive) c = in.F32();
    if (present & kAlphaCutoff) m.alpha_cutoff = in.F32();
    const uint64_t image = in.VarintAtMost(kMaxMaterials, "base_color_image");
    if (!in.ok()) return Status::Error(in.error());
    bool factors = UnitFactor(m.metallic) && UnitFactor(m.roughness);
    for (float c : m.base_color) factors = factors && UnitFactor(c);
    for (float c : m.emissive) factors = factors && UnitFactor(c);
    if (!factors) return Status::Error(which + ": a colour or factor outside 0 .. 1");
    if (!(m.alpha_cutoff >= 0) || !std::isfinite(m.alpha_cutoff))
      return Status::Error(which + ": alpha_cutoff not finite and at least 0");
    const uint8_t mode = (present & kAlphaModeMask) >> kAlphaModeShift;
    if (mode >= kAlphaModeCount) return Status::Error(which + ": alpha mode 3");
    m.double_sided = (present & kDoubleSided) != 0;
    m.alpha_mode = kAlphaModes[mode];
    if (image > images)
      return Status::Error(which + ": base_color_image " + std::to_string(image) + " past the " +
                           std::to_string(images) + " images");
    m.base_color_texture = static_cast<int>(image) - 1;
  }
  return table;
}

size_t SanitizeMaterial(Material* m, uint32_t image_count, std::vector<std::string>* warnings) {
  const size_t before = warnings->size();
  const std::string which = "material '" + m->name + "'";
  auto unit = [&](float* f, const char* what) {
    if (UnitFactor(*f)) return;
    const float fixed = std::isnan(*f) ? (std::string(what) == "emissive" ? 0.0f : 1.0f) : (*f < 0 ? 0.0f : 1.0f);
    warnings->push_back(which + ": " + what + " " + std::to_string(*f) + " outside 0 .. 1, kept as " + std::to_string(fixed));
    *f = fixed;
  };
  for (float& c : m->base_color) unit(&c, "base colour");
  unit(&m->metallic, "metallic");
  unit(&m->roughness, "roughness");
  for (float& c : m->emissive) unit(&c, "emissive");
  if (!(m->alpha_cutoff >= 0) || !std::isfinite(m->alpha_cutoff)) {
    warnings->push_back(which + ": alpha cutoff " + std::to_string(m->alpha_cutoff) + " kept as 0.5");
    m->alpha_cutoff = 0.5f;
  }
  if (AlphaModeValue(m->alpha_mode) < 0) {
    warnings->push_back(which + ": alpha mode '" + m->alpha_mode + "' kept as OPAQUE");
    m->alpha_mode = "OPAQUE";
  }
  if (m->name.size() > kMaxMaterialNameBytes) {
    warnings->push_back(which.substr(0, 40) + "...: name cut to 1024 bytes");
    m->name.resize(kMaxMaterialNameBytes);
  }
  if (m->base_color_texture >= 0 && uint32_t(m->base_color_texture) >= image_count) {
    warnings->push_back(which + ": base colour texture " + std::to_string(m->base_color_texture) + " does not exist, left out");
    m->base_color_texture = -1;
  }
  return warnings->size() - before;
}

namespace {
const char* const kImageTypes[] = {"image/png", "image/jpeg"};
}

std::vector<uint8_t> WriteImageChunk(const MeshTexture& image) {
  ByteWriter out;
  out.Varint(image.mime_type.size());
  out.Bytes(image.mime_type.data(), image.mime_type.size());
  out.Bytes(image.encoded);
  return out.Take();
}

StatusOr<MeshTexture> ReadImageChunk(const uint8_t* data, size_t size) {
  ByteReader in(data, size);
  const uint64_t length = in.VarintAtMost(32, "media type length");
  const uint8_t* type = in.ok() ? in.Bytes(static_cast<size_t>(length)) : nullptr;
  if (!in.ok()) return Status::Error("image chunk: " + in.error());
  MeshTexture image;
  image.mime_type.assign(reinterpret_cast<const char*>(type), static_cast<size_t>(length));
  bool known = false;
  for (const char* t : kImageTypes) known = known || image.mime_type == t;
  if (!known) return Status::Error("image chunk: media type '" + image.mime_type + "' is not image/png or image/jpeg");
  const size_t n = in.remaining();
  const uint8_t* bytes = in.Bytes(n);
  if (n > 0) image.encoded.assign(bytes, bytes + n);
  return image;
}

}  // namespace vdpm
