// Vertex attributes (normals, colours, texture coordinates) in format
// version 2 (spec/vdpm-format-v2.md, section 22).
//
// Each attribute is quantized to integers once, by the encoder; everything
// the format codes and every decoder computes is those integers, so decoded
// values are exact at the quantization:
//  * normals: octahedral, two components u, v in 0 .. M, M = 2^bits - 2
//    (even, so that the octahedron's centre lines are grid values);
//  * colours: 3 (RGB) or 4 (RGBA) components in 0 .. 2^bits - 1, standing
//    for q / (2^bits - 1);
//  * texture coordinates: 2 components in 0 .. 2^bits - 1, standing for
//    origin[k] + q * range / (2^bits - 1).
// Values are per vertex (domain 0: a vertex split gives its new vertex one
// value) or per corner (domain 1, "wedges": a vertex on a texture seam or a
// hard edge carries one value per run of its faces between seam edges, and
// a split codes where the new vertex's seams run, then one value per run).
// Each value is predicted from the split's ring (the same ring as the
// position's) and coded as a residual per component, each attribute in a
// range-coded stream of its own, so that a decoder may skip any of them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_io.h"
#include "bitstream/range_coder.h"
#include "bitstream/status.h"
#include "codec/coding/grid.h"

namespace vdpm {

// kMaterial: a face's material (an index into the hierarchy's material
// table, materials.h), per corner, every corner of a face the face's.
enum class AttributeKind : uint8_t { kNormal = 1, kColor = 2, kTexCoord = 3, kMaterial = 4 };

// One attribute as the hierarchy chunk describes it (spec section 22).
struct AttributeInfo {
  AttributeKind kind = AttributeKind::kNormal;
  uint8_t components = 2;  // coded components: normal 2, colour 3 or 4, texcoord 2, material 1
  uint8_t bits = 10;       // normal 2 .. 16, the others 1 .. 16
  uint8_t domain = 0;      // 0: a value per vertex; 1: a value per corner (wedges)
  // Texture coordinates only: the dequantization (binary32, finite; range > 0).
  float origin[2] = {0, 0};
  float range = 1;
  // Materials only: the material table's count (not in the record: the
  // hierarchy sets it once it has read the table).
  uint32_t material_count = 1;

