#include "attribute_distance.h"

#include <array>
#include <unordered_map>

#include "codec/partition/error_bounds.h"

namespace vdpm::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// The parameter in 0 .. 1 of the point of segment ab nearest p.
double SegmentParameter(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = Sub(b, a);
  const double len2 = Dot(ab, ab);
  return len2 > 0 ? std::clamp(Dot(Sub(p, a), ab) / len2, 0.0, 1.0) : 0.0;
}

// The output array of a record's kind and its floats per vertex (0: absent).
const std::vector<float>& Values(const DecodedMesh& m, AttributeKind kind, int* components) {
  switch (kind) {
    case AttributeKind::kNormal:
      *components = m.normals.empty() ? 0 : 3;
      return m.normals;
    case AttributeKind::kColor:
      *components = m.colors.empty() ? 0 : m.color_components;
      return m.colors;
    case AttributeKind::kTexCoord:
      break;
    case AttributeKind::kMaterial: {  // per face, not measured here
      static const std::vector<float> kNone;
      *components = 0;
      return kNone;
    }
  }
  *components = m.texcoords.empty() ? 0 : 2;
  return m.texcoords;
}

double DoubleArea(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = Cross(Sub(b, a), Sub(c, a));
  return std::sqrt(Dot(n, n));
}

Vec3 Position(const DecodedMesh& m, uint32_t v) {
  return {m.positions[3 * size_t(v)], m.positions[3 * size_t(v) + 1], m.positions[3 * size_t(v) + 2]};
}

// The value weights w give the face's corners (components floats each).
std::array<double, 4> Interpolate(const std::vector<float>& values, int components, const uint32_t* corners,
                                  const double w[3]) {
  std::array<double, 4> out{0, 0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < components; ++i) out[i] += w[k] * values[size_t(components) * corners[k] + i];
  return out;
}

// The error between two values in the kind's natural unit.
double Error(AttributeKind kind, int components, const std::array<double, 4>& a, const std::array<double, 4>& b) {
  if (kind == AttributeKind::kNormal) {
    // The angle between the directions, whatever their lengths (the
    // interpolated normal renormalized); a zero vector points nowhere: 180.
    const Vec3 u{a[0], a[1], a[2]}, v{b[0], b[1], b[2]};
    const double cross = std::sqrt(Dot(Cross(u, v), Cross(u, v))), dot = Dot(u, v);
    if (Dot(u, u) == 0 || Dot(v, v) == 0) return 180;
    return std::atan2(cross, dot) * 180 / kPi;
  }
  double d2 = 0;
  for (int i = 0; i < components; ++i) d2 += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(d2) * (kind == AttributeKind::kTexCoord ? 1024 : 255);
}

