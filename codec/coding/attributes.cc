#include "codec/coding/attributes.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace vdpm {
namespace {

// The weights of vs, of the ring vertex across from vs, and of the mean of
// the ring's other vertices: the position predictor's rows (section 11,
// step 7), out of 10.
struct Weights {
  int64_t vs, across, others;
};
constexpr Weights kRows[4] = {{4, 1, 5}, {5, 5, 0}, {5, 2, 3}, {3, 1, 6}};
constexpr int kPredictorBits = 2;
// Normals: rows 0 .. 2 weight the ring's normals as vectors; row 3 is the
// ring's own geometric normal (its Newell normal), what a smooth surface's
// vertex normal is close to.
constexpr int kGeometricNormal = 3;

int64_t Sign(int64_t x) { return x < 0 ? -1 : 1; }  // 0 counts as positive (spec section 22)

// round(p / q) for p >= 0, q > 0, halves up.
int64_t RoundDiv(int64_t p, int64_t q) { return (2 * p + q) / (2 * q); }

// The ring's Newell normal on grid positions relative to its first vertex
// (as section 11, step 7 computes it).
void RingNormal(const std::vector<GridPos>& positions, const uint32_t* ring, size_t m, int64_t n[3]) {
  n[0] = n[1] = n[2] = 0;
  const GridPos& o = positions[ring[0]];
  for (size_t i = 0; i < m; ++i) {
    const GridPos& pa = positions[ring[i]];
    const GridPos& pb = positions[ring[i + 1 == m ? 0 : i + 1]];
    const int64_t a[3] = {pa[0] - o[0], pa[1] - o[1], pa[2] - o[2]};
    const int64_t b[3] = {pb[0] - o[0], pb[1] - o[1], pb[2] - o[2]};
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
}

}  // namespace

const char* AttributeInfo::name() const {
  switch (kind) {
    case AttributeKind::kNormal: return "normals";
    case AttributeKind::kColor: return "colours";
    case AttributeKind::kTexCoord: return "texture coordinates";
  }
  return "attribute";
}

void WriteAttributeInfo(const AttributeInfo& info, ByteWriter& out) {
  out.U8(static_cast<uint8_t>(info.kind));
  out.U8(info.components);
  out.U8(info.bits);
  out.U8(0);  // domain: per vertex
  if (info.kind == AttributeKind::kTexCoord) {
    out.F32(info.origin[0]);
    out.F32(info.origin[1]);
    out.F32(info.range);
  }
}

StatusOr<AttributeInfo> ReadAttributeInfo(ByteReader& in) {
  AttributeInfo info;
  const uint8_t kind = in.U8(), components = in.U8(), bits = in.U8(), domain = in.U8();
  if (!in.ok()) return Status::Error(in.error());
  if (kind < 1 || kind > 3) return Status::Error("attribute kind " + std::to_string(kind) + " is not 1 to 3");
  info.kind = static_cast<AttributeKind>(kind);
  info.components = components;
  info.bits = bits;
  const bool components_ok = info.kind == AttributeKind::kColor ? (components == 3 || components == 4) : components == 2;
  if (!components_ok)
    return Status::Error(std::string(info.name()) + " with " + std::to_string(components) + " components");
  const int min_bits = info.kind == AttributeKind::kNormal ? 2 : 1;
  if (bits < min_bits || bits > kMaxAttributeBits)
    return Status::Error(std::string(info.name()) + " quantized at " + std::to_string(bits) + " bits (" +
                         std::to_string(min_bits) + " to 16 allowed)");
  if (domain != 0) return Status::Error("attribute domain " + std::to_string(domain) + " is not 0 (per vertex)");
  if (info.kind == AttributeKind::kTexCoord) {
    info.origin[0] = in.F32();
    info.origin[1] = in.F32();
    info.range = in.F32();
    if (!in.ok()) return Status::Error(in.error());
    if (!std::isfinite(info.origin[0]) || !std::isfinite(info.origin[1]) || !std::isfinite(info.range) ||
        !(info.range > 0))
      return Status::Error("texture coordinate origin or range not finite, or range not above 0");
    // Every decoded value finite: origin + range stays in binary32.
    for (float o : info.origin)
      if (!std::isfinite(o + info.range))  // a binary32 addition
        return Status::Error("texture coordinates decode past the float range");
  }
  return info;
}

void OctahedralFromVector(const int64_t input[3], int32_t max_value, int32_t* uv) {
  const int64_t h = max_value / 2;
  // Scaled below 2^24 first (floor division by a power of two, as section
  // 11's residual frame scales its normal), so that every product below
  // fits 64 bits whatever the vector's size (a Newell normal reaches 2^63).
  int64_t vector[3] = {input[0], input[1], input[2]};
  uint64_t largest = 0;
  for (int64_t c : vector) largest = std::max(largest, c < 0 ? 0 - uint64_t(c) : uint64_t(c));
  int shift = 0;
  while ((largest >> shift) >= (uint64_t(1) << 24)) ++shift;
  for (int64_t& c : vector) c >>= shift;  // arithmetic shift: floor
  const int64_t ax = std::llabs(vector[0]), ay = std::llabs(vector[1]), az = std::llabs(vector[2]);
  const int64_t s = ax + ay + az;
  if (s == 0) {  // no direction: +Z, the centre
    uv[0] = uv[1] = static_cast<int32_t>(h);
    return;
  }
  int64_t a, b;  // in -h .. h
  if (vector[2] >= 0) {
    a = Sign(vector[0]) * RoundDiv(ax * h, s);
    b = Sign(vector[1]) * RoundDiv(ay * h, s);
  } else {
    a = Sign(vector[0]) * (h - RoundDiv(ay * h, s));
    b = Sign(vector[1]) * (h - RoundDiv(ax * h, s));
  }
  uv[0] = static_cast<int32_t>(a + h);
  uv[1] = static_cast<int32_t>(b + h);
}

void OctahedralToVector(const int32_t* uv, int32_t max_value, int64_t vector[3]) {
  const int64_t h = max_value / 2;
  const int64_t a = uv[0] - h, b = uv[1] - h;
  const int64_t z = h - std::llabs(a) - std::llabs(b);
  if (z >= 0) {
    vector[0] = a;
    vector[1] = b;
  } else {  // the lower half, folded over the square's corners
    vector[0] = Sign(a) * (h - std::llabs(b));
    vector[1] = Sign(b) * (h - std::llabs(a));
  }
  vector[2] = z;
}

void QuantizeAttribute(const AttributeInfo& info, const float* value, int32_t* coded) {
  const int32_t max = info.max_value();
  switch (info.kind) {
    case AttributeKind::kNormal: {
      // To integers at a resolution well past the octahedral grid's, then
      // the exact mapping.
      const double len = std::sqrt(double(value[0]) * value[0] + double(value[1]) * value[1] + double(value[2]) * value[2]);
      int64_t v[3] = {0, 0, 1};
      if (len > 0 && std::isfinite(len))
        for (int k = 0; k < 3; ++k) v[k] = std::llround(double(value[k]) / len * (int64_t(1) << 30));
      OctahedralFromVector(v, max, coded);
      return;
    }
    case AttributeKind::kColor:
      for (int k = 0; k < info.components; ++k) {
        const double c = std::clamp(double(value[k]), 0.0, 1.0);
        coded[k] = static_cast<int32_t>(std::lround(c * max));
      }
      return;
    case AttributeKind::kTexCoord:
      for (int k = 0; k < 2; ++k) {
        const double t = (double(value[k]) - info.origin[k]) / info.range * max;
        coded[k] = static_cast<int32_t>(std::clamp<double>(std::llround(std::isfinite(t) ? t : 0), 0, max));
      }
      return;
  }
}

void DequantizeAttribute(const AttributeInfo& info, const int32_t* coded, float* value) {
  const int32_t max = info.max_value();
  switch (info.kind) {
    case AttributeKind::kNormal: {
      int64_t v[3];
      OctahedralToVector(coded, max, v);
      const double len = std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
      for (int k = 0; k < 3; ++k) value[k] = static_cast<float>(v[k] / len);  // len >= h / sqrt(3) > 0
      return;
    }
    case AttributeKind::kColor:
      for (int k = 0; k < info.components; ++k) value[k] = static_cast<float>(double(coded[k]) / max);
      return;
    case AttributeKind::kTexCoord:
      for (int k = 0; k < 2; ++k)
        value[k] = static_cast<float>(double(info.origin[k]) + double(coded[k]) * double(info.range) / max);
      return;
  }
}

AttributeInfo FitTexCoords(const std::vector<float>& uv, int bits) {
  AttributeInfo info;
  info.kind = AttributeKind::kTexCoord;
  info.components = 2;
  info.bits = static_cast<uint8_t>(bits);
  float lo[2] = {0, 0}, hi[2] = {0, 0};
  for (size_t i = 0; i + 1 < uv.size(); i += 2)
    for (int k = 0; k < 2; ++k) {
      lo[k] = i == 0 ? uv[i + k] : std::min(lo[k], uv[i + k]);
      hi[k] = i == 0 ? uv[i + k] : std::max(hi[k], uv[i + k]);
    }
  info.origin[0] = lo[0];
  info.origin[1] = lo[1];
  const float range = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  info.range = range > 0 && std::isfinite(range) ? range : 1;
  return info;
}

void PredictAttribute(const AttributeInfo& info, int predictor, const LayerRings& rings, size_t split,
                      const std::vector<int32_t>& values, const std::vector<GridPos>& positions, int32_t* out) {
  const uint32_t* ring = rings.ring_vertices.data() + rings.ring_start[split];
  const size_t m = rings.ring_start[split + 1] - rings.ring_start[split];  // vs, b_0 .. b_w
  const int64_t n = static_cast<int64_t>(m - 1);                          // b_0 .. b_w: w + 1 >= 2
  const uint32_t vs = ring[0], across = ring[1 + (m - 2) / 2];
  const int c = info.components;
  const Weights& w = kRows[predictor];
  if (info.kind == AttributeKind::kNormal) {
    const int32_t max = info.max_value();
    int64_t sum[3] = {0, 0, 0};
    if (predictor == kGeometricNormal) {
      RingNormal(positions, ring, m, sum);
    } else {
      int64_t s[3], o[3], b[3], others[3] = {0, 0, 0};
      OctahedralToVector(&values[size_t(c) * vs], max, s);
      OctahedralToVector(&values[size_t(c) * across], max, o);
      for (size_t i = 1; i < m; ++i) {
        OctahedralToVector(&values[size_t(c) * ring[i]], max, b);
        for (int k = 0; k < 3; ++k) others[k] += b[k];
      }
      for (int k = 0; k < 3; ++k) sum[k] = (w.vs * s[k] + w.across * o[k]) * n + w.others * others[k];
    }
    if (sum[0] == 0 && sum[1] == 0 && sum[2] == 0) {  // no direction: vs's normal
      out[0] = values[size_t(c) * vs];
      out[1] = values[size_t(c) * vs + 1];
      return;
    }
    OctahedralFromVector(sum, max, out);
    return;
  }
  for (int k = 0; k < c; ++k) {
    int64_t others = 0;
    for (size_t i = 1; i < m; ++i) others += values[size_t(c) * ring[i] + k];
    const int64_t s = values[size_t(c) * vs + k], o = values[size_t(c) * across + k];
    out[k] = static_cast<int32_t>(((w.vs * s + w.across * o) * n + w.others * others + 5 * n) / (10 * n));
  }
}

namespace {

std::vector<uint8_t> EncodeWith(const AttributeInfo& info, int predictor, const LayerRings& rings,
                                const std::vector<int32_t>& values, const std::vector<GridPos>& positions,
                                AttributeModels* models) {
  RangeEncoder rc;
  rc.Direct(static_cast<uint32_t>(predictor), kPredictorBits);
  const int c = info.components;
  int32_t pred[4];
  for (size_t i = 0; i < rings.split_count(); ++i) {
    PredictAttribute(info, predictor, rings, i, values, positions, pred);
    const size_t vt = size_t(rings.first_new_vertex) + i;
    for (int k = 0; k < c; ++k) rc.SInt(models->component[k], values[size_t(c) * vt + k] - pred[k]);
  }
  return rc.Finish();
}

}  // namespace

std::vector<uint8_t> EncodeAttributeStream(const AttributeInfo& info, const LayerRings& rings,
                                           const std::vector<int32_t>& values, const std::vector<GridPos>& positions,
                                           AttributeModels* models) {
  std::vector<uint8_t> best;
  AttributeModels best_models;
  for (int p = 0; p < (1 << kPredictorBits); ++p) {
    AttributeModels trial = *models;
    std::vector<uint8_t> bytes = EncodeWith(info, p, rings, values, positions, &trial);
    if (p == 0 || bytes.size() < best.size()) best = std::move(bytes), best_models = trial;
  }
  *models = best_models;
  return best;
}

Status DecodeAttributeStream(const AttributeInfo& info, const uint8_t* data, size_t size, const LayerRings& rings,
                             const std::vector<GridPos>& positions, std::vector<int32_t>* values,
                             AttributeModels* models) {
  const int c = info.components;
  const int32_t max = info.max_value();
  values->resize(size_t(c) * (size_t(rings.first_new_vertex) + rings.split_count()));
  RangeDecoder rc(data, size);
  const int predictor = static_cast<int>(rc.Direct(kPredictorBits));
  AttributeModels m = *models;
  int32_t pred[4];
  for (size_t i = 0; i < rings.split_count(); ++i) {
    PredictAttribute(info, predictor, rings, i, *values, positions, pred);
    const size_t vt = size_t(rings.first_new_vertex) + i;
    for (int k = 0; k < c; ++k) {
      const int64_t v = int64_t(pred[k]) + rc.SInt(m.component[k]);
      if (v < 0 || v > max) {
        return Status::Error(rc.overrun() ? std::string(info.name()) + " stream truncated: range-coded data ends early"
                                          : std::string(info.name()) + " value outside 0 .. " + std::to_string(max));
      }
      (*values)[size_t(c) * vt + k] = static_cast<int32_t>(v);
    }
    if (rc.invalid()) return Status::Error(std::string(info.name()) + " stream holds an integer code longer than any encoder writes");
  }
  if (rc.overrun()) return Status::Error(std::string(info.name()) + " stream truncated: range-coded data ends early");
  if (!rc.at_end()) return Status::Error(std::string("trailing bytes after the ") + info.name() + " stream");
  *models = m;
  return Status();
}

}  // namespace vdpm