  // The largest coded value of a component: 2^bits - 2 for normals, the
  // last material for materials, 2^bits - 1 otherwise.
  int32_t max_value() const {
    if (kind == AttributeKind::kMaterial) return static_cast<int32_t>(material_count) - 1;
    return (int32_t(1) << bits) - (kind == AttributeKind::kNormal ? 2 : 1);
  }
  // Floats per vertex a decoder outputs: 3 for normals, else `components`
  // (a material is output per face, not per vertex: DecodedMesh::face_material).
  int output_components() const { return kind == AttributeKind::kNormal ? 3 : components; }
  const char* name() const;  // "normals", "colours", "texture coordinates", "materials"
  bool per_corner() const { return domain == 1; }
};

// The most attributes a file may carry (one of each kind, in kind order),
// and the quantization limit.
constexpr uint32_t kMaxAttributes = 4;
constexpr int kMaxAttributeBits = 16;

// Hierarchy chunk fields (spec section 22): kind, components, bits, domain
// (0: per vertex, 1: per corner), then for texture coordinates origin and
// range. Read checks every range (a material: 1 component, per corner; its
// bits against the material count are the hierarchy's to check).
void WriteAttributeInfo(const AttributeInfo& info, ByteWriter& out);
StatusOr<AttributeInfo> ReadAttributeInfo(ByteReader& in);

// Quantizes one input value (output_components() floats, as Mesh holds
// them) to `components` integers. Normals need not be unit length (the
// direction counts; a zero normal becomes +Z); colours are clamped to
// 0 .. 1; texture coordinates to the info's range.
void QuantizeAttribute(const AttributeInfo& info, const float* value, int32_t* coded);
// The value coded integers stand for (output_components() floats): unit
// normals (binary64 normalization rounded to binary32), colours q / max,
// texture coordinates origin + q * range / max (binary64, then binary32).
void DequantizeAttribute(const AttributeInfo& info, const int32_t* coded, float* value);
// A texture coordinate info for the values' bounding box at `bits`
// (range: the larger side; 1 when every value is equal).
AttributeInfo FitTexCoords(const std::vector<float>& uv, int bits);

// A value's integers copied and compared (at most 4 components): unrolled,
// since a per-split copy of 2 to 4 integers through memmove or memcmp costs
// more than the work it serves (the engine's decode: 6% of it).
inline void CopyValue(const int32_t* from, int components, int32_t* to) {
  switch (components) {
    case 4: to[3] = from[3]; [[fallthrough]];
    case 3: to[2] = from[2]; [[fallthrough]];
    case 2: to[1] = from[1]; [[fallthrough]];
    case 1: to[0] = from[0]; [[fallthrough]];
    default: break;
  }
}
inline bool SameIntegers(const int32_t* a, const int32_t* b, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (a[i] != b[i]) return false;
  return true;
}

// Undoing a split (spec section 22, step 6) gives the wedge's faces phi_1
// .. phi_w back to vs with a_s for i < J and b_s for i >= J: J = w + 1
// (every face a_s) when a_s equals b_s, else the first i of 2 .. w where
// `vt_differs(i)` (vt's values in phi_(i-1) and phi_i differ), else w.
// The encoder's collapses and the decoders' undoing share this rule.
template <class VtDiffers>
size_t UndoBoundary(size_t w, bool ends_equal, VtDiffers&& vt_differs) {
  if (ends_equal) return w + 1;
  for (size_t i = 2; i <= w; ++i)
    if (vt_differs(i)) return i;
  return w;
}

// Octahedral mapping in exact integers (spec section 22): a nonzero integer
// vector to (u, v) in 0 .. M (M even), and (u, v) to the integer vector
// with |x| + |y| + |z| = M / 2 it stands for.
void OctahedralFromVector(const int64_t vector[3], int32_t max_value, int32_t* uv);
void OctahedralToVector(const int32_t* uv, int32_t max_value, int64_t vector[3]);

// Adaptive models of one attribute's stream, carried from a leaf's layer to
// the next like the position models (spec section 11).
struct AttributeModels {
  SIntModel component[4];
  // Per corner (domain 1): whether a split's new vertex has seams, by
  // whether vs had any round the wedge; then each fan edge's seam bit, by
  // the seam state of the edge at vs it came from (0, 1, or 2: vs's edge
  // on the leaf's border), models 3 and 4 for the edge vt - vs.
  BitModel seam_any[2];
  BitModel seam[5];
  // Whether vl (side 0) and vr (side 1) take, in the split's new faces,
  // another value than the one beside them in the wedge; and which, where
  // there are two (the one across from vs, or the new vertex's own).
  BitModel side[2];
  BitModel side_which[2];
};

// The splits of one layer as the attribute streams see them: for split i,
// its new vertex `first_new_vertex + i` and its ring (vs, then b_0 = vl ..
// b_w = vr, section 11, step 7) at the time of the split.
//
// With per-corner attributes, also each split's fan: the new vertex's
// corners (3 f + k) in its faces in fan order, (vt, vs, vl), the wedge's
// faces from vl round to vr, (vs, vt, vr) -- as many as the ring has
// vertices -- and the corners of vs in the faces beside the wedge across
// vs - vl and vs - vr (kNoCorner where the edge is on the border); and the
// encoder's tag of each split (PlannedSplit::tag), in the order applied.
struct LayerRings {
  static constexpr uint32_t kNoCorner = UINT32_MAX;
  uint32_t first_new_vertex = 0;
  std::vector<uint32_t> ring_start;  // split i's ring is ring_vertices[ring_start[i] .. ring_start[i + 1])
  std::vector<uint32_t> ring_vertices;
  bool with_fans = false;
  std::vector<uint32_t> fan_corners;  // split i's: fan_corners[ring_start[i] .. ring_start[i + 1])
  std::vector<uint32_t> side_corners;  // split i's: [2 i] across vs - vl, [2 i + 1] across vs - vr
  std::vector<uint32_t> tags;
  size_t split_count() const { return ring_start.empty() ? 0 : ring_start.size() - 1; }
  void Clear(uint32_t first) {
    first_new_vertex = first;
    ring_start.assign(1, 0);
    ring_vertices.clear();
    fan_corners.clear();
    side_corners.clear();
    tags.clear();
  }
  void Add(const std::vector<uint32_t>& ring) {
    ring_vertices.insert(ring_vertices.end(), ring.begin(), ring.end());
    ring_start.push_back(static_cast<uint32_t>(ring_vertices.size()));
  }
  template <class Range>
  void AddFan(const Range& fan, uint32_t left, uint32_t right, uint32_t tag) {
    fan_corners.insert(fan_corners.end(), fan.begin(), fan.end());
    side_corners.push_back(left);
    side_corners.push_back(right);
    tags.push_back(tag);
  }
};

// Encodes one attribute's stream for a layer: `values` holds `components`
// integers for every vertex up to the layer's last new one (local ids);
// `positions` the leaf's grid positions (for the normal's geometric
// predictor). Tries each predictor, keeps the shortest; `models` as for
// EncodeLayer.
std::vector<uint8_t> EncodeAttributeStream(const AttributeInfo& info, const LayerRings& rings,
                                           const std::vector<int32_t>& values, const std::vector<GridPos>& positions,
                                           AttributeModels* models);
// Decodes one attribute's stream for a layer into `values` (grown to hold
// the layer's new vertices). Rejects, as the spec says, a value outside
// 0 .. max_value() and data that does not end where the last split does.
Status DecodeAttributeStream(const AttributeInfo& info, const uint8_t* data, size_t size, const LayerRings& rings,
                             const std::vector<GridPos>& positions, std::vector<int32_t>* values,
                             AttributeModels* models);

// The prediction for split i's new vertex (spec section 22), `components`
// integers, from the values of its ring.
void PredictAttribute(const AttributeInfo& info, int predictor, const LayerRings& rings, size_t split,
                      const std::vector<int32_t>& values, const std::vector<GridPos>& positions, int32_t* out);

// Per-corner attributes (domain 1). `corner_values` holds `components`
// integers per corner (3 f + k) of the leaf's faces, grown to the faces the
// layer ends with. The encoder gives, for each split by its tag, the new
// vertex's values in its fan's faces (fan order, `components` integers
// each), then vl's value in (vt, vs, vl) and vr's in (vs, vt, vr):
// `fan_values[fan_start[tag] ..]`, m + 2 values.
// For writing invalid conformance vectors only: a rule of section 22 the
// stream breaks at its first split where it can (kOneSeam: `any` then one
// seam bit; kUndoMismatch: a seam moved inside the wedge, so that undoing
// the split would not restore vs's values).
enum class CornerStreamFault { kNone, kOneSeam, kUndoMismatch, kMaterialCorner };
struct PlannedFanValues {
  std::vector<uint32_t> fan_start;
  std::vector<int32_t> fan_values;
  CornerStreamFault fault = CornerStreamFault::kNone;
};
StatusOr<std::vector<uint8_t>> EncodeCornerAttributeStream(const AttributeInfo& info, const LayerRings& rings,
                                                           const PlannedFanValues& planned,
                                                           const std::vector<GridPos>& positions, size_t face_count,
                                                           std::vector<int32_t>* corner_values, AttributeModels* models);
// `seam_bits` and `value_bits`, if given, receive the information (in bits)
// the seam and side bits and the values carried, for `vdpm info`.
Status DecodeCornerAttributeStream(const AttributeInfo& info, const uint8_t* data, size_t size, const LayerRings& rings,
                                   const std::vector<GridPos>& positions, size_t face_count,
                                   std::vector<int32_t>* corner_values, AttributeModels* models,
                                   double* seam_bits = nullptr, double* value_bits = nullptr);

// A split's per-corner bookkeeping outside the streams (spec section 22):
// SplitCornerRules sets the corners the split gives vs, vl and vr in its
// two new faces from the values beside them; UndoCornerSplit puts back, in
// the wedge's faces, the values vs had there before the split (and saves
// the new vertex's, fan order, in *saved); RedoCornerSplit applies an
// undone split's rules and saved values again (m + 2 values: vt's, then
// vl's and vr's in the new faces). `fan` is the split's fan_corners, m of
// them.
void SplitCornerRules(int components, const uint32_t* fan, size_t m, std::vector<int32_t>* corner_values);
void UndoCornerSplit(int components, const uint32_t* fan, size_t m, std::vector<int32_t>* corner_values,
                     std::vector<int32_t>* saved);
void RedoCornerSplit(int components, const uint32_t* fan, size_t m, const int32_t* saved,
                     std::vector<int32_t>* corner_values);

}  // namespace vdpm
