#include "codec/partition/simplify.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "codec/coding/attributes.h"
#include "codec/coding/layer_coding.h"

namespace vdpm {
namespace {

struct Quadric {
  double a[10] = {0};  // symmetric 4x4: xx xy xz xw yy yz yw zz zw ww
  double weight = 0;   // total area of the planes
  void AddPlane(double nx, double ny, double nz, double d, double w) {
    double p[4] = {nx, ny, nz, d};
    int i = 0;
    for (int r = 0; r < 4; ++r)
      for (int c = r; c < 4; ++c) a[i++] += w * p[r] * p[c];
    weight += w;
  }
  void Add(const Quadric& o) {
    for (int i = 0; i < 10; ++i) a[i] += o.a[i];
    weight += o.weight;
  }
  double Eval(const double x[3]) const {
    double v[4] = {x[0], x[1], x[2], 1};
    double s = 0;
    int i = 0;
    for (int r = 0; r < 4; ++r)
      for (int c = r; c < 4; ++c) s += (r == c ? 1 : 2) * a[i++] * v[r] * v[c];
    return std::max(s, 0.0);
  }
};

// Faces each way round a long fan that Legal tests first (Simplifier::Legal).
constexpr uint32_t kNearFaces = 8;

using V3 = std::array<double, 3>;
V3 ToV3(const GridPos& p) { return {double(p[0]), double(p[1]), double(p[2])}; }
V3 Sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 Cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double Dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

class Simplifier {
 public:
  Simplifier(const std::vector<GridPos>& positions, const std::vector<Triangle>& faces,
             const std::vector<SimplifyAttribute>& attributes)
      : pos_(positions), faces_(faces), alive_(faces.size(), true), vf_(positions.size()),
        removed_(positions.size(), false), locked_(positions.size(), false), quadric_(positions.size()) {
    for (const SimplifyAttribute& a : attributes) {
      const int corner_index = a.per_corner() ? static_cast<int>(cid_.size()) : -1;
      if (a.per_corner()) cid_.push_back(*a.corner_ids), per_face_.push_back(a.per_face);
      if (a.weight > 0 && a.values && a.components > 0) weighted_.push_back({&a, corner_index});
    }
    wedge_start_.resize(weighted_.size() + 1);
    for (uint32_t f = 0; f < faces_.size(); ++f)
      for (uint32_t v : faces_[f]) vf_[v].push_back(f);
    // Boundary (and hence locked) vertices: those on an edge with one face.
    std::unordered_map<uint64_t, int> edge_count;
    for (const Triangle& t : faces_)
      for (int k = 0; k < 3; ++k) {
        uint32_t a = t[k], b = t[(k + 1) % 3];
        ++edge_count[(uint64_t(std::min(a, b)) << 32) | std::max(a, b)];
      }
    for (const auto& [key, count] : edge_count)
      if (count == 1) locked_[key >> 32] = locked_[key & 0xFFFFFFFFu] = true;
    for (const Triangle& t : faces_) {
      V3 p0 = ToV3(pos_[t[0]]), p1 = ToV3(pos_[t[1]]), p2 = ToV3(pos_[t[2]]);
      V3 n = Cross(Sub(p1, p0), Sub(p2, p0));
      double len = std::sqrt(Dot(n, n));
      if (len == 0) continue;
      Quadric q;
      q.AddPlane(n[0] / len, n[1] / len, n[2] / len, -Dot(n, p0) / len, len / 2);
      for (uint32_t v : t) quadric_[v].Add(q);
    }
  }

