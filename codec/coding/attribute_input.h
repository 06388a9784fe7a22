// The input mesh's attributes as format version 2 keeps them (spec
// section 22): per vertex of the repaired mesh, quantized.
//
// The format's attributes are per vertex. A value per corner (OBJ's vt/vn
// indices, glTF's and PLY's duplicated seam vertices once the repair has
// welded them) is kept exactly where every corner of a vertex agrees after
// quantization; where they disagree (a texture seam, a hard normal edge)
// the vertex keeps the value of its first corner in input face order, and a
// warning names the attribute and counts those vertices. Per-corner values
// (wedges) are a later revision's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/coding/attributes.h"
#include "codec/io/mesh.h"

namespace vdpm {

// Quantization per attribute, Draco-like defaults (`draco_encoder` -qn 10
// -qt 12 for normals and texture coordinates; 8 bits keep 8-bit colours
// exactly).
struct AttributeOptions {
  bool keep = true;  // false: positions only (each attribute named in a warning)
  int normal_bits = 10;
  int color_bits = 8;
  int texcoord_bits = 12;
};

struct PreparedAttributes {
  std::vector<AttributeInfo> info;             // in stream order: normals, colours, texture coordinates
  std::vector<std::vector<int32_t>> values;    // per attribute: `components` integers per repaired vertex
  std::vector<std::string> warnings;
};

// `input` as read, `repaired` what RepairMesh made of it (welds identical
// positions, so a repaired vertex is found by its position). Fails only on
// bits out of range (normals 2 .. 16, the others 1 .. 16).
StatusOr<PreparedAttributes> PrepareAttributes(const Mesh& input, const Mesh& repaired, const AttributeOptions& options);

}  // namespace vdpm
