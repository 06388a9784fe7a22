#include "codec/partition/error_bounds.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <queue>

namespace vdpm {
namespace {

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 Mid(const Vec3& a, const Vec3& b) { return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2}; }
Vec3 Centroid(const Vec3& a, const Vec3& b, const Vec3& c) {
  return {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
}

double PointSegment2(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = Sub(b, a), ap = Sub(p, a);
  const double len2 = Dot(ab, ab);
  double t = len2 > 0 ? Dot(ap, ab) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec3 d{ap[0] - t * ab[0], ap[1] - t * ab[1], ap[2] - t * ab[2]};
  return Dot(d, d);
}

// The farthest any point of triangle abc lies from its nearest corner: the
// circumradius when no angle is obtuse, else half the longest side (the
// corners' Voronoi cells then meet the longest side within half of it).
double CoveringRadius(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double ea = Dot(Sub(b, c), Sub(b, c)), eb = Dot(Sub(c, a), Sub(c, a)), ec = Dot(Sub(a, b), Sub(a, b));
  const double longest = std::max({ea, eb, ec});
  if (2 * longest >= ea + eb + ec) return std::sqrt(longest) / 2;  // longest^2 >= sum of the other two
  const Vec3 n = Cross(Sub(b, a), Sub(c, a));
  const double twice_area = std::sqrt(Dot(n, n));
  if (!(twice_area > 0)) return std::sqrt(longest) / 2;
  return std::sqrt(ea * eb * ec) / (2 * twice_area);
}

// Squared distance from p to the box [lo, hi] (each float exactly a double).
template <typename Box>
double BoxDistance2(const Vec3& p, const Box& box) {
  // Branch free (the boxes' tests are unpredictable): lo - p and p - hi are
  // not both positive.
  const double dx = std::max(std::max(double(box.lo[0]) - p[0], p[0] - double(box.hi[0])), 0.0);
  const double dy = std::max(std::max(double(box.lo[1]) - p[1], p[1] - double(box.hi[1])), 0.0);
  const double dz = std::max(std::max(double(box.lo[2]) - p[2], p[2] - double(box.hi[2])), 0.0);
  return dx * dx + dy * dy + dz * dz;
}

// The binary32 values nearest to [lo, hi] that contain it.
template <typename Box>
Box OuterBox(const Vec3& lo, const Vec3& hi) {
  Box box;
  for (int k = 0; k < 3; ++k) {
    box.lo[k] = static_cast<float>(lo[k]);
    if (double(box.lo[k]) > lo[k]) box.lo[k] = std::nextafter(box.lo[k], -INFINITY);
    box.hi[k] = static_cast<float>(hi[k]);
    if (double(box.hi[k]) < hi[k]) box.hi[k] = std::nextafter(box.hi[k], INFINITY);
  }
  return box;
}

// The corners in lexicographic order, -0 as +0 (so that equal triples have
// equal bits).
std::array<Vec3, 3> SortedCorners(const Vec3& a, const Vec3& b, const Vec3& c) {
  std::array<Vec3, 3> key{a, b, c};
  for (Vec3& v : key)
    for (double& x : v) x += 0.0;
  if (key[1] < key[0]) std::swap(key[0], key[1]);
  if (key[2] < key[1]) std::swap(key[1], key[2]);
  if (key[1] < key[0]) std::swap(key[0], key[1]);
  return key;
}

// A position's hash, -0 as +0 (equal positions, equal hashes).
uint64_t PointHash(const Vec3& p) {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  for (double x : p) {
    x += 0.0;
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    h = (h ^ bits) * 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  return h;
}

uint64_t KeyHash(const std::array<Vec3, 3>& key) {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  for (const Vec3& v : key)
    for (double x : v) {
      uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      h = (h ^ bits) * 0xff51afd7ed558ccdull;
      h ^= h >> 32;
    }
  return h;
}

inline double TriangleDistance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the triangle's corners, edges and face, in turn.
  const Vec3 ab = Sub(b, a), ac = Sub(c, a), ap = Sub(p, a);
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return Dot(ap, ap);
  const Vec3 bp = Sub(p, b);
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return Dot(bp, bp);
  const Vec3 cp = Sub(p, c);
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return Dot(cp, cp);
  const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return PointSegment2(p, a, b);
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return PointSegment2(p, a, c);
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return PointSegment2(p, b, c);
  const double denom = va + vb + vc;
  if (!(denom > 0))  // degenerate: the nearest of its sides
    return std::min({PointSegment2(p, a, b), PointSegment2(p, b, c), PointSegment2(p, a, c)});
  const double v = vb / denom, w = vc / denom;
  const Vec3 q{ap[0] - ab[0] * v - ac[0] * w, ap[1] - ab[1] * v - ac[1] * w, ap[2] - ab[2] * v - ac[2] * w};
  return Dot(q, q);
}

}  // namespace

double PointTriangleDistance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return TriangleDistance2(p, a, b, c);
}

