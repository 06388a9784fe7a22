#include "codec/error_bounds.h"

#include <algorithm>
#include <cmath>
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

double BoxDistance2(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = p[k] < lo[k] ? lo[k] - p[k] : p[k] > hi[k] ? p[k] - hi[k] : 0;
    d2 += d * d;
  }
  return d2;
}

std::array<Vec3, 3> SortedCorners(const Vec3& a, const Vec3& b, const Vec3& c) {
  std::array<Vec3, 3> key{a, b, c};
  std::sort(key.begin(), key.end());
  return key;
}

}  // namespace

double PointTriangleDistance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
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

TriangleBvh::TriangleBvh(const TriangleSurface& surface) : surface_(surface) {
  const auto& P = surface.positions;
  const auto& F = surface.faces;
  order_.resize(F.size());
  std::iota(order_.begin(), order_.end(), 0u);
  keys_.reserve(F.size());
  for (const Triangle& t : F) keys_.push_back(SortedCorners(P[t[0]], P[t[1]], P[t[2]]));
  std::sort(keys_.begin(), keys_.end());
  if (F.empty()) return;
  std::vector<Vec3> centre(F.size());
  for (size_t f = 0; f < F.size(); ++f) centre[f] = Centroid(P[F[f][0]], P[F[f][1]], P[F[f][2]]);
  // Top-down: split each node's faces at the median centroid along the box's
  // longest side (ties by face index, so the tree is the same everywhere).
  nodes_.reserve(F.size() / 2 + 2);
  nodes_.push_back({{0, 0, 0}, {0, 0, 0}, 0, static_cast<uint32_t>(F.size())});
  std::vector<uint32_t> pending{0};
  constexpr uint32_t kLeafFaces = 4;
  while (!pending.empty()) {
    const uint32_t n = pending.back();
    pending.pop_back();
    const uint32_t first = nodes_[n].first, count = nodes_[n].count;
    Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t i = first; i < first + count; ++i)
      for (uint32_t v : F[order_[i]])
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], P[v][k]), hi[k] = std::max(hi[k], P[v][k]);
    nodes_[n].lo = lo;
    nodes_[n].hi = hi;
    if (count <= kLeafFaces) continue;
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    const uint32_t half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](uint32_t x, uint32_t y) {
                       return centre[x][axis] != centre[y][axis] ? centre[x][axis] < centre[y][axis] : x < y;
                     });
    const uint32_t left = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back({lo, hi, first, half});
    nodes_.push_back({lo, hi, first + half, count - half});
    nodes_[n].first = left;
    nodes_[n].count = 0;
    pending.push_back(left);
    pending.push_back(left + 1);
  }
}

double TriangleBvh::FaceDistance2(const Vec3& p, uint32_t face) const {
  const Triangle& t = surface_.faces[face];
  const auto& P = surface_.positions;
  return PointTriangleDistance2(p, P[t[0]], P[t[1]], P[t[2]]);
}

TriangleBvh::Hit TriangleBvh::Nearest(const Vec3& p, uint32_t hint) const {
  Hit best{INFINITY, UINT32_MAX};
  if (nodes_.empty()) return best;
  if (hint < surface_.faces.size()) best = {FaceDistance2(p, hint), hint};
  // Depth first, the nearer child first; a node no nearer than the best
  // face so far is skipped.
  uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (BoxDistance2(p, node.lo, node.hi) >= best.distance2) continue;
    if (node.count > 0) {
      for (uint32_t i = node.first; i < node.first + node.count; ++i) {
        const uint32_t f = order_[i];
        const double d2 = FaceDistance2(p, f);
        if (d2 < best.distance2) best = {d2, f};
      }
      continue;
    }
    const double dl = BoxDistance2(p, nodes_[node.first].lo, nodes_[node.first].hi);
    const double dr = BoxDistance2(p, nodes_[node.first + 1].lo, nodes_[node.first + 1].hi);
    // The depth is about log2(faces / 4) + 1, far below the stack's size.
    if (dl <= dr) {
      stack[top++] = node.first + 1;
      stack[top++] = node.first;
    } else {
      stack[top++] = node.first;
      stack[top++] = node.first + 1;
    }
  }
  return best;
}