  SimplifiedLeaf Run(const SimplifyOptions& options) {
    rate_weight_ = options.rate_weight;
    SimplifiedLeaf out;
    std::vector<Collapse> candidates;
    std::vector<uint32_t> touched(pos_.size(), 0);
    for (uint32_t pass = 1; pass <= options.max_passes; ++pass) {
      candidates.clear();
      CacheNeighbors();
      for (uint32_t v0 = 0; v0 < pos_.size(); ++v0) {
        if (removed_[v0] || locked_[v0]) continue;
        // The cheapest legal collapse, the first of equal cost: candidates
        // tested in that order, the first legal one (the same collapse as
        // testing, in neighbour order, each candidate cheaper than the best
        // so far, which at a cone's apex tested most of them at O(valence)
        // each).
        const Ring ring = RingOf(v0);
        if (!weighted_.empty()) FitWedges(v0);
        scored_.clear();
        for (uint32_t v1 : Cached(v0)) {
          scored_.emplace_back();
          Score(v0, v1, ring, &scored_.back());
        }
        order_.resize(scored_.size());
        for (uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
        std::sort(order_.begin(), order_.end(), [&](uint32_t a, uint32_t b) {
          return scored_[a].cost != scored_[b].cost ? scored_[a].cost < scored_[b].cost : a < b;
        });
        // With per-corner attributes the cheapest that moves the fewest seams.
        const Collapse* best = nullptr;
        for (uint32_t i : order_) {
          if (!Legal(&scored_[i])) continue;
          if (!best || scored_[i].seam_moves < best->seam_moves) best = &scored_[i];
          if (best->seam_moves == 0) break;
        }
        if (best) candidates.push_back(*best);
      }
      if (candidates.empty()) break;
      // Seams move only when nothing else is left to collapse.
      uint32_t fewest_moves = UINT32_MAX;
      for (const Collapse& c : candidates) fewest_moves = std::min(fewest_moves, c.seam_moves);
      if (fewest_moves == 0)
        candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                        [](const Collapse& c) { return c.seam_moves > 0; }),
                         candidates.end());
      std::sort(candidates.begin(), candidates.end(), [](const Collapse& a, const Collapse& b) {
        return a.cost != b.cost ? a.cost < b.cost : a.v0 < b.v0;
      });
      size_t considered = std::max<size_t>(1, static_cast<size_t>(candidates.size() * options.pass_fraction));
      std::vector<Collapse> accepted;
      for (size_t i = 0; i < considered; ++i) {
        const Collapse& c = candidates[i];
        // Independence: a collapse changes only the faces around v0. After
        // it, v1 and v1's new ring (which holds v0's old ring) are marked. A
        // later collapse of the pass whose v0 and v1 are both unmarked has
        // faces disjoint from every earlier one and a v1 whose ring is
        // unchanged: its legality, found before the pass, still holds. The
        // pass's vertex splits then move disjoint wedges, and no two of
        // their split vertices are neighbours in the coarser mesh, which is
        // what lets a layer chunk skip the flags of a split vertex's
        // neighbours (spec section 11).
        if (touched[c.v0] == pass || touched[c.v1] == pass) continue;
        Collapse applied = c;
        Apply(&applied);
        Neighbors(c.v1, &nb0_);
        touched[c.v0] = touched[c.v1] = pass;
        for (uint32_t w : nb0_) touched[w] = pass;
        accepted.push_back(applied);
      }
      out.passes.push_back(std::move(accepted));
    }
    out.base_corner_ids.resize(cid_.size());
    for (uint32_t f = 0; f < faces_.size(); ++f)
      if (alive_[f]) {
        out.base_faces.push_back(faces_[f]);
        for (size_t a = 0; a < cid_.size(); ++a)
          out.base_corner_ids[a].insert(out.base_corner_ids[a].end(), &cid_[a][3 * f], &cid_[a][3 * f + 3]);
      }
    out.removed = removed_;
    out.fan_ids = std::move(fan_ids_);
    return out;
  }

 private:
  // The attributes with a cost term, and their per-corner index in cid_ (-1: per vertex).
  struct WeightedAttribute {
    const SimplifyAttribute* attribute;
    int corner_index;
  };
  std::vector<WeightedAttribute> weighted_;
  // FitWedges: v0's wedges, attribute i's from wedge_start_[i], and v0's tangent plane.
  struct Wedge {
    uint32_t id = 0;
    double area = 0;
    double s0[4] = {0, 0, 0, 0};
    double m[3] = {0, 0, 0};  // sums of u u, u v, v v
    double r[4][2] = {};      // sums of (u, v) (s - s0)
    double g[4][2] = {};      // the gradient per component, in tangent coordinates
  };
  void Neighbors(uint32_t v, std::vector<uint32_t>* out) const {
    out->clear();
    for (uint32_t f : vf_[v])
      for (uint32_t w : faces_[f])
        if (w != v) out->push_back(w);
    std::sort(out->begin(), out->end());
    out->erase(std::unique(out->begin(), out->end()), out->end());
  }