TriangleBvh::TriangleBvh(const TriangleSurface& surface) : surface_(surface) {
  const auto& P = surface.positions;
  const auto& F = surface.faces;
  order_.resize(F.size());
  std::iota(order_.begin(), order_.end(), 0u);
  // Open addressing, at most half full.
  size_t table_size = 2;
  while (table_size < 2 * F.size()) table_size *= 2;
  key_table_.assign(table_size, UINT32_MAX);
  for (uint32_t f = 0; f < F.size(); ++f) {
    size_t h = KeyHash(SortedCorners(P[F[f][0]], P[F[f][1]], P[F[f][2]])) & (table_size - 1);
    while (key_table_[h] != UINT32_MAX) h = (h + 1) & (table_size - 1);
    key_table_[h] = f;
  }
  // Each distinct corner position once, as the first corner (3 f + k) at it.
  size_t corner_size = 2;
  while (corner_size < 2 * P.size()) corner_size *= 2;
  corner_table_.assign(corner_size, UINT32_MAX);
  for (uint32_t f = 0; f < F.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3& q = P[F[f][k]];
      size_t h = PointHash(q) & (corner_size - 1);
      bool present = false;
      for (; corner_table_[h] != UINT32_MAX; h = (h + 1) & (corner_size - 1)) {
        const uint32_t c = corner_table_[h];
        if (P[F[c / 3][c % 3]] == q) {
          present = true;
          break;
        }
      }
      if (!present) corner_table_[h] = 3 * f + static_cast<uint32_t>(k);
    }
  if (F.empty()) return;
  std::vector<Vec3> centre(F.size());
  for (size_t f = 0; f < F.size(); ++f) centre[f] = Centroid(P[F[f][0]], P[F[f][1]], P[F[f][2]]);
  // Top-down: split each node's faces at the median centroid along the box's
  // longest side (ties by face index, so the tree is the same everywhere).
  pairs_.reserve(F.size() / 4 + 2);
  pairs_.push_back({{{Box{}, 0, static_cast<uint32_t>(F.size())}, {Box{}, 0, 0}}});  // the root, and no node
  std::vector<uint32_t> pending{0};
  constexpr uint32_t kLeafFaces = 4;
  while (!pending.empty()) {
    const uint32_t n = pending.back();
    pending.pop_back();
    const uint32_t first = NodeAt(n).first, count = NodeAt(n).count;
    Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t i = first; i < first + count; ++i)
      for (uint32_t v : F[order_[i]])
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], P[v][k]), hi[k] = std::max(hi[k], P[v][k]);
    NodeAt(n).box = OuterBox<Box>(lo, hi);
    if (count <= kLeafFaces) continue;
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    const uint32_t half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](uint32_t x, uint32_t y) {
                       return centre[x][axis] != centre[y][axis] ? centre[x][axis] < centre[y][axis] : x < y;
                     });
    const uint32_t left = static_cast<uint32_t>(2 * pairs_.size());
    pairs_.push_back({{{Box{}, first, half}, {Box{}, first + half, count - half}}});
    NodeAt(n).first = left;
    NodeAt(n).count = 0;
    pending.push_back(left);
    pending.push_back(left + 1);
  }
  slot_.resize(F.size());
  face_boxes_.resize(F.size());
  // Corners in binary32 when that is exact (grid coordinates are): half the
  // memory the distance tests read.
  corners_are_float_ = true;
  for (const Triangle& t : F)
    for (uint32_t v : t)
      for (double x : P[v]) corners_are_float_ = corners_are_float_ && double(static_cast<float>(x)) == x;
  if (corners_are_float_) float_corners_.resize(F.size());
  else corners_.resize(F.size());
  for (uint32_t i = 0; i < F.size(); ++i) {
    const Triangle& t = F[order_[i]];
    slot_[order_[i]] = i;
    FaceCorners c{P[t[0]], P[t[1]], P[t[2]]};
    if (corners_are_float_) {
      for (int k = 0; k < 3; ++k) {
        float_corners_[i].a[k] = static_cast<float>(c.a[k]);
        float_corners_[i].b[k] = static_cast<float>(c.b[k]);
        float_corners_[i].c[k] = static_cast<float>(c.c[k]);
      }
    } else {
      corners_[i] = c;
    }
    Vec3 lo, hi;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min({c.a[k], c.b[k], c.c[k]});
      hi[k] = std::max({c.a[k], c.b[k], c.c[k]});
    }
    face_boxes_[i] = OuterBox<Box>(lo, hi);
  }
}