bool TriangleBvh::HasFace(const Vec3& a, const Vec3& b, const Vec3& c) const {
  return std::binary_search(keys_.begin(), keys_.end(), SortedCorners(a, b, c));
}

namespace {

// A triangle of one surface (part of a face) with what is known of the
// distance of its points to the other surface.
struct Piece {
  double upper;     // no point of the triangle is farther than this
  Vec3 p[3];
  double d[3];      // exact distances of the corners
  uint32_t near[3];  // their nearest faces
  uint32_t best;    // the candidate face that gave `upper` by convexity (or UINT32_MAX)
  uint32_t direction;  // 0: a's piece measured to b, 1: b's to a
  bool operator<(const Piece& o) const { return upper < o.upper; }
};

class Refiner {
 public:
  Refiner(const TriangleBvh* to[2], const HausdorffOptions& options) : to_{to[0], to[1]}, options_(options) {}

  double tolerance() const { return std::max(options_.relative_tolerance * lower_, options_.absolute_tolerance); }
  void SeeDistance(double d) { lower_ = std::max(lower_, d); }
  double lower() const { return lower_; }

  // Completes `piece` (corners, their distances and nearest faces, the
  // direction set) with its bound, then settles it or queues it.
  void Add(Piece piece, uint32_t parent_best) {
    const TriangleBvh& to = *to_[piece.direction];
    double upper = std::max({piece.d[0], piece.d[1], piece.d[2]}) + CoveringRadius(piece.p[0], piece.p[1], piece.p[2]);
    piece.best = UINT32_MAX;
    uint32_t candidates[5] = {piece.near[0], piece.near[1], piece.near[2], parent_best, UINT32_MAX};
    auto try_candidates = [&](int count) {
      for (int i = 0; i < count; ++i) {
        const uint32_t f = candidates[i];
        if (f == UINT32_MAX || f == piece.best || (i > 0 && std::find(candidates, candidates + i, f) != candidates + i))
          continue;
        double worst2 = 0;
        for (int k = 0; k < 3 && worst2 < upper * upper; ++k) worst2 = std::max(worst2, to.FaceDistance2(piece.p[k], f));
        if (worst2 < upper * upper) upper = std::sqrt(worst2), piece.best = f;
      }
    };
    try_candidates(4);
    if (upper > lower_ + tolerance()) {
      // The centroid's nearest face is the likeliest to hold the whole piece.
      const TriangleBvh::Hit hit =
          to.Nearest(Centroid(piece.p[0], piece.p[1], piece.p[2]), piece.best != UINT32_MAX ? piece.best : piece.near[0]);
      SeeDistance(std::sqrt(hit.distance2));
      candidates[4] = hit.face;
      try_candidates(5);
    }
    piece.upper = upper;
    if (upper <= lower_ + tolerance())
      settled_ = std::max(settled_, upper);
    else
      queue_.push(piece);
  }

  // Splits the worst pieces until every bound is within the tolerance of
  // the largest distance seen. Returns the bound.
  double Finish() {
    size_t splits = 0;
    while (!queue_.empty()) {
      const Piece& top = queue_.top();
      if (top.upper <= lower_ + tolerance() || splits >= options_.max_refinements) {
        settled_ = std::max(settled_, top.upper);  // the largest left
        break;
      }
      const Piece piece = top;
      queue_.pop();
      ++splits;
      Split(piece);
    }
    return std::max(lower_, settled_);
  }