  // Sorted distinct neighbours of every vertex as a pass starts: the mesh
  // does not change while the pass scores its candidates, and each list is
  // asked for once per neighbour.
  void CacheNeighbors() {
    cached_start_.assign(pos_.size() + 1, 0);
    cached_.clear();
    for (uint32_t v = 0; v < pos_.size(); ++v) {
      if (!removed_[v]) {
        Neighbors(v, &nb0_);
        cached_.insert(cached_.end(), nb0_.begin(), nb0_.end());
      }
      cached_start_[v + 1] = static_cast<uint32_t>(cached_.size());
    }
  }
  VertexRange Cached(uint32_t v) const { return {cached_.data() + cached_start_[v], cached_.data() + cached_start_[v + 1]}; }

  // The face with edge a -> b, looked for among the faces of whichever of a
  // and b has fewer (the mesh is an oriented manifold: at most one face
  // has it).
  uint32_t FaceWithDirectedEdge(uint32_t a, uint32_t b) const {
    for (uint32_t f : vf_[vf_[a].size() <= vf_[b].size() ? a : b])
      for (int k = 0; k < 3; ++k)
        if (faces_[f][k] == a && faces_[f][(k + 1) % 3] == b) return f;
    return UINT32_MAX;
  }

  static uint32_t Third(const Triangle& t, uint32_t a, uint32_t b) {
    for (uint32_t v : t)
      if (v != a && v != b) return v;
    return UINT32_MAX;
  }

  // The sum of v0's neighbours' positions and their count, once per v0 so
  // that scoring each of its collapses is O(1), not O(valence). Grid
  // positions are integers below 2^23, so every partial sum is exact in a
  // double and the sum of the neighbours other than v1, ring.sum - p1, is
  // the one summing them in any order gives.
  struct Ring {
    V3 sum{0, 0, 0};
    int count = 0;
  };
  Ring RingOf(uint32_t v0) const {
    Ring ring;
    for (uint32_t w : Cached(v0)) {
      const V3 p = ToV3(pos_[w]);
      for (int k = 0; k < 3; ++k) ring.sum[k] += p[k];
      ++ring.count;
    }
    return ring;
  }

  // The collapse's cost and error, whether or not it is legal; `ring` is
  // RingOf(v0), which holds v1.
  void Score(uint32_t v0, uint32_t v1, const Ring& ring, Collapse* c) const {
    c->v0 = v0;
    c->v1 = v1;
    Quadric q = quadric_[v0];
    q.Add(quadric_[v1]);
    const V3 target = ToV3(pos_[v1]);
    const double x[3] = {target[0], target[1], target[2]};
    const double quadric_error = q.Eval(x);
    c->cost = quadric_error + rate_weight_ * q.weight * PredictionError2(v0, v1, ring);
    if (!weighted_.empty()) c->cost += AttributeCost(v0, v1);
    // RMS distance to the planes the kept vertex now stands for.
    c->error = q.weight > 0 ? std::sqrt(quadric_error / q.weight) : 0;
  }

  static int CornerOf(const Triangle& t, uint32_t v) { return t[0] == v ? 0 : t[1] == v ? 1 : 2; }

  // Whether face f of c.v0 (not one of the two the collapse removes) stays
  // a valid face once c.v0 moves onto c.v1.
  bool FaceStaysValid(uint32_t f, const Collapse& c) const {
    const uint32_t v0 = c.v0, v1 = c.v1;
    const V3 target = ToV3(pos_[v1]);
    const Triangle& t = faces_[f];
    // A face that would duplicate one of v1's faces (the tetrahedron case).
    // Its other two vertices a and b would be neighbours of both v0 and v1
    // (neither is v1: only fl and fr hold the edge v0 v1), and by the link
    // condition those are vl and vr alone; so only such a face can.
    uint32_t a = UINT32_MAX, b = UINT32_MAX;
    for (uint32_t w : t)
      if (w != v0) (a == UINT32_MAX ? a : b) = w;
    if ((a == c.vl && b == c.vr) || (a == c.vr && b == c.vl))
      for (uint32_t g : vf_[v1]) {
        const Triangle& u = faces_[g];
        if ((u[0] == a || u[1] == a || u[2] == a) && (u[0] == b || u[1] == b || u[2] == b)) return false;
      }
    // No flipped or degenerate face.
    V3 p[3], q[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = ToV3(pos_[t[k]]);
      q[k] = t[k] == v0 ? target : p[k];
    }
    V3 n_old = Cross(Sub(p[1], p[0]), Sub(p[2], p[0]));
    V3 n_new = Cross(Sub(q[1], q[0]), Sub(q[2], q[0]));
    // A face already of zero area on the grid may stay so: on a coarse
    // grid a dense scan has many (12-bit dragon: refusing them left 5-14k
    // of a leaf's 56k vertices in its base).
    double len_new = std::sqrt(Dot(n_new, n_new)), len_old = std::sqrt(Dot(n_old, n_old));
    if (len_new == 0 && len_old > 0) return false;
    if (len_old > 0 && Dot(n_old, n_new) < 0.1 * len_old * len_new) return false;  // len_new > 0 here
    return true;
  }