TriangleBvh::FaceCorners TriangleBvh::CornersAt(uint32_t slot) const {
  if (!corners_are_float_) return corners_[slot];
  const FloatCorners& f = float_corners_[slot];
  return {Vec3{f.a[0], f.a[1], f.a[2]}, Vec3{f.b[0], f.b[1], f.b[2]}, Vec3{f.c[0], f.c[1], f.c[2]}};
}

namespace {

// TriangleDistance2 of corners kept in binary32 (each exactly a double).
template <typename FloatCorners>
inline double FloatTriangleDistance2(const Vec3& p, const FloatCorners& f) {
  return TriangleDistance2(p, Vec3{f.a[0], f.a[1], f.a[2]}, Vec3{f.b[0], f.b[1], f.b[2]}, Vec3{f.c[0], f.c[1], f.c[2]});
}

}  // namespace

double TriangleBvh::FaceDistance2(const Vec3& p, uint32_t face) const {
  const uint32_t slot = slot_[face];
  if (corners_are_float_) return FloatTriangleDistance2(p, float_corners_[slot]);
  const FaceCorners& t = corners_[slot];
  return TriangleDistance2(p, t.a, t.b, t.c);
}

TriangleBvh::Hit TriangleBvh::Nearest(const Vec3& p, uint32_t hint) const {
  Hit best{INFINITY, UINT32_MAX};
  if (pairs_.empty()) return best;
  if (hint < order_.size()) best = {FaceDistance2(p, hint), hint};
  // Depth first, the nearer child first; a node no nearer than the best
  // face so far is skipped. Each entry carries its box's distance, computed
  // once when it is pushed.
  struct Entry {
    double distance2;
    uint32_t node;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {BoxDistance2(p, NodeAt(0).box), 0};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.distance2 >= best.distance2) continue;
    const Node& node = NodeAt(entry.node);
    if (node.count > 0) {
      for (uint32_t i = node.first; i < node.first + node.count; ++i) {
        if (BoxDistance2(p, face_boxes_[i]) >= best.distance2) continue;  // cheap: no nearer than its box
        const double d2 = corners_are_float_ ? FloatTriangleDistance2(p, float_corners_[i])
                                             : TriangleDistance2(p, corners_[i].a, corners_[i].b, corners_[i].c);
        if (d2 < best.distance2) best = {d2, order_[i]};
      }
      continue;
    }
    const Node& left = NodeAt(node.first);
    const Node& right = NodeAt(node.first + 1);
    const double dl = BoxDistance2(p, left.box);
    const double dr = BoxDistance2(p, right.box);
    // The depth is about log2(faces / 4) + 1, far below the stack's size.
    // A child no nearer than the best face is not pushed (the best only
    // shrinks: it would be skipped when popped).
    const Entry near = dl <= dr ? Entry{dl, node.first} : Entry{dr, node.first + 1};
    const Entry far = dl <= dr ? Entry{dr, node.first + 1} : Entry{dl, node.first};
    if (far.distance2 < best.distance2) stack[top++] = far;
    if (near.distance2 < best.distance2) stack[top++] = near;
  }
  return best;
}