 private:
  void Split(const Piece& piece) {
    const TriangleBvh& to = *to_[piece.direction];
    Vec3 m[3];
    double dm[3];
    uint32_t nm[3];
    for (int k = 0; k < 3; ++k) {  // m[k]: midpoint of side p[k] p[k+1]
      m[k] = Mid(piece.p[k], piece.p[(k + 1) % 3]);
      const TriangleBvh::Hit hit = to.Nearest(m[k], piece.near[k]);
      dm[k] = std::sqrt(hit.distance2);
      nm[k] = hit.face;
      SeeDistance(dm[k]);
    }
    auto child = [&](const Vec3& a, double da, uint32_t na, const Vec3& b, double db, uint32_t nb, const Vec3& c,
                     double dc, uint32_t nc) {
      Piece q;
      q.p[0] = a, q.p[1] = b, q.p[2] = c;
      q.d[0] = da, q.d[1] = db, q.d[2] = dc;
      q.near[0] = na, q.near[1] = nb, q.near[2] = nc;
      q.direction = piece.direction;
      Add(q, piece.best);
    };
    child(piece.p[0], piece.d[0], piece.near[0], m[0], dm[0], nm[0], m[2], dm[2], nm[2]);
    child(m[0], dm[0], nm[0], piece.p[1], piece.d[1], piece.near[1], m[1], dm[1], nm[1]);
    child(m[2], dm[2], nm[2], m[1], dm[1], nm[1], piece.p[2], piece.d[2], piece.near[2]);
    child(m[0], dm[0], nm[0], m[1], dm[1], nm[1], m[2], dm[2], nm[2]);
  }

  const TriangleBvh* to_[2];
  HausdorffOptions options_;
  double lower_ = 0, settled_ = 0;
  std::priority_queue<Piece> queue_;
};

}  // namespace

HausdorffBounds HausdorffDistanceBounds(const TriangleSurface& a, const TriangleBvh& b_index,
                                        const HausdorffOptions& options) {
  const TriangleSurface& b = b_index.surface();
  if (a.faces.empty() || b.faces.empty())
    return a.faces.empty() && b.faces.empty() ? HausdorffBounds{0, 0} : HausdorffBounds{0, INFINITY};
  const TriangleBvh a_index(a);
  const TriangleSurface* from[2] = {&a, &b};
  const TriangleBvh* to[2] = {&b_index, &a_index};
  // Faces of one surface that are faces of the other lie on it: skipped.
  std::vector<std::vector<uint32_t>> open(2);
  for (int dir = 0; dir < 2; ++dir) {
    const auto& P = from[dir]->positions;
    for (uint32_t f = 0; f < from[dir]->faces.size(); ++f) {
      const Triangle& t = from[dir]->faces[f];
      if (!to[dir]->HasFace(P[t[0]], P[t[1]], P[t[2]])) open[dir].push_back(f);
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
        corner[dir][v] = to[dir]->Nearest(P[v], hint);
        hint = corner[dir][v].face;
        refiner.SeeDistance(std::sqrt(corner[dir][v].distance2));
      }
  }
  for (uint32_t dir = 0; dir < 2; ++dir) {
    const auto& P = from[dir]->positions;
    for (uint32_t f : open[dir]) {
      Piece piece;
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = from[dir]->faces[f][k];
        piece.p[k] = P[v];
        piece.d[k] = std::sqrt(corner[dir][v].distance2);
        piece.near[k] = corner[dir][v].face;
      }
      piece.direction = dir;
      refiner.Add(piece, UINT32_MAX);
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

double LeafErrorBounds::AddResolution(const std::vector<GridPos>& positions, const std::vector<Triangle>& faces) {
  bounds_.push_back(HausdorffDistanceBounds(GridSurface(positions, faces), full_index_, options_).upper);
  return bounds_.back();
}

void LeafErrorBounds::AddFullResolution() { bounds_.push_back(0); }

std::vector<uint32_t> LeafErrorBounds::Quantized() const {
  std::vector<uint32_t> out(bounds_.size());
  double later = 0;
  for (size_t i = bounds_.size(); i-- > 0;) {
    later = std::max(later, bounds_[i]);
    out[i] = QuantizeErrorBoundUp(later);
  }
  return out;
}

}  // namespace vdpm