  // Whether collapsing c->v0 onto c->v1 keeps the mesh a manifold without
  // flipped faces; sets c->vl and c->vr.
  bool Legal(Collapse* c) {
    const uint32_t v0 = c->v0, v1 = c->v1;
    uint32_t fl = FaceWithDirectedEdge(v0, v1), fr = FaceWithDirectedEdge(v1, v0);
    if (fl == UINT32_MAX || fr == UINT32_MAX) return false;
    c->vl = Third(faces_[fl], v0, v1);
    c->vr = Third(faces_[fr], v0, v1);
    if (c->vl == c->vr) return false;
    // The split that undoes this collapse splits v1 in the faces it has now.
    if (vf_[v0].size() + vf_[v1].size() - 4 > kMaxSplitFaces) return false;
    // Link condition: v0 and v1 share exactly the neighbours vl and vr.
    // Looked up from the shorter list in the longer: O(small log large) at
    // a vertex of high valence.
    const VertexRange link0 = Cached(v0), link1 = Cached(v1);
    const bool shorter0 = link0.end() - link0.begin() <= link1.end() - link1.begin();
    const VertexRange few = shorter0 ? link0 : link1, many = shorter0 ? link1 : link0;
    size_t common = 0;
    for (uint32_t w : few)
      if (std::binary_search(many.begin(), many.end(), w)) ++common;
    if (common != 2) return false;
    // No new edge between two boundary vertices: such a chord lets two
    // neighbouring leaves both cut the same corner of their joint boundary,
    // and their union would have an edge in four faces.
    if (locked_[v1])
      for (uint32_t w : link0)
        if (w != v1 && locked_[w] && !std::binary_search(link1.begin(), link1.end(), w)) return false;
    // Any face that fails rejects the collapse, in whatever order the faces
    // are tested. Those nearest the removed pair are the likeliest to fold
    // (at a cone's apex nearly every candidate fails there: nearly
    // collinear ring vertices on the grid), so on a long fan they go first,
    // walked outward from fl and fr across edges of v0, each step found in
    // the short face list of v0's neighbour; that saves walking v0's list.
    if (vf_[v0].size() > 4 * kNearFaces) {
      uint32_t ccw = c->vl, cw = c->vr;  // the far ends of the fan's edges out of v0 beside fl and fr
      for (uint32_t step = 0; step < kNearFaces; ++step) {
        const uint32_t f = FaceWithDirectedEdge(v0, ccw), g = FaceWithDirectedEdge(cw, v0);
        if (f == UINT32_MAX || g == UINT32_MAX || f == fr || g == fl) break;
        if (!FaceStaysValid(f, *c) || !FaceStaysValid(g, *c)) return false;
        ccw = faces_[f][(CornerOf(faces_[f], v0) + 2) % 3];  // f is (v0, ccw, next)
        cw = faces_[g][(CornerOf(faces_[g], v0) + 1) % 3];   // g is (v0, next, cw)
      }
    }
    for (uint32_t f : vf_[v0])
      if (f != fl && f != fr && !FaceStaysValid(f, *c)) return false;
    return cid_.empty() || AttributesAllow(c, fl, fr);
  }

