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
    case AttributeKind::kMaterial: return "materials";
  }
  return "attribute";
}

void WriteAttributeInfo(const AttributeInfo& info, ByteWriter& out) {
  out.U8(static_cast<uint8_t>(info.kind));
  out.U8(info.components);
  out.U8(info.bits);
  out.U8(info.domain);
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
  if (kind < 1 || kind > 4) return Status::Error("attribute kind " + std::to_string(kind) + " is not 1 to 4");
  info.kind = static_cast<AttributeKind>(kind);
  info.components = components;
  info.bits = bits;
  const bool components_ok = info.kind == AttributeKind::kColor      ? (components == 3 || components == 4)
                             : info.kind == AttributeKind::kMaterial ? components == 1
                                                                     : components == 2;
  if (!components_ok)
    return Status::Error(std::string(info.name()) + " with " + std::to_string(components) + " components");
  const int min_bits = info.kind == AttributeKind::kNormal ? 2 : 1;
  if (bits < min_bits || bits > kMaxAttributeBits)
    return Status::Error(std::string(info.name()) + " quantized at " + std::to_string(bits) + " bits (" +
                         std::to_string(min_bits) + " to 16 allowed)");
  if (domain > 1)
    return Status::Error("attribute domain " + std::to_string(domain) + " is not 0 (per vertex) or 1 (per corner)");
  info.domain = domain;
  if (info.kind == AttributeKind::kMaterial && domain != 1)
    return Status::Error("materials not per corner (domain " + std::to_string(domain) + ")");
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
    case AttributeKind::kMaterial:
      coded[0] = static_cast<int32_t>(std::clamp<double>(std::isfinite(value[0]) ? value[0] : 0, 0, max));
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
    case AttributeKind::kMaterial:
      value[0] = static_cast<float>(coded[0]);  // the index, exact below 2^24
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

namespace {

// The prediction from a run of ring values p_0 .. p_(len-1) (spec section
// 22): s = p_0, o = p_(1 + floor((len - 2) / 2)), S the sum of p_1 ..
// p_(len-1), n = len - 1 >= 1; for normals' row 3, `geometric` is N.
void PredictFromRun(const AttributeInfo& info, int predictor, const int32_t* const* run, size_t len,
                    const int64_t geometric[3], int32_t* out) {
  const int64_t n = static_cast<int64_t>(len - 1);
  const int32_t* s = run[0];
  const int32_t* o = run[1 + (len - 2) / 2];
  const int c = info.components;
  const Weights& w = kRows[predictor];
  if (info.kind == AttributeKind::kNormal) {
    const int32_t max = info.max_value();
    int64_t sum[3] = {0, 0, 0};
    if (predictor == kGeometricNormal) {
      for (int k = 0; k < 3; ++k) sum[k] = geometric[k];
    } else {
      int64_t vs[3], vo[3], b[3], others[3] = {0, 0, 0};
      OctahedralToVector(s, max, vs);
      OctahedralToVector(o, max, vo);
      for (size_t i = 1; i < len; ++i) {
        OctahedralToVector(run[i], max, b);
        for (int k = 0; k < 3; ++k) others[k] += b[k];
      }
      for (int k = 0; k < 3; ++k) sum[k] = (w.vs * vs[k] + w.across * vo[k]) * n + w.others * others[k];
    }
    if (sum[0] == 0 && sum[1] == 0 && sum[2] == 0) {  // no direction: the run's first value
      out[0] = s[0];
      out[1] = s[1];
      return;
    }
    OctahedralFromVector(sum, max, out);
    return;
  }
  for (int k = 0; k < c; ++k) {
    int64_t others = 0;
    for (size_t i = 1; i < len; ++i) others += run[i][k];
    out[k] = static_cast<int32_t>(((w.vs * s[k] + w.across * o[k]) * n + w.others * others + 5 * n) / (10 * n));
  }
}

// Rings of more vertices than this have no geometric normal (section 11, step 7).
constexpr size_t kMaxNormalRing = 32768;

}  // namespace

void PredictAttribute(const AttributeInfo& info, int predictor, const LayerRings& rings, size_t split,
                      const std::vector<int32_t>& values, const std::vector<GridPos>& positions, int32_t* out) {
  const uint32_t* ring = rings.ring_vertices.data() + rings.ring_start[split];
  const size_t m = rings.ring_start[split + 1] - rings.ring_start[split];  // vs, b_0 .. b_w
  const size_t c = info.components;
  thread_local std::vector<const int32_t*> run;
  run.resize(m);
  for (size_t i = 0; i < m; ++i) run[i] = &values[c * ring[i]];
  int64_t geometric[3] = {0, 0, 0};
  if (info.kind == AttributeKind::kNormal && predictor == kGeometricNormal && m <= kMaxNormalRing)
    RingNormal(positions, ring, m, geometric);
  PredictFromRun(info, predictor, run.data(), m, geometric, out);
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

// ---- Per-corner attributes (domain 1, spec section 22) ----
//
// A split's fan: corner fan[i] is vt's in face phi_i = (vt, r_i, r_(i+1)),
// i = 0 .. m - 1 (r_0 = vs, r_1 = vl .. r_(m-1) = vr; phi_0 = (vt, vs, vl),
// phi_(m-1) = (vs, vt, vr)). In phi_i, r_i's corner follows vt's and
// r_(i+1)'s precedes it.
namespace {

uint32_t NextCorner(uint32_t c) { return c % 3 == 2 ? c - 2 : c + 1; }
uint32_t PrevCorner(uint32_t c) { return c % 3 == 0 ? c + 2 : c - 1; }

int32_t* At(std::vector<int32_t>& v, int c, uint32_t corner) { return v.data() + size_t(c) * corner; }

// The values vs had in the wedge's faces before the split, from the values
// after it (UndoBoundary): a_s in (vt, vs, vl) and b_s in (vs, vt, vr).
template <class VtValue, class Out>
void CoarseWedgeValues(int c, size_t m, const int32_t* a_s, const int32_t* b_s, VtValue&& vt_value, Out&& out) {
  const size_t w = m - 2;
  const size_t j = UndoBoundary(w, SameIntegers(a_s, b_s, c),
                                [&](size_t i) { return !SameIntegers(vt_value(i - 1), vt_value(i), c); });
  for (size_t i = 1; i <= w; ++i) out(i, i < j ? a_s : b_s);
}

// One group of vt's fan faces between seams: faces phi_first .. phi_(first
// + faces - 1) (indices mod m); its ring run is r_first .. r_(first + faces).
struct Group {
  size_t first, faces;
};

// The groups of a fan from its seam bits (seam[i]: edge vt - r_i, between
// phi_(i-1) and phi_i): one group of all m faces without seams (run r_0 ..
// r_(m-1)), else one per seam, in order.
void FanGroups(const std::vector<uint8_t>& seam, size_t m, std::vector<Group>* groups) {
  groups->clear();
  size_t first_seam = m;
  for (size_t i = 0; i < m; ++i)
    if (seam[i]) {
      first_seam = i;
      break;
    }
  if (first_seam == m) {
    groups->push_back({0, m});
    return;
  }
  for (size_t i = first_seam; i < m; ++i) {
    if (!seam[i]) continue;
    size_t j = i + 1;
    while (!seam[j % m]) ++j;
    groups->push_back({i, j - i});
  }
}

// The run of ring values of a group (spec section 22): each ring vertex r_p
// of the group's faces phi_first .. phi_last by its corner in phi_p (the
// last by its corner in phi_last), except that vl (r_1) is always its
// corner in phi_1 and vr (r_(m-1)) in phi_(m-2), the wedge's faces: their
// corners in the two new faces are decided after the groups. A whole fan's
// run is r_0 .. r_(m-1).
uint32_t RunCorner(const uint32_t* fan, size_t m, size_t p, bool last) {
  if (p == 1) return NextCorner(fan[1]);
  if (p == m - 1) return PrevCorner(fan[m - 2]);
  return last ? PrevCorner(fan[(p + m - 1) % m]) : NextCorner(fan[p]);
}

void GroupRun(const Group& g, const uint32_t* fan, size_t m, int c, std::vector<int32_t>& values,
              std::vector<const int32_t*>* run) {
  run->clear();
  if (g.faces == m) {
    for (size_t p = 0; p < m; ++p) run->push_back(At(values, c, RunCorner(fan, m, p, false)));
    return;
  }
  for (size_t t = 0; t <= g.faces; ++t)
    run->push_back(At(values, c, RunCorner(fan, m, (g.first + t) % m, t == g.faces)));
}

// Row 3's N for a group: the sum over its faces of (r_p - vt) x (r_(p+1) -
// vt), on grid positions; a whole fan's is the ring's Newell normal.
void GroupNormal(const Group& g, size_t m, const uint32_t* ring, uint32_t vt,
                 const std::vector<GridPos>& positions, int64_t n[3]) {
  n[0] = n[1] = n[2] = 0;
  if (m > kMaxNormalRing) return;
  if (g.faces == m) {
    RingNormal(positions, ring, m, n);
    return;
  }
  const GridPos& o = positions[vt];
  for (size_t t = 0; t < g.faces; ++t) {
    const size_t p = (g.first + t) % m;
    const GridPos& pa = positions[ring[p]];
    const GridPos& pb = positions[ring[(p + 1) % m]];
    const int64_t a[3] = {pa[0] - o[0], pa[1] - o[1], pa[2] - o[2]};
    const int64_t b[3] = {pb[0] - o[0], pb[1] - o[1], pb[2] - o[2]};
    n[0] += a[1] * b[2] - a[2] * b[1];
    n[1] += a[2] * b[0] - a[0] * b[2];
    n[2] += a[0] * b[1] - a[1] * b[0];
  }
}

// The seam contexts of a split's fan edges, from the values before its
// groups are decoded (vs's values round the wedge): [0] for vt - vs
// (whether a_s and b_s differ), [i] for vt - r_i.
void SeamContexts(int c, const uint32_t* fan, size_t m, uint32_t left, uint32_t right, std::vector<int32_t>& values,
                  std::vector<uint8_t>* ctx) {
  ctx->assign(m, 0);
  const int32_t* a_s = At(values, c, fan[1]);
  const int32_t* b_s = At(values, c, fan[m - 2]);
  (*ctx)[0] = !SameIntegers(a_s, b_s, c);
  (*ctx)[1] = left == LayerRings::kNoCorner ? 2 : !SameIntegers(At(values, c, left), a_s, c);
  for (size_t i = 2; i + 1 < m; ++i) (*ctx)[i] = !SameIntegers(At(values, c, fan[i - 1]), At(values, c, fan[i]), c);
  (*ctx)[m - 1] = right == LayerRings::kNoCorner ? 2 : !SameIntegers(At(values, c, right), b_s, c);
}

int SeamModel(size_t i, uint8_t ctx) { return i == 0 ? 3 + ctx : ctx; }

// Whether the values vs had in the wedge (saved in `coarse`, m - 2 values
// for phi_1 ..) are those undoing the split restores.
bool UndoRestores(int c, const uint32_t* fan, size_t m, std::vector<int32_t>& values, const std::vector<int32_t>& coarse) {
  bool same = true;
  CoarseWedgeValues(
      c, m, At(values, c, NextCorner(fan[0])), At(values, c, PrevCorner(fan[m - 1])),
      [&](size_t i) { return At(values, c, fan[i]); },
      [&](size_t i, const int32_t* v) { same = same && SameIntegers(v, &coarse[size_t(c) * (i - 1)], c); });
  return same;
}

}  // namespace

void SplitCornerRules(int c, const uint32_t* fan, size_t m, std::vector<int32_t>* values) {
  std::vector<int32_t>& v = *values;
  // vs in (vt, vs, vl) and (vs, vt, vr): vs's values in the first and last wedge faces.
  CopyValue(At(v, c, fan[1]), c, At(v, c, NextCorner(fan[0])));
  CopyValue(At(v, c, fan[m - 2]), c, At(v, c, PrevCorner(fan[m - 1])));
  // vl in (vt, vs, vl): vl's in the first wedge face; vr likewise in the last.
  CopyValue(At(v, c, NextCorner(fan[1])), c, At(v, c, PrevCorner(fan[0])));
  CopyValue(At(v, c, PrevCorner(fan[m - 2])), c, At(v, c, NextCorner(fan[m - 1])));
}

void UndoCornerSplit(int c, const uint32_t* fan, size_t m, std::vector<int32_t>* values, std::vector<int32_t>* saved) {
  std::vector<int32_t>& v = *values;
  for (size_t i = 0; i < m; ++i) saved->insert(saved->end(), At(v, c, fan[i]), At(v, c, fan[i]) + c);
  for (uint32_t corner : {PrevCorner(fan[0]), NextCorner(fan[m - 1])})  // vl's and vr's in the new faces
    saved->insert(saved->end(), At(v, c, corner), At(v, c, corner) + c);
  const int32_t* fine = saved->data() + saved->size() - size_t(c) * (m + 2);
  int32_t a_s[4], b_s[4];
  CopyValue(At(v, c, NextCorner(fan[0])), c, a_s);
  CopyValue(At(v, c, PrevCorner(fan[m - 1])), c, b_s);
  CoarseWedgeValues(
      c, m, a_s, b_s, [&](size_t i) { return fine + size_t(c) * i; },
      [&](size_t i, const int32_t* value) { CopyValue(value, c, At(v, c, fan[i])); });
}

void RedoCornerSplit(int c, const uint32_t* fan, size_t m, const int32_t* saved, std::vector<int32_t>* values) {
  SplitCornerRules(c, fan, m, values);
  for (size_t i = 0; i < m; ++i) CopyValue(saved + size_t(c) * i, c, At(*values, c, fan[i]));
  CopyValue(saved + size_t(c) * m, c, At(*values, c, PrevCorner(fan[0])));
  CopyValue(saved + size_t(c) * (m + 1), c, At(*values, c, NextCorner(fan[m - 1])));
}

namespace {

// Encodes (or, with `decode`, decodes) one per-corner stream after its
// predictor: the same walk both ways, so the two cannot drift apart.
template <bool kDecode, class Coder>
Status CornerStreamWalk(const AttributeInfo& info, int predictor, const LayerRings& rings, const PlannedFanValues* planned,
                        const std::vector<GridPos>& positions, std::vector<int32_t>* corner_values,
                        AttributeModels* models, Coder& rc, double* seam_bits = nullptr, double* value_bits = nullptr) {
  // The decoder's information sink, switched between seams and values.
  auto sink = [&](double* to) {
    if constexpr (kDecode)
      if (to) rc.set_information_sink(to);
  };
  const int c = info.components;
  const int32_t max = info.max_value();
  std::vector<int32_t>& values = *corner_values;
  std::vector<uint8_t> ctx, seam;
  std::vector<Group> groups;
  std::vector<const int32_t*> run;
  std::vector<int32_t> coarse;
  int32_t pred[4];
  CornerStreamFault fault = planned ? planned->fault : CornerStreamFault::kNone;
  // The fault is written: the encoder's own checks stop. A material corner
  // fault changes a value that later layers of the leaf build on: from its
  // leaf's first stream on.
  bool faulted = fault == CornerStreamFault::kMaterialCorner;
  auto fail = [&](const std::string& what) -> Status {
    if constexpr (kDecode)
      if (rc.overrun()) return Status::Error(std::string(info.name()) + " stream truncated: range-coded data ends early");
    return Status::Error(what);
  };
  for (size_t j = 0; j < rings.split_count(); ++j) {
    const size_t start = rings.ring_start[j], m = rings.ring_start[j + 1] - start;
    const uint32_t* fan = rings.fan_corners.data() + start;
    const uint32_t* ring = rings.ring_vertices.data() + start;
    const uint32_t vt = rings.first_new_vertex + static_cast<uint32_t>(j);
    const int32_t* fine = nullptr;  // encoder: vt's values, fan order
    if constexpr (!kDecode) fine = planned->fan_values.data() + planned->fan_start[rings.tags[j]];
    SplitCornerRules(c, fan, m, corner_values);
    coarse.resize(size_t(c) * (m - 2));
    for (size_t i = 1; i + 1 < m; ++i) CopyValue(At(values, c, fan[i]), c, &coarse[size_t(c) * (i - 1)]);
    SeamContexts(c, fan, m, rings.side_corners[2 * j], rings.side_corners[2 * j + 1], values, &ctx);
    bool any_context = false;
    for (uint8_t x : ctx) any_context = any_context || x == 1;
    seam.assign(m, 0);
    size_t seams = 0;
    sink(seam_bits);
    if constexpr (kDecode) {
      if (rc.Bit(models->seam_any[any_context])) {
        for (size_t i = 0; i < m; ++i) seams += seam[i] = static_cast<uint8_t>(rc.Bit(models->seam[SeamModel(i, ctx[i])]));
        if (seams < 2) return fail(std::string(info.name()) + ": a split's fan has fewer than two seams");
      }
    } else {
      for (size_t i = 0; i < m; ++i)
        seams += seam[i] = !SameIntegers(fine + size_t(c) * (i == 0 ? m - 1 : i - 1), fine + size_t(c) * i, c);
      if (fault == CornerStreamFault::kOneSeam) {  // a vector writer's: one seam only
        seam.assign(m, 0);
        seam[0] = 1;
        seams = 1;
        fault = CornerStreamFault::kNone, faulted = true;
      } else if (fault == CornerStreamFault::kUndoMismatch && m >= 5 &&
                 !SameIntegers(At(values, c, fan[1]), At(values, c, fan[m - 2]), c)) {
        // A seam at e_2 or e_3 moved to the other: vt's values in the wedge
        // then put the undo's boundary J elsewhere than vs had it.
        const size_t j = seam[2] != seam[3] ? (seam[2] ? 2 : 3) : 0;
        if (j) {
          seam[j] = 0;
          seam[j == 2 ? 3 : 2] = 1;
          fault = CornerStreamFault::kNone, faulted = true;
        }
      }
      rc.Bit(models->seam_any[any_context], seams > 0);
      if (seams)
        for (size_t i = 0; i < m; ++i) rc.Bit(models->seam[SeamModel(i, ctx[i])], seam[i]);
    }
    FanGroups(seam, m, &groups);
    sink(value_bits);
    for (const Group& g : groups) {
      GroupRun(g, fan, m, c, values, &run);
      int64_t geometric[3] = {0, 0, 0};
      if (info.kind == AttributeKind::kNormal && predictor == kGeometricNormal)
        GroupNormal(g, m, ring, vt, positions, geometric);
      PredictFromRun(info, predictor, run.data(), run.size(), geometric, pred);
      int32_t value[4];
      if constexpr (kDecode) {
        for (int k = 0; k < c; ++k) {
          const int64_t v = int64_t(pred[k]) + rc.SInt(models->component[k]);
          if (v < 0 || v > max) return fail(std::string(info.name()) + " value outside 0 .. " + std::to_string(max));
          value[k] = static_cast<int32_t>(v);
        }
        if (rc.invalid())
          return Status::Error(std::string(info.name()) + " stream holds an integer code longer than any encoder writes");
      } else {
        const int32_t* want = fine + size_t(c) * g.first;
        for (int k = 0; k < c; ++k) rc.SInt(models->component[k], want[k] - pred[k]), value[k] = want[k];
      }
      for (size_t t = 0; t < g.faces; ++t) CopyValue(value, c, At(values, c, fan[(g.first + t) % m]));
    }
    // vl's corner in (vt, vs, vl), and vr's in (vs, vt, vr): the value beside
    // it in the wedge (as SplitCornerRules set it) or, where that differs
    // from vt's own value in the face, vt's if the bit says so (a face of
    // its own value: flat shading).
    sink(seam_bits);
    for (int side = 0; side < 2; ++side) {
      const uint32_t face_vt = side == 0 ? fan[0] : fan[m - 1];
      const uint32_t corner = side == 0 ? PrevCorner(fan[0]) : NextCorner(fan[m - 1]);
      const int32_t* beside = At(values, c, corner);  // step 1's: the wedge face's value beside it
      // The alternatives, in order: the value across the edge from vs in
      // S_L (S_R), then vt's own in the face; each only if it differs from
      // those before it.
      const int32_t* alternative[2];
      int alternatives = 0;
      const uint32_t across = rings.side_corners[2 * j + side];
      if (across != LayerRings::kNoCorner) {
        const int32_t* x = At(values, c, side == 0 ? PrevCorner(across) : NextCorner(across));
        if (!SameIntegers(x, beside, c)) alternative[alternatives++] = x;
      }
      const int32_t* own = At(values, c, face_vt);
      if (!SameIntegers(own, beside, c) && (alternatives == 0 || !SameIntegers(own, alternative[0], c)))
        alternative[alternatives++] = own;
      if (alternatives == 0) continue;
      uint32_t change, pick = 0;
      if constexpr (kDecode) {
        change = rc.Bit(models->side[side]);
        if (change && alternatives == 2) pick = rc.Bit(models->side_which[side]);
      } else {
        const int32_t* want = planned->fan_values.data() + planned->fan_start[rings.tags[j]] + size_t(c) * (m + side);
        change = !SameIntegers(want, beside, c);
        if (fault == CornerStreamFault::kMaterialCorner && !change) {
          // A vector writer's: one corner of a new face takes another value
          // than its face's (a material's corners must agree, section 23).
          rc.Bit(models->side[side], 1);
          if (alternatives == 2) rc.Bit(models->side_which[side], 0);
          CopyValue(alternative[0], c, At(values, c, corner));
          fault = CornerStreamFault::kNone, faulted = true;
          continue;
        }
        rc.Bit(models->side[side], change);
        if (change) {
          pick = SameIntegers(want, alternative[0], c) ? 0 : 1;
          if (pick == 1 && (alternatives < 2 || !SameIntegers(want, alternative[1], c))) {
            // Past a vector writer's fault the values are not the planned
            // ones: anything decodable will do.
            if (!faulted) return Status::Error(std::string(info.name()) + ": a split's side value is none the format can code");
            pick = 0;
          }
          if (alternatives == 2) rc.Bit(models->side_which[side], pick);
        }
      }
      if (change) CopyValue(alternative[pick], c, At(values, c, corner));
    }
    // A material is the face's (spec section 23): the fan's faces are the
    // ones the split gave values to.
    if (info.kind == AttributeKind::kMaterial && !faulted)
      for (size_t i = 0; i < m; ++i) {
        const size_t f = fan[i] / 3;
        if (values[3 * f] != values[3 * f + 1] || values[3 * f] != values[3 * f + 2])
          return fail("materials: a split leaves a face with corners of different materials");
      }
    if (!faulted && !UndoRestores(c, fan, m, values, coarse))
      return fail(std::string(info.name()) + ": the values a split leaves at vs are not those undoing it restores");
  }
  return Status();
}

}  // namespace

StatusOr<std::vector<uint8_t>> EncodeCornerAttributeStream(const AttributeInfo& info, const LayerRings& rings,
                                                           const PlannedFanValues& planned,
                                                           const std::vector<GridPos>& positions, size_t face_count,
                                                           std::vector<int32_t>* corner_values, AttributeModels* models) {
  const size_t c = info.components;
  corner_values->resize(c * 3 * face_count);
  const std::vector<int32_t> before = *corner_values;
  std::vector<uint8_t> best;
  AttributeModels best_models;
  std::vector<int32_t> best_values;
  for (int p = 0; p < (1 << kPredictorBits); ++p) {
    AttributeModels trial = *models;
    std::vector<int32_t> values = before;
    RangeEncoder rc;
    rc.Direct(static_cast<uint32_t>(p), kPredictorBits);
    Status st = CornerStreamWalk<false>(info, p, rings, &planned, positions, &values, &trial, rc);
    if (!st.ok()) return Status::Error("internal: " + st.message());
    std::vector<uint8_t> bytes = rc.Finish();
    if (p == 0 || bytes.size() < best.size()) best = std::move(bytes), best_models = trial, best_values = std::move(values);
  }
  *models = best_models;
  *corner_values = std::move(best_values);
  return best;
}

Status DecodeCornerAttributeStream(const AttributeInfo& info, const uint8_t* data, size_t size, const LayerRings& rings,
                                   const std::vector<GridPos>& positions, size_t face_count,
                                   std::vector<int32_t>* corner_values, AttributeModels* models, double* seam_bits,
                                   double* value_bits) {
  corner_values->resize(size_t(info.components) * 3 * face_count);
  RangeDecoder rc(data, size);
  if (value_bits) rc.set_information_sink(value_bits);
  const int predictor = static_cast<int>(rc.Direct(kPredictorBits));
  AttributeModels m = *models;
  VDPM_RETURN_IF_ERROR(
      CornerStreamWalk<true>(info, predictor, rings, nullptr, positions, corner_values, &m, rc, seam_bits, value_bits));
  if (rc.overrun()) return Status::Error(std::string(info.name()) + " stream truncated: range-coded data ends early");
  if (!rc.at_end()) return Status::Error(std::string("trailing bytes after the ") + info.name() + " stream");
  *models = m;
  return Status();
}

}  // namespace vdpm
