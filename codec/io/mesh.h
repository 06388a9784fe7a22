// The triangle mesh the encoder reads and the decoder writes.
//
// Positions and triangles are the mesh; everything else is optional and
// empty unless a reader found it. Code that only knows positions and
// triangles keeps working: the attributes are ignored, never required.
//
// Attribute layout (normals, colours, texture coordinates):
//  * absent:     values empty.
//  * per vertex: corners empty; `values` holds one value per vertex
//                (values.size() == components * positions.size()), value i
//                belonging to vertex i.
//  * per corner  (wedges): corners.size() == 3 * triangles.size(); corner k
//                of triangle f takes value corners[3 * f + k]. One vertex
//                can so carry several values (a texture seam, a hard normal
//                edge) without being split into several vertices; corners
//                sharing a value share its index. `values` holds any number
//                of values, each referred to by index.
// Value i occupies values[components * i, components * (i + 1)).
//
// Conventions: normals as read (not renormalized); colours linear in 0..1
// (8- and 16-bit inputs divided by 255 or 65535), RGB or RGBA; texture
// coordinates (u, v) with v pointing up, as OBJ and PLY store them (glTF's
// v points down: its readers and writers convert, v' = 1 - v).
//
// Materials: face_material is empty (no materials) or holds one index per
// triangle into `materials`. Textures a material refers to are kept encoded
// (PNG, JPEG, as the input had them) in `textures`.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vdpm {

using Vec3 = std::array<double, 3>;
using Triangle = std::array<uint32_t, 3>;

struct MeshAttribute {
  int components = 0;           // 3 normals, 3 or 4 colours, 2 texture coordinates; 0 when absent
  std::vector<float> values;    // components floats per value
  std::vector<uint32_t> corners;  // empty: per vertex; else one value index per corner (3f + k)

  bool present() const { return !values.empty(); }
  bool per_corner() const { return !corners.empty(); }
  size_t value_count() const { return components ? values.size() / components : 0; }
  // The index of the value of corner k of triangle f (per vertex: the vertex id).
  uint32_t ValueIndex(const std::vector<Triangle>& triangles, size_t f, int k) const {
    return per_corner() ? corners[3 * f + k] : triangles[f][k];
  }
  const float* Value(uint32_t index) const { return values.data() + static_cast<size_t>(components) * index; }
};

// An encoded image (PNG, JPEG, ...) a material uses, kept as the input had it.
struct MeshTexture {
  std::string mime_type;  // "image/png", "image/jpeg", ...
  std::vector<uint8_t> encoded;
};

// What a material keeps from its input: glTF's metallic-roughness model (an
// OBJ `usemtl` gives a material with only its name).
struct Material {
  std::string name;
  std::array<float, 4> base_color{1, 1, 1, 1};
  float metallic = 1, roughness = 1;  // glTF's defaults
  std::array<float, 3> emissive{0, 0, 0};
  bool double_sided = false;
  std::string alpha_mode = "OPAQUE";  // OPAQUE, MASK or BLEND
  float alpha_cutoff = 0.5f;
  int base_color_texture = -1;  // index into Mesh::textures, or -1
};

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;

  // Default member initializers keep `Mesh{positions, triangles}` free of
  // missing-initializer warnings.
  MeshAttribute normals = {};    // 3 components
  MeshAttribute colors = {};     // 3 (RGB) or 4 (RGBA) components
  MeshAttribute texcoords = {};  // 2 components (u, v)
  std::vector<uint32_t> face_material = {};  // empty, or one index into materials per triangle
  std::vector<Material> materials = {};
  std::vector<MeshTexture> textures = {};

  bool has_attributes() const {
    return normals.present() || colors.present() || texcoords.present() || !face_material.empty();
  }
};

// A view of vertex ids held elsewhere, for range-for (valid while its
// owner is unchanged).
struct VertexRange {
  const uint32_t *first, *last;
  const uint32_t* begin() const { return first; }
  const uint32_t* end() const { return last; }
};

}  // namespace vdpm