  // v0's faces in fan order (spec section 22): fl = (v0, v1, vl), then each
  // face in which v0 is followed by the previous face's third vertex, to
  // fr = (v1, v0, vr). False if the faces do not close that way.
  bool FanOrder(uint32_t v0, uint32_t fl, uint32_t fr, std::vector<uint32_t>* fan) {
    by_next_.clear();
    for (uint32_t f : vf_[v0]) by_next_.push_back({faces_[f][(CornerOf(faces_[f], v0) + 1) % 3], f});
    std::sort(by_next_.begin(), by_next_.end());
    fan->assign(1, fl);
    uint32_t f = fl;
    while (f != fr) {
      if (fan->size() > vf_[v0].size()) return false;
      const uint32_t third = faces_[f][(CornerOf(faces_[f], v0) + 2) % 3];
      auto it = std::lower_bound(by_next_.begin(), by_next_.end(), std::make_pair(third, 0u));
      if (it == by_next_.end() || it->first != third) return false;
      f = it->second;
      fan->push_back(f);
    }
    return fan->size() == vf_[v0].size();
  }

  uint32_t Id(size_t a, uint32_t f, uint32_t v) const { return cid_[a][3 * f + CornerOf(faces_[f], v)]; }

  // The per-corner rules (see SimplifyLeaf): the split undoing the collapse
  // must restore every corner's value, and no seam may be moved off.
  bool AttributesAllow(Collapse* collapse, uint32_t fl, uint32_t fr) {
    const Collapse& c = *collapse;
    collapse->seam_moves = 0;
    if (!FanOrder(c.v0, fl, fr, &fan_)) return false;
    const size_t m = fan_.size(), w = m - 2;
    // (v0, v1, vl) holds v1 -> vl, (v1, v0, vr) vr -> v1: border edges when
    // no face has them the other way.
    const uint32_t left_face = FaceWithDirectedEdge(c.vl, c.v1), right_face = FaceWithDirectedEdge(c.v1, c.vr);
    const bool left_border = left_face == UINT32_MAX, right_border = right_face == UINT32_MAX;
    for (size_t a = 0; a < cid_.size(); ++a) {
      // The split gives vl and vr, in its new faces, their values beside them
      // in the wedge, across from vs, or the new vertex's there; only the
      // first along the leaf's border, so that the values each side of a
      // border edge never change (a neighbouring leaf at any resolution
      // meets them without a crack).
      const uint32_t l = Id(a, fl, c.vl), r = Id(a, fr, c.vr);
      const bool l_ok = l == Id(a, fan_[1], c.vl) ||
                        (!left_border && (l == Id(a, left_face, c.vl) || l == Id(a, fl, c.v0)));
      const bool r_ok = r == Id(a, fan_[w], c.vr) ||
                        (!right_border && (r == Id(a, right_face, c.vr) || r == Id(a, fr, c.v0)));
      if (!l_ok || !r_ok) return false;
      const uint32_t as = Id(a, fl, c.v1), bs = Id(a, fr, c.v1);
      if (w == 1 && as != bs) return false;
      if (per_face_[a]) {
        // The wedge's faces take v1's values as the undo rule gives them
        // (Apply): each must be the face's own, its other corners' value.
        const size_t j = UndoBoundary(w, as == bs, [&](size_t i) { return Id(a, fan_[i - 1], c.v0) != Id(a, fan_[i], c.v0); });
        for (size_t i = 1; i <= w; ++i)
          if ((i < j ? as : bs) != Id(a, fan_[i], c.v0)) return false;
      }
      size_t seams = 0, other = 0;
      for (size_t i = 0; i < m; ++i)
        if (Id(a, fan_[i == 0 ? m - 1 : i - 1], c.v0) != Id(a, fan_[i], c.v0)) ++seams, other = i ? i : other;
      if (seams == 0) continue;
      // On one seam line: along it (v0 - v1 a seam edge at both ends), the
      // line going on through the wedge.
      const bool along = Id(a, fr, c.v0) != Id(a, fl, c.v0) && as != bs;
      if (seams != 2 || !along || other < 2 || other > w) ++collapse->seam_moves;
    }
    return true;
  }

