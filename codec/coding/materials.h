// Materials in format version 2 (spec/vdpm-format-v2.md section 23): the
// hierarchy's material table (glTF's metallic-roughness factors, a name and
// a base colour image per material) and the image chunks (kind 5) holding
// the images as the input had them (PNG, JPEG).
//
// Which face has which material is not here: a file with two or more
// materials carries a material attribute (kind 4, per corner; every corner
// of a face the face's material), coded by the per-corner machinery of
// attributes.h like a texture seam. A file with one material and no
// material attribute gives every face material 0.
#pragma once

#include <cstdint>
#include <vector>

#include "bitstream/byte_io.h"
#include "bitstream/status.h"
#include "codec/io/mesh.h"

namespace vdpm {

// Limits a decoder enforces (spec section 23).
constexpr uint32_t kMaxMaterials = 65536;
constexpr uint32_t kMaxMaterialNameBytes = 1024;
constexpr uint64_t kMinMaterialRecordBytes = 3;  // an empty name, no field but the present byte and the image

struct MaterialTable {
  std::vector<Material> materials;  // base_color_texture indexes the image chunks
  uint32_t image_count = 0;
};

// Writes the table (material_count, image_count, then the records). The
// materials must be valid as ReadMaterialTable checks them (the encoder
// clamps input factors into range first: SanitizeMaterial).
void WriteMaterialTable(const MaterialTable& table, ByteWriter& out);
// Reads and validates every field (spec section 23), bounding the counts by
// the bytes left before allocating.
StatusOr<MaterialTable> ReadMaterialTable(ByteReader& in);

// An input material made valid for the table, with a warning per field
// changed (factors outside 0 .. 1 or not numbers, an alpha cutoff below 0,
// an unknown alpha mode, a name longer than 1024 bytes, a texture index
// past `image_count`). Returns the number of warnings appended.
size_t SanitizeMaterial(Material* m, uint32_t image_count, std::vector<std::string>* warnings);

// An image chunk's payload: the media type, then the image's bytes.
std::vector<uint8_t> WriteImageChunk(const MeshTexture& image);
// Fails on a media type that is not "image/png" or "image/jpeg" or a
// truncated one; the image bytes themselves are not checked.
StatusOr<MeshTexture> ReadImageChunk(const uint8_t* data, size_t size);

}  // namespace vdpm