TriangleBvh::Key TriangleBvh::FaceKey(uint32_t face) const {
  const FaceCorners c = CornersAt(slot_[face]);
  return SortedCorners(c.a, c.b, c.c);
}

uint32_t TriangleBvh::FaceAtCorner(const Vec3& p) const {
  const auto& P = surface_.positions;
  const auto& F = surface_.faces;
  const size_t mask = corner_table_.size() - 1;
  for (size_t h = PointHash(p) & mask; corner_table_[h] != UINT32_MAX; h = (h + 1) & mask) {
    const uint32_t c = corner_table_[h];
    if (P[F[c / 3][c % 3]] == p) return c / 3;
  }
  return UINT32_MAX;
}

bool TriangleBvh::HasFace(const Vec3& a, const Vec3& b, const Vec3& c) const {
  const Key key = SortedCorners(a, b, c);
  const size_t mask = key_table_.size() - 1;
  for (size_t h = KeyHash(key) & mask; key_table_[h] != UINT32_MAX; h = (h + 1) & mask)
    if (FaceKey(key_table_[h]) == key) return true;
  return false;
}

namespace {

// The largest, over a triangle, of min over t of sum_i lambda_i a[t][i]
// (lambda the barycentric coordinates): the lower envelope of k linear
// functions is concave and piecewise linear, so its maximum is at a corner,
// where two functions meet on a side, or where three meet inside; all are
// tried. Returns `cap` as soon as the maximum is known to reach it (the
// caller takes the smaller of the two), else the maximum.
double EnvelopeMax(const double (*a)[3], int k, double cap) {
  auto at = [&](const double l[3]) {
    double v = INFINITY;
    for (int t = 0; t < k; ++t) v = std::min(v, a[t][0] * l[0] + a[t][1] * l[1] + a[t][2] * l[2]);
    return v;
  };
  double best = 0;
  for (int i = 0; i < 3; ++i) {  // at a corner, each function is its corner value
    double v = INFINITY;
    for (int t = 0; t < k; ++t) v = std::min(v, a[t][i]);
    best = std::max(best, v);
  }
  if (best >= cap) return cap;
  // A point where functions s and t meet is tried only if s is above the
  // best there: the envelope is at most s.
  for (int s = 0; s < k; ++s)
    for (int t = s + 1; t < k; ++t) {
      const double g[3] = {a[s][0] - a[t][0], a[s][1] - a[t][1], a[s][2] - a[t][2]};
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        if (!(g[i] * g[j] < 0)) continue;
        double l[3] = {0, 0, 0};
        const double u = g[i] / (g[i] - g[j]);
        l[i] = 1 - u, l[j] = u;
        if (a[s][0] * l[0] + a[s][1] * l[1] + a[s][2] * l[2] <= best) continue;
        best = std::max(best, at(l));
        if (best >= cap) return cap;
      }
      for (int r = t + 1; r < k; ++r) {
        const Vec3 h{a[s][0] - a[r][0], a[s][1] - a[r][1], a[s][2] - a[r][2]};
        Vec3 l = Cross({g[0], g[1], g[2]}, h);
        const double sum = l[0] + l[1] + l[2];
        if (!(std::abs(sum) > 0)) continue;
        for (double& x : l) x /= sum;
        if (l[0] < 0 || l[1] < 0 || l[2] < 0) continue;
        if (a[s][0] * l[0] + a[s][1] * l[1] + a[s][2] * l[2] <= best) continue;
        best = std::max(best, at(l.data()));
        if (best >= cap) return cap;
      }
    }
  return best;
}

// A triangle of one surface (part of a face) with candidate faces of the
// other surface and the distances of its corners to each: the corners'
// distances to the other surface are at most the smallest of these.
struct Piece {
  static constexpr int kMaxCandidates = 4;
  double upper;        // no point of the triangle is farther than this
  Vec3 p[3];
  uint32_t face[kMaxCandidates];
  double a[kMaxCandidates][3];  // a[t][i]: distance from p[i] to face[t]
  uint32_t count;
  uint32_t direction;  // 0: a's piece measured to b, 1: b's to a
};