  // Squared distance of v0 from the midpoint of v1 and the mean of v0's
  // other neighbours (`ring`: RingOf(v0), v1 among them): a cheap stand-in
  // for the residual the split that restores v0 will code (spec section 11,
  // step 7).
  double PredictionError2(uint32_t v0, uint32_t v1, const Ring& ring) const {
    const V3 p0 = ToV3(pos_[v0]), p1 = ToV3(pos_[v1]);
    const int n = ring.count - 1;
    if (n == 0) return 0;
    const V3 mean = Sub(ring.sum, p1);
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = p0[k] - 0.5 * (p1[k] + mean[k] / n);
      d2 += d * d;
    }
    return d2;
  }

  // The value of attribute `a` (weighted_) at vertex x in face f.
  const double* Value(const WeightedAttribute& a, uint32_t f, uint32_t x) const {
    const size_t id = a.corner_index < 0 ? x : cid_[a.corner_index][3 * f + CornerOf(faces_[f], x)];
    return a.attribute->values->data() + size_t(a.attribute->components) * id;
  }

  // v0's wedges (SimplifyLeaf): per weighted attribute, v0's faces grouped
  // by v0's value id (one group for a per-vertex attribute), each with its
  // area and the least-squares gradient, in the tangent plane of v0's area
  // normal, of its values at its faces' other corners through v0's value.
  void FitWedges(uint32_t v0) {
    const V3 p0 = ToV3(pos_[v0]);
    V3 n{0, 0, 0};
    for (uint32_t f : vf_[v0]) {
      const Triangle& t = faces_[f];
      const V3 a = ToV3(pos_[t[0]]), b = ToV3(pos_[t[1]]), c = ToV3(pos_[t[2]]);
      const V3 m = Cross(Sub(b, a), Sub(c, a));
      for (int k = 0; k < 3; ++k) n[k] += m[k];
    }
    const double len = std::sqrt(Dot(n, n));
    tangent_ok_ = len > 0;
    if (tangent_ok_) {
      for (double& x : n) x /= len;
      // Any unit vector across n, then n x it.
      const V3 seed = std::fabs(n[0]) < 0.6 ? V3{1, 0, 0} : V3{0, 1, 0};
      tangent_[0] = Cross(n, seed);
      const double t = std::sqrt(Dot(tangent_[0], tangent_[0]));
      for (double& x : tangent_[0]) x /= t;
      tangent_[1] = Cross(n, tangent_[0]);
    }
    // Each face's vertices before and after v0, for AttributeCost's lookups.
    around_.clear();
    for (uint32_t f : vf_[v0]) {
      const int k = CornerOf(faces_[f], v0);
      around_.push_back({faces_[f][(k + 2) % 3], faces_[f][(k + 1) % 3], f});
    }
    wedges_.clear();
    for (size_t i = 0; i < weighted_.size(); ++i) {
      const WeightedAttribute& a = weighted_[i];
      const int components = a.attribute->components;
      wedge_start_[i] = static_cast<uint32_t>(wedges_.size());
      for (uint32_t f : vf_[v0]) {
        const Triangle& t = faces_[f];
        const uint32_t id = a.corner_index < 0 ? 0 : cid_[a.corner_index][3 * f + CornerOf(t, v0)];
        size_t w = wedge_start_[i];
        while (w < wedges_.size() && wedges_[w].id != id) ++w;
        if (w == wedges_.size()) {
          wedges_.emplace_back();
          wedges_.back().id = id;
          std::copy_n(Value(a, f, v0), components, wedges_.back().s0);
        }
        Wedge& wedge = wedges_[w];
        const V3 a0 = ToV3(pos_[t[0]]), a1 = ToV3(pos_[t[1]]), a2 = ToV3(pos_[t[2]]);
        const V3 m = Cross(Sub(a1, a0), Sub(a2, a0));
        wedge.area += std::sqrt(Dot(m, m)) / 2;
        if (!tangent_ok_) continue;
        for (uint32_t x : t) {
          if (x == v0) continue;
          const V3 d = Sub(ToV3(pos_[x]), p0);
          const double u = Dot(d, tangent_[0]), v = Dot(d, tangent_[1]);
          wedge.m[0] += u * u, wedge.m[1] += u * v, wedge.m[2] += v * v;
          const double* s = Value(a, f, x);
          for (int k = 0; k < components; ++k) {
            wedge.r[k][0] += u * (s[k] - wedge.s0[k]);
            wedge.r[k][1] += v * (s[k] - wedge.s0[k]);
          }
        }
      }
      for (size_t w = wedge_start_[i]; w < wedges_.size(); ++w) {
        Wedge& wedge = wedges_[w];
        const double det = wedge.m[0] * wedge.m[2] - wedge.m[1] * wedge.m[1];
        const double scale = wedge.m[0] + wedge.m[2];
        // Ring points on one line (or none) fix no gradient: 0.
        if (!(det > 1e-9 * scale * scale)) continue;
        for (int k = 0; k < components; ++k) {
          wedge.g[k][0] = (wedge.m[2] * wedge.r[k][0] - wedge.m[1] * wedge.r[k][1]) / det;
          wedge.g[k][1] = (wedge.m[0] * wedge.r[k][1] - wedge.m[1] * wedge.r[k][0]) / det;
        }
      }
    }
    wedge_start_[weighted_.size()] = static_cast<uint32_t>(wedges_.size());
  }

