// The input mesh's attributes as format version 2 keeps them (spec
// section 22), quantized, on the repaired mesh.
//
// An attribute whose corners agree at every vertex after quantization is
// kept per vertex (domain 0). One whose corners disagree somewhere (OBJ's
// vt/vn indices at a texture seam or a hard edge, glTF's and PLY's
// duplicated seam vertices once the repair has welded them) is kept per
// corner (domain 1, wedges), every corner's value exactly -- unless the
// options ask for per-vertex values, when such a vertex keeps the value of
// its first corner in input face order, and a warning counts them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/coding/attributes.h"
#include "codec/coding/materials.h"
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
  bool per_corner = true;  // false: one value per vertex even at seams (a warning counts them)
  bool materials = true;   // false: no material table (a warning names the materials dropped)
};

struct PreparedAttributes {
  std::vector<AttributeInfo> info;  // in stream order: normals, colours, texture coordinates
  // Per attribute: domain 0, `components` integers per repaired vertex;
  // domain 1, a table of distinct values (`components` integers each) that
  // corner_ids index.
  std::vector<std::vector<int32_t>> values;
  // Per attribute: empty for domain 0; for domain 1 the value of each
  // corner 3 f + k of the repaired mesh, as an index into `values`.
  std::vector<std::vector<uint32_t>> corner_ids;
  // The materials the faces use (in input order; unused ones left out),
  // their images (the used ones, renumbered), and, with two or more, a
  // material attribute (kind 4, per corner) last in `info`.
  MaterialTable materials;
  std::vector<MeshTexture> images;
  std::vector<std::string> warnings;
};

// Materials: an input with materials keeps those its faces use, each made
// valid for the format (SanitizeMaterial, with warnings); a face without
// one (an index past the input's materials) gets a default material.
// `input` as read, `repaired` what RepairMesh made of it (welds identical
// positions, so a repaired vertex is found by its position) and
// `source_face` its input face of each repaired face. Fails only on bits
// out of range (normals 2 .. 16, the others 1 .. 16).
StatusOr<PreparedAttributes> PrepareAttributes(const Mesh& input, const Mesh& repaired,
                                               const std::vector<uint32_t>& source_face, const AttributeOptions& options);

}  // namespace vdpm