// The coarse surface's nearest-face queries. Coincident faces (a
// double-sided sheet: the same corners both ways round) are equally near:
// among the faces within a rounding tolerance of the nearest, the one
// facing the sample's way wins (as a viewer culling back faces sees it).
class CoarseSurface {
 public:
  CoarseSurface(const DecodedMesh& m, double min_double_area) : index_(Surface(m, min_double_area, &surface_, &mesh_face_)) {
    if (surface_.faces.empty()) return;
    Vec3 lo = surface_.positions[surface_.faces[0][0]], hi = lo;
    for (const Triangle& t : surface_.faces)
      for (uint32_t v : t)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], surface_.positions[v][k]), hi[k] = std::max(hi[k], surface_.positions[v][k]);
    const Vec3 extent = Sub(hi, lo);
    tolerance_ = 1e-5 * std::sqrt(Dot(extent, extent));
    for (uint32_t f = 0; f < surface_.faces.size(); ++f) {
      const Triangle& t = surface_.faces[f];
      by_corners_[Corners(surface_.positions[t[0]], surface_.positions[t[1]], surface_.positions[t[2]])].push_back(f);
    }
  }
  bool empty() const { return surface_.faces.empty(); }

  // A face with the corners a, b, c (in any order) facing the way of
  // `normal`, or UINT32_MAX: where the coarse surface has the sample's own
  // face, that face (coincident ones facing the same way may carry other
  // values: some CAD models overlap faces).
  uint32_t SameFace(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& normal) const {
    auto it = by_corners_.find(Corners(a, b, c));
    if (it == by_corners_.end()) return UINT32_MAX;
    for (uint32_t f : it->second)
      if (Dot(FaceNormal(f), normal) > 0) return f;
    return UINT32_MAX;
  }
  // The nearest face to p (an index for Weights and MeshFace), preferring
  // on a tie one whose normal is on the side of `normal` (the sample
  // face's).
  uint32_t Nearest(const Vec3& p, const Vec3& normal, uint32_t hint) const {
    const TriangleBvh::Hit hit = index_.Nearest(p, hint);
    if (Dot(FaceNormal(hit.face), normal) >= 0) return hit.face;
    // The nearest faces facing the other way: look for an equally near one
    // facing this way among the faces near p.
    const double reach = std::sqrt(hit.distance2) + tolerance_;
    uint32_t best = hit.face;
    double best2 = INFINITY;
    BuildBuckets();
    ForFacesNear(p, reach, [&](uint32_t f) {
      if (Dot(FaceNormal(f), normal) < 0) return;
      const double d2 = index_.FaceDistance2(p, f);
      if (d2 <= reach * reach && d2 < best2) best2 = d2, best = f;
    });
    return best;
  }
  uint32_t MeshFace(uint32_t face) const { return mesh_face_[face]; }
  // The weights of the point of `face` (Nearest's) nearest p.
  void Weights(const Vec3& p, uint32_t face, double w[3]) const {
    const Triangle& t = surface_.faces[face];
    NearestBarycentric(p, surface_.positions[t[0]], surface_.positions[t[1]], surface_.positions[t[2]], w);
  }

 private:
  // The faces of m whose cross product is longer than min_double_area,
  // and their indices in m.
  static const TriangleSurface& Surface(const DecodedMesh& m, double min_double_area, TriangleSurface* s,
                                        std::vector<uint32_t>* mesh_face) {
    for (size_t v = 0; v < m.vertex_count(); ++v) s->positions.push_back(Position(m, uint32_t(v)));
    for (size_t f = 0; f < m.face_count(); ++f) {
      const Triangle t{m.indices[3 * f], m.indices[3 * f + 1], m.indices[3 * f + 2]};
      if (DoubleArea(s->positions[t[0]], s->positions[t[1]], s->positions[t[2]]) <= min_double_area) continue;
      s->faces.push_back(t);
      mesh_face->push_back(uint32_t(f));
    }
    return *s;
  }
  using CornerKey = std::array<double, 9>;
  struct CornerKeyHash {
    size_t operator()(const CornerKey& k) const {
      size_t h = 0;
      for (double x : k) h = (h ^ std::hash<double>()(x)) * 0x100000001B3ull;
      return h;
    }
  };
  static CornerKey Corners(const Vec3& a, const Vec3& b, const Vec3& c) {
    std::array<Vec3, 3> sorted{a, b, c};
    std::sort(sorted.begin(), sorted.end());
    CornerKey key;
    for (int i = 0; i < 9; ++i) key[i] = sorted[i / 3][i % 3];
    return key;
  }
  Vec3 FaceNormal(uint32_t f) const {
    const Triangle& t = surface_.faces[f];
    const Vec3 &a = surface_.positions[t[0]], &b = surface_.positions[t[1]], &c = surface_.positions[t[2]];
    return Cross(Sub(b, a), Sub(c, a));
  }
  // Faces by the cubic cells their boxes overlap, built on first need (ties
  // are rare).
  void BuildBuckets() const {
    if (!cells_.empty()) return;
    Vec3 hi = lo_ = surface_.positions[surface_.faces[0][0]];
    for (const Vec3& p : surface_.positions)
      for (int k = 0; k < 3; ++k) lo_[k] = std::min(lo_[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    const Vec3 extent = Sub(hi, lo_);
    cell_ = std::max(std::sqrt(Dot(extent, extent)) / std::max(1.0, std::cbrt(double(surface_.faces.size()))), 1e-30);
    for (uint32_t f = 0; f < surface_.faces.size(); ++f) {
      int lo_cell[3], hi_cell[3];
      for (int k = 0; k < 3; ++k) {
        double a = INFINITY, b = -INFINITY;
        for (uint32_t v : surface_.faces[f]) a = std::min(a, surface_.positions[v][k]), b = std::max(b, surface_.positions[v][k]);
        lo_cell[k] = Cell(a, k), hi_cell[k] = Cell(b, k);
      }
      for (int x = lo_cell[0]; x <= hi_cell[0]; ++x)
        for (int y = lo_cell[1]; y <= hi_cell[1]; ++y)
          for (int z = lo_cell[2]; z <= hi_cell[2]; ++z) cells_[Key(x, y, z)].push_back(f);
    }
    stamp_.assign(surface_.faces.size(), 0);
  }
  int Cell(double v, int k) const { return static_cast<int>(std::floor((v - lo_[k]) / cell_)); }
  static uint64_t Key(int x, int y, int z) {
    return (uint64_t(uint32_t(x) & 0x1FFFFF) << 42) | (uint64_t(uint32_t(y) & 0x1FFFFF) << 21) | (uint32_t(z) & 0x1FFFFF);
  }
  template <typename Visit>
  void ForFacesNear(const Vec3& p, double r, const Visit& visit) const {
    ++round_;
    int lo_cell[3], hi_cell[3];
    for (int k = 0; k < 3; ++k) lo_cell[k] = Cell(p[k] - r, k), hi_cell[k] = Cell(p[k] + r, k);
    for (int x = lo_cell[0]; x <= hi_cell[0]; ++x)
      for (int y = lo_cell[1]; y <= hi_cell[1]; ++y)
        for (int z = lo_cell[2]; z <= hi_cell[2]; ++z) {
          auto it = cells_.find(Key(x, y, z));
          if (it == cells_.end()) continue;
          for (uint32_t f : it->second)
            if (stamp_[f] != round_) stamp_[f] = round_, visit(f);
        }
  }

  TriangleSurface surface_;
  std::vector<uint32_t> mesh_face_;  // each face's index in the decoded mesh
  TriangleBvh index_;
  double tolerance_ = 0;
  std::unordered_map<CornerKey, std::vector<uint32_t>, CornerKeyHash> by_corners_;
  mutable std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
  mutable Vec3 lo_{0, 0, 0};
  mutable double cell_ = 1;
  mutable std::vector<uint32_t> stamp_;
  mutable uint32_t round_ = 0;
};

}  // namespace

void NearestBarycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double w[3]) {
  // Inside: the projection onto the plane, when its weights are all >= 0.
  const Vec3 ab = Sub(b, a), ac = Sub(c, a), n = Cross(ab, ac);
  const double n2 = Dot(n, n);
  if (n2 > 0) {
    const Vec3 ap = Sub(p, a);
    const double wb = Dot(Cross(ap, ac), n) / n2, wc = Dot(Cross(ab, ap), n) / n2;
    if (wb >= 0 && wc >= 0 && wb + wc <= 1) {
      w[0] = 1 - wb - wc, w[1] = wb, w[2] = wc;
      return;
    }
  }
  // Otherwise the nearest point of an edge.
  const Vec3* corner[3] = {&a, &b, &c};
  double best = INFINITY;
  for (int e = 0; e < 3; ++e) {
    const int i = e, j = (e + 1) % 3;
    const double t = SegmentParameter(p, *corner[i], *corner[j]);
    Vec3 q;
    for (int k = 0; k < 3; ++k) q[k] = (1 - t) * (*corner[i])[k] + t * (*corner[j])[k];
    const double d2 = Dot(Sub(p, q), Sub(p, q));
    if (d2 < best) {
      best = d2;
      w[0] = w[1] = w[2] = 0;
      w[i] = 1 - t;
      w[j] = t;
    }
  }
}

std::vector<AttributeError> MeasureAttributeErrors(const DecodedMesh& full, const DecodedMesh& coarse,
                                                   const std::vector<AttributeInfo>& attributes, double min_double_area) {
  std::vector<AttributeError> out(attributes.size());
  for (size_t a = 0; a < attributes.size(); ++a) out[a].kind = attributes[a].kind;
  const CoarseSurface surface(coarse, min_double_area);
  if (surface.empty()) return out;
  // Each sample's weights in its full face and nearest coarse face.
  struct Sample {
    uint32_t full_face, coarse_face;
    double w_full[3], w_coarse[3];
  };
  std::vector<Sample> samples;
  uint32_t hint = UINT32_MAX;
  for (size_t f = 0; f < full.face_count(); ++f) {
    const uint32_t* corners = &full.indices[3 * f];
    const Vec3 p[3] = {Position(full, corners[0]), Position(full, corners[1]), Position(full, corners[2])};
    const Vec3 normal = Cross(Sub(p[1], p[0]), Sub(p[2], p[0]));
    if (std::sqrt(Dot(normal, normal)) <= min_double_area) continue;
    const uint32_t same = surface.SameFace(p[0], p[1], p[2], normal);
    for (int k = 0; k < 3; ++k) {
      Sample s;
      s.full_face = uint32_t(f);
      for (int i = 0; i < 3; ++i) s.w_full[i] = (i == k ? 1 - kCornerInset : 0) + kCornerInset / 3;
      Vec3 at;
      for (int i = 0; i < 3; ++i) at[i] = s.w_full[0] * p[0][i] + s.w_full[1] * p[1][i] + s.w_full[2] * p[2][i];
      const uint32_t face = same != UINT32_MAX ? same : (hint = surface.Nearest(at, normal, hint));
      surface.Weights(at, face, s.w_coarse);
      s.coarse_face = surface.MeshFace(face);
      samples.push_back(s);
    }
  }
  for (size_t a = 0; a < attributes.size(); ++a) {
    AttributeError& result = out[a];
    int components = 0, coarse_components = 0;
    const std::vector<float>& values = Values(full, result.kind, &components);
    const std::vector<float>& coarse_values = Values(coarse, result.kind, &coarse_components);
    if (components == 0 || components != coarse_components) continue;
    for (const Sample& s : samples) {
      const double e = Error(result.kind, components, Interpolate(coarse_values, components, &coarse.indices[3 * size_t(s.coarse_face)], s.w_coarse),
                             Interpolate(values, components, &full.indices[3 * size_t(s.full_face)], s.w_full));
      ++result.samples;
      result.max = std::max(result.max, e);
      result.sum2 += e * e;
    }
  }
  return out;
}

}  // namespace vdpm::bench