  // The squared difference between `target` and the wedge's fit at v0 + e
  // (e in tangent coordinates).
  static double Deviation2(const Wedge& wedge, const double* target, int components, double eu, double ev) {
    double d2 = 0;
    for (int k = 0; k < components; ++k) {
      const double d = target[k] - wedge.s0[k] - wedge.g[k][0] * eu - wedge.g[k][1] * ev;
      d2 += d * d;
    }
    return d2;
  }

  double FaceArea(uint32_t f) const {
    const Triangle& t = faces_[f];
    const V3 a = ToV3(pos_[t[0]]), b = ToV3(pos_[t[1]]), c = ToV3(pos_[t[2]]);
    const V3 m = Cross(Sub(b, a), Sub(c, a));
    return std::sqrt(Dot(m, m)) / 2;
  }

  // The attribute term of collapsing v0 onto v1 (FitWedges(v0) done): each
  // of v0's wedges against the value its faces take at v1, which for a
  // per-corner attribute follows Apply's rule: every face v1's value in
  // (v0, v1, vl), as, when v1 has the same in (v1, v0, vr), bs; otherwise
  // the faces of the run after (v0, v1, vl) as and the rest bs (for a v0
  // off every seam: all but the face before (v1, v0, vr)).
  double AttributeCost(uint32_t v0, uint32_t v1) const {
    const V3 e = Sub(ToV3(pos_[v1]), ToV3(pos_[v0]));
    const double eu = tangent_ok_ ? Dot(e, tangent_[0]) : 0, ev = tangent_ok_ ? Dot(e, tangent_[1]) : 0;
    uint32_t fl = UINT32_MAX, fr = UINT32_MAX, first = UINT32_MAX, last = UINT32_MAX;
    double total = 0;
    for (size_t i = 0; i < weighted_.size(); ++i) {
      const WeightedAttribute& a = weighted_[i];
      const int components = a.attribute->components;
      const double weight = a.attribute->weight;
      if (a.corner_index < 0) {
        const double* target = a.attribute->values->data() + size_t(components) * v1;
        const Wedge& wedge = wedges_[wedge_start_[i]];
        total += weight * wedge.area * Deviation2(wedge, target, components, eu, ev);
        continue;
      }
      if (fl == UINT32_MAX) {
        // (v0, v1, vl), (v1, v0, vr), and the wedge's first and last faces,
        // (v0, vl, ..) and (.., vr, v0), from v0's faces (FitWedges).
        uint32_t vl = UINT32_MAX, vr = UINT32_MAX;
        for (const Around& a : around_)
          if (a.next == v1) fl = a.face, vl = a.prev;
          else if (a.prev == v1) fr = a.face, vr = a.next;
        if (fl == UINT32_MAX || fr == UINT32_MAX) return total;  // not a legal collapse anyway
        for (const Around& a : around_) {
          if (a.next == vl) first = a.face;
          if (a.prev == vr) last = a.face;
        }
      }
      const double* as = Value(a, fl, v1);
      const double* bs = Value(a, fr, v1);
      const bool one_value = std::equal(as, as + components, bs);
      const uint32_t first_id = cid_[a.corner_index][3 * (first != UINT32_MAX ? first : fl) +
                                                     CornerOf(faces_[first != UINT32_MAX ? first : fl], v0)];
      const uint32_t begin = wedge_start_[i], end = wedge_start_[i + 1];
      for (uint32_t w = begin; w < end; ++w) {
        const Wedge& wedge = wedges_[w];
        if (one_value) {
          total += weight * wedge.area * Deviation2(wedge, as, components, eu, ev);
        } else if (end - begin == 1) {
          const double last_area = last != UINT32_MAX ? FaceArea(last) : 0;
          total += weight * ((wedge.area - last_area) * Deviation2(wedge, as, components, eu, ev) +
                             last_area * Deviation2(wedge, bs, components, eu, ev));
        } else {
          total += weight * wedge.area * Deviation2(wedge, wedge.id == first_id ? as : bs, components, eu, ev);
        }
      }
    }
    return total;
  }

