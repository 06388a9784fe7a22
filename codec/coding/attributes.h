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
// Values are per vertex: a vertex split gives its new vertex one value,
// predicted from the split's ring (the same ring as the position's) and
// coded as a residual per component, each attribute in a range-coded
// stream of its own, so that a decoder may skip any of them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_io.h"
#include "bitstream/range_coder.h"
#include "bitstream/status.h"
#include "codec/coding/grid.h"

namespace vdpm {

enum class AttributeKind : uint8_t { kNormal = 1, kColor = 2, kTexCoord = 3 };

// One attribute as the hierarchy chunk describes it (spec section 22).
struct AttributeInfo {
  AttributeKind kind = AttributeKind::kNormal;
  uint8_t components = 2;  // coded components: normal 2, colour 3 or 4, texcoord 2
  uint8_t bits = 10;       // normal 2 .. 16, colour and texcoord 1 .. 16
  // Texture coordinates only: the dequantization (binary32, finite; range > 0).
  float origin[2] = {0, 0};
  float range = 1;

  // The largest coded value of a component: 2^bits - 2 for normals, 2^bits - 1 otherwise.
  int32_t max_value() const { return (int32_t(1) << bits) - (kind == AttributeKind::kNormal ? 2 : 1); }
  // Floats per vertex a decoder outputs: 3 for normals, else `components`.
  int output_components() const { return kind == AttributeKind::kNormal ? 3 : components; }
  const char* name() const;  // "normals", "colours", "texture coordinates"
};

// The most attributes a file may carry (one of each kind, in kind order),
// and the quantization limit.
constexpr uint32_t kMaxAttributes = 3;
constexpr int kMaxAttributeBits = 16;

// Hierarchy chunk fields (spec section 22): kind, components, bits, domain
// (0: per vertex, the only one this revision has), then for texture
// coordinates origin and range. Read checks every range.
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

// Octahedral mapping in exact integers (spec section 22): a nonzero integer
// vector to (u, v) in 0 .. M (M even), and (u, v) to the integer vector
// with |x| + |y| + |z| = M / 2 it stands for.
void OctahedralFromVector(const int64_t vector[3], int32_t max_value, int32_t* uv);
void OctahedralToVector(const int32_t* uv, int32_t max_value, int64_t vector[3]);

// Adaptive models of one attribute's stream, carried from a leaf's layer to
// the next like the position models (spec section 11).
struct AttributeModels {
  SIntModel component[4];
};

// The splits of one layer as the attribute streams see them: for split i,
// its new vertex `first_new_vertex + i` and its ring (vs, then b_0 = vl ..
// b_w = vr, section 11, step 7) at the time of the split.
struct LayerRings {
  uint32_t first_new_vertex = 0;
  std::vector<uint32_t> ring_start;  // split i's ring is ring_vertices[ring_start[i] .. ring_start[i + 1])
  std::vector<uint32_t> ring_vertices;
  size_t split_count() const { return ring_start.empty() ? 0 : ring_start.size() - 1; }
  void Clear(uint32_t first) {
    first_new_vertex = first;
    ring_start.assign(1, 0);
    ring_vertices.clear();
  }
  void Add(const std::vector<uint32_t>& ring) {
    ring_vertices.insert(ring_vertices.end(), ring.begin(), ring.end());
    ring_start.push_back(static_cast<uint32_t>(ring_vertices.size()));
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

}  // namespace vdpm