class Refiner {
 public:
  Refiner(const TriangleBvh* to[2], const HausdorffOptions& options) : to_{to[0], to[1]}, options_(options) {}

  double tolerance() const { return std::max(options_.relative_tolerance * lower_, options_.absolute_tolerance); }
  // A piece is settled once its bound is at most this.
  double settle() const { return std::max(lower_ + tolerance(), options_.floor); }
  void SeeDistance(double d) { lower_ = std::max(lower_, d); }
  double lower() const { return lower_; }

  // Adds face f to the piece's candidates (if new), replacing, when they
  // are as many as they may be, the one farthest from the corners.
  void AddCandidate(Piece* piece, uint32_t f) const {
    if (f == UINT32_MAX || std::find(piece->face, piece->face + piece->count, f) != piece->face + piece->count) return;
    uint32_t slot = piece->count;
    if (slot == Piece::kMaxCandidates) {
      double worst = -1;
      for (uint32_t t = 0; t < piece->count; ++t) {
        const double sum = piece->a[t][0] + piece->a[t][1] + piece->a[t][2];
        if (sum > worst) worst = sum, slot = t;
      }
    } else {
      ++piece->count;
    }
    piece->face[slot] = f;
    for (int i = 0; i < 3; ++i) piece->a[slot][i] = std::sqrt(to_[piece->direction]->FaceDistance2(piece->p[i], f));
  }

  // Settles a piece whose Lipschitz bound `upper` is small enough; false
  // when it is not (the piece then goes through Add).
  bool TrySettle(double upper) {
    if (upper > settle()) return false;
    settled_ = std::max(settled_, upper);
    return true;
  }

  // Bounds `piece` (corners, candidates and their distances, direction
  // set), then settles it or keeps it for refinement.
  void Add(Piece piece) {
    double corner[3] = {INFINITY, INFINITY, INFINITY};
    for (uint32_t t = 0; t < piece.count; ++t)
      for (int i = 0; i < 3; ++i) corner[i] = std::min(corner[i], piece.a[t][i]);
    // Lipschitz, from the corners' distances (bounded by the candidates').
    double upper = std::max({corner[0], corner[1], corner[2]}) + CoveringRadius(piece.p[0], piece.p[1], piece.p[2]);
    // Convexity: each candidate's distance is below its interpolation.
    if (upper > settle()) upper = std::min(upper, EnvelopeMax(piece.a, static_cast<int>(piece.count), upper));
    if (upper > settle()) {
      // The centroid, measured exactly: a distance attained, and its nearest
      // face, the likeliest to hold the middle, as a candidate.
      // The hint: the candidate nearest to the corners on average.
      uint32_t hint = 0;
      for (uint32_t t = 1; t < piece.count; ++t)
        if (piece.a[t][0] + piece.a[t][1] + piece.a[t][2] < piece.a[hint][0] + piece.a[hint][1] + piece.a[hint][2]) hint = t;
      const TriangleBvh::Hit hit =
          to_[piece.direction]->Nearest(Centroid(piece.p[0], piece.p[1], piece.p[2]), piece.face[hint]);
      SeeDistance(std::sqrt(hit.distance2));
      AddCandidate(&piece, hit.face);
      upper = std::min(upper, EnvelopeMax(piece.a, static_cast<int>(piece.count), upper));
    }
    piece.upper = upper;
    if (upper <= settle()) {
      settled_ = std::max(settled_, upper);
      return;
    }
    pending_.push_back(piece);
  }

  // Splits pending pieces, depth first, until every bound is within the tolerance
  // of the largest distance seen, or the split budget is spent. Returns the
  // bound.
  double Finish() {
    size_t splits = 0;
    // Depth first (the pieces of one face, then the next): the queries of
    // consecutive pieces are near each other. The corners and the
    // centroids of every face were measured before, so the largest distance
    // settled against is close to its final value already.
    while (!pending_.empty()) {
      const Piece piece = pending_.back();
      pending_.pop_back();
      if (piece.upper <= settle() || splits >= options_.max_refinements) {
        settled_ = std::max(settled_, piece.upper);
        continue;
      }
      ++splits;
      Split(piece);
    }
    return std::max({lower_, settled_, options_.floor});
  }