  void Apply(Collapse* collapse) {
    const Collapse& c = *collapse;
    uint32_t fl = FaceWithDirectedEdge(c.v0, c.v1), fr = FaceWithDirectedEdge(c.v1, c.v0);
    if (!cid_.empty()) {
      // Record v0's values for its split, then give v1, in the wedge's
      // faces, the values undoing that split restores (spec section 22).
      FanOrder(c.v0, fl, fr, &fan_);  // held when the collapse was found legal
      const size_t m = fan_.size(), w = m - 2;
      collapse->fan_offset = static_cast<uint32_t>(fan_ids_.size());
      collapse->fan_size = static_cast<uint32_t>(m);
      for (size_t a = 0; a < cid_.size(); ++a) {
        const size_t start = fan_ids_.size();
        for (uint32_t f : fan_) fan_ids_.push_back(Id(a, f, c.v0));
        fan_ids_.push_back(Id(a, fl, c.vl));
        fan_ids_.push_back(Id(a, fr, c.vr));
        const uint32_t as = Id(a, fl, c.v1), bs = Id(a, fr, c.v1);
        const size_t j = UndoBoundary(w, as == bs, [&](size_t i) { return fan_ids_[start + i - 1] != fan_ids_[start + i]; });
        for (size_t i = 1; i <= w; ++i) cid_[a][3 * fan_[i] + CornerOf(faces_[fan_[i]], c.v0)] = i < j ? as : bs;
      }
    }
    for (uint32_t f : {fl, fr}) {
      alive_[f] = false;
      for (uint32_t v : faces_[f]) vf_[v].erase(std::find(vf_[v].begin(), vf_[v].end(), f));
    }
    for (uint32_t f : vf_[c.v0]) {
      for (uint32_t& v : faces_[f])
        if (v == c.v0) v = c.v1;
      vf_[c.v1].push_back(f);
    }
    vf_[c.v0].clear();
    removed_[c.v0] = true;
    quadric_[c.v1].Add(quadric_[c.v0]);
  }

  const std::vector<GridPos>& pos_;
  std::vector<Triangle> faces_;
  std::vector<bool> alive_;
  std::vector<std::vector<uint32_t>> vf_;
  std::vector<bool> removed_, locked_;
  std::vector<Quadric> quadric_;
  std::vector<uint32_t> nb0_;
  std::vector<Collapse> scored_;  // Run: the collapses of one vertex, and their order by cost
  std::vector<uint32_t> order_;
  std::vector<uint32_t> cached_, cached_start_;  // CacheNeighbors: vertex v's list is [start[v], start[v+1])
  double rate_weight_ = 0;
  std::vector<std::vector<uint32_t>> cid_;  // per per-corner attribute: each corner's value id
  std::vector<bool> per_face_;              // per per-corner attribute: SimplifyAttribute::per_face
  std::vector<Wedge> wedges_;
  struct Around {
    uint32_t prev, next, face;  // face (v0, next, .., prev) of v0
  };
  std::vector<Around> around_;
  std::vector<uint32_t> wedge_start_;
  V3 tangent_[2] = {};
  bool tangent_ok_ = false;
  std::vector<uint32_t> fan_ids_, fan_;
  std::vector<std::pair<uint32_t, uint32_t>> by_next_;
};

}  // namespace

SimplifiedLeaf SimplifyLeaf(const std::vector<GridPos>& positions, const std::vector<Triangle>& faces,
                            const SimplifyOptions& options, const std::vector<SimplifyAttribute>& attributes) {
  return Simplifier(positions, faces, attributes).Run(options);
}

}  // namespace vdpm