 private:
  // In two at the midpoint of the longest side; the children keep the candidates.
  void Split(const Piece& piece) {
    const TriangleBvh& to = *to_[piece.direction];
    int longest = 0;  // side p[i] p[i+1]
    double longest2 = -1;
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = Sub(piece.p[(i + 1) % 3], piece.p[i]);
      if (Dot(e, e) > longest2) longest2 = Dot(e, e), longest = i;
    }
    const int i0 = longest, i1 = (longest + 1) % 3;
    const Vec3 m = Mid(piece.p[i0], piece.p[i1]);
    double am[Piece::kMaxCandidates];
    for (uint32_t t = 0; t < piece.count; ++t) am[t] = std::sqrt(to.FaceDistance2(m, piece.face[t]));
    for (int child = 0; child < 2; ++child) {
      Piece q = piece;
      const int replaced = child == 0 ? i1 : i0;  // the midpoint takes one end's place
      q.p[replaced] = m;
      for (uint32_t t = 0; t < piece.count; ++t) q.a[t][replaced] = am[t];
      Add(q);
    }
  }

  const TriangleBvh* to_[2];
  HausdorffOptions options_;
  double lower_ = 0, settled_ = 0;
  std::vector<Piece> pending_;  // unsettled pieces, a stack
};

}  // namespace

HausdorffBounds HausdorffDistanceBounds(const TriangleSurface& a, const TriangleBvh& b_index,
                                        const HausdorffOptions& options) {
  const TriangleSurface& b = b_index.surface();
  if (a.faces.empty() || b.faces.empty())
    return a.faces.empty() && b.faces.empty() ? HausdorffBounds{0, 0} : HausdorffBounds{0, INFINITY};
  const TriangleBvh a_index(a);
  return HausdorffDistanceBounds(a_index, b_index, options, nullptr);
}

HausdorffBounds HausdorffDistanceBounds(const TriangleBvh& a_index, const TriangleBvh& b_index,
                                        const HausdorffOptions& options, const TriangleBvh* within_floor) {
  const TriangleSurface& a = a_index.surface();
  const TriangleSurface& b = b_index.surface();
  if (a.faces.empty() || b.faces.empty())
    return a.faces.empty() && b.faces.empty() ? HausdorffBounds{0, 0} : HausdorffBounds{0, INFINITY};
  const TriangleSurface* from[2] = {&a, &b};
  const TriangleBvh* to[2] = {&b_index, &a_index};
  // Faces of one surface that are faces of the other lie on it: skipped.
  std::vector<std::vector<uint32_t>> open(2);
  for (int dir = 0; dir < 2; ++dir) {
    const auto& P = from[dir]->positions;
    for (uint32_t f = 0; f < from[dir]->faces.size(); ++f) {
      const Triangle& t = from[dir]->faces[f];
      if (to[dir]->HasFace(P[t[0]], P[t[1]], P[t[2]])) continue;
      // The caller's promise: within the floor, which the result takes anyway.
      if (dir == 0 && within_floor && within_floor->HasFace(P[t[0]], P[t[1]], P[t[2]])) continue;
      open[dir].push_back(f);
    }
  }
  if (open[0].empty() && open[1].empty()) return {0, 0};
  // Exact distances of the open faces' corners first: the largest is the
  // first lower bound, against which faces are settled.
  std::vector<std::vector<TriangleBvh::Hit>> corner(2);
  Refiner refiner(to, options);
  for (int dir = 0; dir < 2; ++dir) {
    const auto& P = from[dir]->positions;
    corner[dir].assign(P.size(), {-1, UINT32_MAX});
    uint32_t hint = UINT32_MAX;
    for (uint32_t f : open[dir])
      for (uint32_t v : from[dir]->faces[f]) {
        if (corner[dir][v].distance2 >= 0) continue;
        // A vertex of the other surface is on it: distance 0, no search.
        const uint32_t at = to[dir]->FaceAtCorner(P[v]);
        corner[dir][v] = at != UINT32_MAX ? TriangleBvh::Hit{0, at} : to[dir]->Nearest(P[v], hint);
        hint = corner[dir][v].face;
        refiner.SeeDistance(std::sqrt(corner[dir][v].distance2));
      }
  }
  for (uint32_t dir = 0; dir < 2; ++dir) {
    const auto& P = from[dir]->positions;
    for (uint32_t f : open[dir]) {
      const Triangle& t = from[dir]->faces[f];
      // Lipschitz from the corners' exact distances first: most faces settle
      // so, without the candidates' distances (Add would find the same bound:
      // the candidates include each corner's nearest face).
      const double farthest_corner = std::sqrt(
          std::max({corner[dir][t[0]].distance2, corner[dir][t[1]].distance2, corner[dir][t[2]].distance2}));
      if (refiner.TrySettle(farthest_corner + CoveringRadius(P[t[0]], P[t[1]], P[t[2]]))) continue;
      // One nearest face for all three corners: the distance to it, convex,
      // is at most its largest corner value on the whole face (what Add's
      // envelope of that single candidate gives).
      const uint32_t f0 = corner[dir][t[0]].face;
      if (f0 == corner[dir][t[1]].face && f0 == corner[dir][t[2]].face && refiner.TrySettle(farthest_corner)) continue;
      Piece piece;
      piece.direction = dir;
      piece.count = 0;
      for (int k = 0; k < 3; ++k) piece.p[k] = P[t[k]];
      for (int k = 0; k < 3; ++k) refiner.AddCandidate(&piece, corner[dir][from[dir]->faces[f][k]].face);
      refiner.Add(piece);
    }
  }
  const double upper = refiner.Finish();
  return {refiner.lower(), upper};
}

HausdorffBounds HausdorffDistanceBounds(const TriangleSurface& a, const TriangleSurface& b,
                                        const HausdorffOptions& options) {
  const TriangleBvh b_index(b);
  return HausdorffDistanceBounds(a, b_index, options);
}

uint32_t QuantizeErrorBoundUp(double grid_steps) {
  if (grid_steps == 0) return 0;
  // The margin covers the rounding of the distances (coordinates below 2^24,
  // squared sums exact to about 2^-52 of their size).
  const double units = grid_steps * 16 * (1 + 1e-9) + 1e-6;
  if (!(units < 4294967295.0)) return UINT32_MAX;
  return static_cast<uint32_t>(std::ceil(units));
}

TriangleSurface GridSurface(const std::vector<GridPos>& positions, const std::vector<Triangle>& faces) {
  TriangleSurface s;
  s.positions.reserve(positions.size());
  for (const GridPos& q : positions) s.positions.push_back({double(q[0]), double(q[1]), double(q[2])});
  s.faces = faces;
  return s;
}

LeafErrorBounds::LeafErrorBounds(const std::vector<GridPos>& full_positions, const std::vector<Triangle>& full_faces,
                                 const HausdorffOptions& options)
    : full_(GridSurface(full_positions, full_faces)), full_index_(full_), options_(options) {}

void LeafErrorBounds::AddResolution(const std::vector<GridPos>& positions, const std::vector<Triangle>& faces) {
  resolutions_.push_back(GridSurface(positions, faces));
}

void LeafErrorBounds::AddFullResolution() { resolutions_.emplace_back(); full_added_ = true; }

std::vector<uint32_t> LeafErrorBounds::Quantized() const {
  // Finest first: a resolution's bound need not be refined below the next
  // finer one's, which the non-increasing sequence takes anyway; and the
  // faces it shares with the next finer resolution are within that bound
  // of the full surface already.
  std::vector<uint32_t> out(resolutions_.size());
  double later = 0;
  std::unique_ptr<TriangleBvh> finer;
  for (size_t i = resolutions_.size(); i-- > 0;) {
    if (!(full_added_ && i + 1 == resolutions_.size())) {
      HausdorffOptions options = options_;
      options.floor = std::max(options.floor, later);
      auto index = std::make_unique<TriangleBvh>(resolutions_[i]);
      later = std::max(later, HausdorffDistanceBounds(*index, full_index_, options, finer.get()).upper);
      finer = std::move(index);
    }
    out[i] = QuantizeErrorBoundUp(later);
  }
  return out;
}

}  // namespace vdpm
