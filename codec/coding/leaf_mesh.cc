#include "codec/coding/leaf_mesh.h"

#include <algorithm>

namespace vdpm {
namespace {

// The corner after corner k of a face: 1, 2, 0.
constexpr uint8_t kNextCorner[3] = {1, 2, 0};

// Position of v in t, or -1.
int CornerOf(const Triangle& t, uint32_t v) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == v) return k;
  return -1;
}

}  // namespace

void LeafMesh::PushCorner(uint32_t v, uint32_t corner) {
  corner_next_[corner] = head_[v];
  head_[v] = corner;
  ++face_count_[v];
}

void LeafMesh::RemoveCorner(uint32_t v, uint32_t corner) {
  // Walking v's list costs O(v's faces), quadratic over the splits undone
  // round a vertex of high valence (the encoder undoes every layer it
  // tries). The corner's predecessor is the corner at v of some face that
  // also holds one of this face's other two vertices a and b, so when
  // their lists are shorter it is looked for there; only the corner whose
  // next is `corner` qualifies, so the list ends up the same.
  const Triangle& t = faces_[corner / 3];
  const uint32_t a = t[(corner % 3 + 1) % 3], b = t[(corner % 3 + 2) % 3];
  if (head_[v] != corner && face_count_[v] > face_count_[a] + face_count_[b])
    for (uint32_t side : {a, b})
      for (uint32_t c = head_[side]; c != kNone; c = corner_next_[c]) {
        const Triangle& u = faces_[c / 3];
        const int k = u[0] == v ? 0 : u[1] == v ? 1 : u[2] == v ? 2 : -1;
        const uint32_t at_v = 3 * (c / 3) + static_cast<uint32_t>(k);
        if (k >= 0 && corner_next_[at_v] == corner) {
          corner_next_[at_v] = corner_next_[corner];
          --face_count_[v];
          return;
        }
      }
  uint32_t* link = &head_[v];
  while (*link != corner) link = &corner_next_[*link];
  *link = corner_next_[corner];
  --face_count_[v];
}

void LeafMesh::AddFace(const Triangle& t) {
  const uint32_t f = static_cast<uint32_t>(faces_.size());
  faces_.push_back(t);
  if (corner_next_.size() < 3 * faces_.size()) corner_next_.resize(3 * faces_.size());
  for (int k = 0; k < 3; ++k) PushCorner(t[k], 3 * f + k);
}

bool LeafMesh::Init(std::vector<GridPos> positions, std::vector<Triangle> faces) {
  positions_ = std::move(positions);
  faces_ = std::move(faces);
  split_vs_.clear();
  fan_store_.clear();
  fan_start_.clear();
  side_store_.clear();
  prepared_ = false;
  const uint32_t n = static_cast<uint32_t>(positions_.size());
  head_.assign(n, kNone);
  face_count_.assign(n, 0);
  corner_next_.assign(3 * faces_.size(), kNone);
  for (uint32_t f = 0; f < faces_.size(); ++f)
    for (int k = 0; k < 3; ++k) PushCorner(faces_[f][k], 3 * f + k);
  // One pass over each vertex a's fan, in linear time whatever the degrees:
  // stamp every vertex that follows a in a face (b, of a -> b) and every
  // vertex that precedes it (of b -> a). A b stamped twice as following is
  // a directed edge in two faces; a -> b with no b -> a is an edge in one
  // face, whose ends are border vertices.
  std::vector<uint32_t> follows(n, kNone), precedes(n, kNone);
  base_border_.assign(n, 0);
  unique_directed_edges_ = true;
  for (uint32_t a = 0; a < n; ++a) {
    for (uint32_t c = head_[a]; c != kNone; c = corner_next_[c]) {
      const uint32_t f = c / 3, k = c - 3 * f;
      const uint32_t b = faces_[f][k == 2 ? 0 : k + 1], before = faces_[f][k == 0 ? 2 : k - 1];
      if (follows[b] == a) unique_directed_edges_ = false;
      follows[b] = a;
      precedes[before] = a;
    }
    for (uint32_t c = head_[a]; c != kNone; c = corner_next_[c]) {
      const uint32_t f = c / 3, k = c - 3 * f;
      const uint32_t b = faces_[f][k == 2 ? 0 : k + 1];
      if (precedes[b] != a) base_border_[a] = base_border_[b] = 1;
    }
  }
  return unique_directed_edges_;
}

void LeafMesh::SortedNeighbors(uint32_t v, std::vector<uint32_t>* out) const {
  out->clear();
  // Each neighbour appears in two faces around v: skip repeats while
  // gathering, so the sort sees each once.
  ForEachFace(v, [&](uint32_t f) {
    for (uint32_t w : faces_[f])
      if (w != v && std::find(out->begin(), out->end(), w) == out->end()) out->push_back(w);
  });
  std::sort(out->begin(), out->end());
}

uint32_t LeafMesh::FaceWithDirectedEdge(uint32_t vs, uint32_t next) const {
  for (uint32_t c = head_[vs]; c != kNone; c = corner_next_[c])
    if (faces_[c / 3][(c % 3 + 1) % 3] == next) return c / 3;
  return UINT32_MAX;
}

bool LeafMesh::GatherFan(uint32_t vs) {
  const uint32_t n = face_count_[vs];
  // Both only grow: value-initialising what a resize adds costs more than
  // the gathering on fans of a few faces.
  if (fan_.size() < n) fan_.resize(n);
  if (prepared_neighbors_.size() < 2 * n) prepared_neighbors_.resize(2 * n);  // room for open runs' ends
  fan_size_ = n;
  Corner* out = fan_.data();
  uint32_t* next_out = prepared_neighbors_.data();
  // The list is one cycle in its own order when each corner's next vertex
  // is the previous corner's third, round to the first.
  uint32_t previous_third = kNone;
  bool chained = true;
  for (uint32_t c = head_[vs]; c != kNone; c = corner_next_[c]) {
    const uint32_t f = c / 3, k = c - 3 * f;
    const Triangle& t = faces_[f];
    const uint32_t next = t[kNextCorner[k]], third = t[kNextCorner[kNextCorner[k]]];  // tables: no branches
    chained &= previous_third == kNone || previous_third == next;
    previous_third = third;
    *out++ = {next, third, f, c};
    *next_out++ = next;
  }
  return chained && n >= 3 && fan_[0].next == previous_third;
}

bool LeafMesh::ApplySplit(uint32_t vs, uint32_t vl, uint32_t wedge, const GridPos& position, uint32_t* vr) {
  if (PrepareSplit(vs) == 0 || vl >= positions_.size()) return false;
  return ApplyPreparedSplit(vl, wedge, position, vr);
}

namespace {
// The rank order of spec section 11: decreasing score, then increasing id.
// Bitwise, not short-circuit: scores are data, and a branch on them is a
// coin toss for the predictor.
template <class R>
bool RanksBefore(const R& a, const R& b) {
  return (a.score > b.score) | ((a.score == b.score) & (a.vertex < b.vertex));
}
}  // namespace

uint32_t LeafMesh::PrepareSplit(uint32_t vs) {
  prepared_vs_ = vs;
  prepared_ = false;
  chosen_start_ = kNone;
  neighbor_count_ = 0;
  ranked_wedge_ = kNone;
  // Splits need a mesh with no directed edge in two faces (Init): then
  // every fan is a set of disjoint runs, which keeps all work below
  // O(F log F) per split whatever the input.
  if (vs >= positions_.size() || !unique_directed_edges_) return 0;
  // Distinct neighbours: every next vertex, and the third vertex where an
  // open run ends (no corner's next). Both kinds are distinct among
  // themselves, as no directed edge is in two faces.
  runs_.clear();
  const uint32_t n = face_count_[vs];
  // The fan of an interior vertex of a manifold mesh is one cycle, and
  // lists are kept in cycle order where possible (LinkClosedSplit,
  // UndoLastSplit): the quick path.
  neighbor_count_ = n;
  if (GatherFan(vs)) {
    runs_.push_back({0, n, true});  // run_of_ is implied (RunOf)
  } else {
    FindRuns();
    for (uint32_t i = 0; i < n; ++i) prepared_neighbors_[i] = fan_[i].next;  // in run order now
    for (const Run& r : runs_)
      if (!r.closed) prepared_neighbors_[neighbor_count_++] = fan_[r.begin + r.length - 1].third;
  }
  prepared_ = neighbor_count_ > 0;
  return neighbor_count_;
}

uint32_t LeafMesh::CornerWithNext(uint32_t v) const {
  auto it = std::lower_bound(by_next_.begin(), by_next_.end(), std::make_pair(v, 0u));
  return it != by_next_.end() && it->first == v ? it->second : kNone;
}

void LeafMesh::FindRuns() {
  // The step from corner i goes to the corner whose next vertex is i's
  // third (at most one, and at most one corner steps to each), so the
  // corners form disjoint chains and cycles: the runs.
  const uint32_t n = fan_size_;
  run_order_.clear();
  by_next_.resize(n);
  for (uint32_t i = 0; i < n; ++i) by_next_[i] = {fan_[i].next, i};
  std::sort(by_next_.begin(), by_next_.end());
  fan_succ_.resize(n);
  fan_seen_.assign(n, 0);  // 1: some corner steps to it; then 2: placed in a run
  for (uint32_t i = 0; i < n; ++i) {
    fan_succ_[i] = CornerWithNext(fan_[i].third);
    if (fan_succ_[i] != kNone) fan_seen_[fan_succ_[i]] = 1;
  }
  auto place = [&](uint32_t start, bool closed) {
    const uint32_t begin = static_cast<uint32_t>(run_order_.size());
    for (uint32_t at = start; at != kNone && fan_seen_[at] != 2; at = fan_succ_[at]) {
      fan_seen_[at] = 2;
      run_order_.push_back(at);
    }
    runs_.push_back({begin, static_cast<uint32_t>(run_order_.size()) - begin, closed});
  };
  for (uint32_t i = 0; i < n; ++i)
    if (fan_seen_[i] == 0) place(i, false);  // nothing steps to it: an open run starts here
  for (uint32_t i = 0; i < n; ++i)
    if (fan_seen_[i] != 2) place(i, true);  // what is left are cycles
  // The fan in run order, so that each run is a range of it.
  fan_sorted_.resize(n);
  for (uint32_t i = 0; i < n; ++i) fan_sorted_[i] = fan_[run_order_[i]];
  fan_.swap(fan_sorted_);
  run_of_.resize(n);
  for (uint32_t r = 0; r < runs_.size(); ++r)
    std::fill_n(run_of_.begin() + runs_[r].begin, runs_[r].length, r);
  // One cycle after all: relink vs's list in its order, so that the next
  // visit takes the quick path.
  if (OneCycle()) LinkCorners(prepared_vs_, n, [&](uint32_t i) { return fan_[i].corner; });
}

bool LeafMesh::RunWalk(uint32_t start, uint32_t wedge) const {
  // Spec section 12, steps 1 and 2, on the runs: the walk is `wedge`
  // consecutive corners of start's run; it fails when an open run ends
  // first, or when a cycle would come round to start (vr == vl) or past it.
  const Run& r = RunOf(start);
  const uint32_t at = start - r.begin;
  return wedge != 0 && (r.closed ? wedge < r.length : at + wedge <= r.length);
}

uint32_t LeafMesh::WalkFan(uint32_t vl, uint32_t wedge) const {
  // The corner in which vs is followed by vl (at most one): found by
  // BestOfCycle already, or searched for.
  uint32_t start = 0;
  if (chosen_start_ < fan_size_ && fan_[chosen_start_].next == vl)
    start = chosen_start_;
  else
    while (start < fan_size_ && fan_[start].next != vl) ++start;
  if (start == fan_size_ || !RunWalk(start, wedge)) return UINT32_MAX;
  walk_start_ = start;
  return fan_[WalkCorner(wedge - 1)].third;
}

inline int64_t LeafMesh::ThirdDist2(uint32_t i) const {
  const GridPos& s = positions_[prepared_vs_];
  const GridPos& b = positions_[fan_[i].third];
  const int64_t dx = b[0] - s[0], dy = b[1] - s[1], dz = b[2] - s[2];
  return dx * dx + dy * dy + dz * dz;
}

void LeafMesh::ScorePreparedNeighbors(uint32_t wedge) {
  if (ranked_wedge_ == wedge) return;
  ranked_wedge_ = wedge;
  // Prefix sums of the thirds' squared distances from vs along the fan:
  // the walk from each corner scores the thirds of its first wedge - 1
  // corners, a difference of two sums, or of four round a cycle's end.
  const uint32_t n = fan_size_;
  fan_dist2_.resize(n + 1);
  fan_dist2_[0] = 0;
  for (uint32_t i = 0; i < n; ++i) fan_dist2_[i + 1] = fan_dist2_[i] + ThirdDist2(i);
  ranked_.resize(neighbor_count_);
  for (const Run& r : runs_) {
    // The walk from the corner at position `at` of the run: possible when it
    // neither leaves an open run nor comes round a cycle (RunWalk).
    const uint32_t run_end = r.begin + r.length;
    for (uint32_t first = r.begin; first < run_end; ++first) {
      const uint32_t end = first + wedge - 1;  // one past the scored corners
      int64_t score = -1;
      if (wedge > 0 && (r.closed ? wedge < r.length : end < run_end))
        score = end <= run_end ? fan_dist2_[end] - fan_dist2_[first]
                               : fan_dist2_[run_end] - fan_dist2_[first] + fan_dist2_[r.begin + (end - run_end)] -
                                     fan_dist2_[r.begin];
      ranked_[first] = {score, prepared_neighbors_[first]};  // PrepareSplit listed nexts in fan order
    }
  }
  // Where open runs end: no face follows vs with that vertex, so no walk.
  for (uint32_t i = n; i < neighbor_count_; ++i) ranked_[i] = {-1, prepared_neighbors_[i]};
}

uint32_t LeafMesh::BestOfCycle(uint32_t wedge) {
  // The common case of ScorePreparedNeighbors and rank 0 in one pass: round
  // a single cycle of n corners every neighbour starts a walk (the next
  // vertex of its corner), each walk's score is a window of wedge - 1
  // thirds, and the window slides by one corner per start.
  const uint32_t n = fan_size_;
  uint32_t best = fan_[0].next;
  if (wedge == 0 || wedge >= n) {  // no walk possible: every score is -1, ties by id
    for (uint32_t i = 1; i < n; ++i) best = std::min(best, fan_[i].next);
    return best;
  }
  fan_dist2_.resize(n);
  for (uint32_t i = 0; i < n; ++i) fan_dist2_[i] = ThirdDist2(i);
  int64_t window = 0;
  for (uint32_t i = 0; i + 1 < wedge; ++i) window += fan_dist2_[i];
  int64_t best_score = window;
  uint32_t best_at = 0;
  for (uint32_t first = 1, last = wedge - 1; first < n; ++first, last = last + 1 == n ? 0 : last + 1) {
    window += fan_dist2_[last] - fan_dist2_[first - 1];  // enters: corner first + wedge - 2
    const uint32_t v = fan_[first].next;
    // Selected by masks (GCC makes `better ?` a branch): which start wins
    // is data.
    const bool better = (window > best_score) | ((window == best_score) & (v < best));
    const uint32_t mask = 0u - uint32_t(better);
    best_score ^= (best_score ^ window) & -int64_t(better);
    best ^= (best ^ v) & mask;
    best_at ^= (best_at ^ first) & mask;
  }
  chosen_start_ = best_at;
  return best;
}

constexpr uint32_t kScannedRanks = 3;

uint32_t LeafMesh::PreparedNeighborByRank(uint32_t rank, uint32_t wedge) {
  if (rank >= neighbor_count_) return UINT32_MAX;
  chosen_start_ = kNone;
  if (rank == 0 && OneCycle()) return BestOfCycle(wedge);
  ScorePreparedNeighbors(wedge);
  auto before = [](const RankedNeighbor& a, const RankedNeighbor& b) { return RanksBefore(a, b); };
  // The common small ranks by selection, a scan each (without branches on
  // the scores), the first rank + 1 of ranked_ put in order; larger ones by
  // a selection that is linear on average (hostile input can name any).
  if (rank < kScannedRanks) {
    RankedNeighbor* r = ranked_.data();
    const uint32_t d = neighbor_count_;
    for (uint32_t k = 0; k <= rank; ++k) {
      uint32_t first = k;
      for (uint32_t i = k + 1; i < d; ++i) first ^= (first ^ i) & (0u - uint32_t(RanksBefore(r[i], r[first])));
      std::swap(r[k], r[first]);
    }
    return r[rank].vertex;
  }
  std::nth_element(ranked_.begin(), ranked_.begin() + rank, ranked_.end(), before);
  return ranked_[rank].vertex;
}

uint32_t LeafMesh::PreparedRankOf(uint32_t vl, uint32_t wedge) {
  ScorePreparedNeighbors(wedge);
  const RankedNeighbor* mine = nullptr;
  for (const RankedNeighbor& r : ranked_)
    if (r.vertex == vl) mine = &r;
  if (!mine) return UINT32_MAX;
  uint32_t rank = 0;
  for (const RankedNeighbor& r : ranked_) rank += RanksBefore(r, *mine);
  return rank;
}

bool LeafMesh::ApplyPreparedSplit(uint32_t vl, uint32_t wedge, const GridPos& position, uint32_t* vr) {
  if (!prepared_) return false;  // nothing prepared, or spent
  const uint32_t vs = prepared_vs_;
  const uint32_t end = WalkFan(vl, wedge);
  if (end == UINT32_MAX) return false;
  *vr = end;
  split_vs_.push_back(vs);
  const uint32_t vt = static_cast<uint32_t>(positions_.size());
  positions_.push_back(position);
  head_.push_back(kNone);
  face_count_.push_back(0);
  last_ring_.assign(1, vs);
  last_ring_.push_back(vl);
  const uint32_t fa = static_cast<uint32_t>(faces_.size());  // (vt, vs, vl); fa + 1 is (vs, vt, vr)
  if (record_fans_) {
    fan_start_.push_back(static_cast<uint32_t>(fan_store_.size()));
    fan_store_.push_back(3 * fa);
  }
  for (uint32_t i = 0; i < wedge; ++i) {
    Corner& c = fan_[WalkCorner(i)];
    faces_[c.face][c.corner % 3] = vt;
    last_ring_.push_back(c.third);
    if (record_fans_) fan_store_.push_back(c.corner);
    c.face = UINT32_MAX;  // walked
  }
  if (record_fans_) {
    fan_store_.push_back(3 * (fa + 1) + 1);
    // The faces beside the wedge: (vs, x, vl) and (vs, vr, y), each unique
    // (no directed edge in two faces), absent where the edge is a border.
    uint32_t left = kNoCorner, right = kNoCorner;
    for (uint32_t i = 0; i < fan_size_; ++i) {
      const Corner& c = fan_[i];
      if (c.face == UINT32_MAX) continue;
      if (c.third == vl) left = c.corner;
      if (c.next == *vr) right = c.corner;
    }
    side_store_.push_back(left);
    side_store_.push_back(right);
  }
  if (OneCycle()) {
    LinkClosedSplit(vs, vt, vl, *vr, wedge);
  } else {
    // The walked corners become vt's list, the others stay vs's: both lists
    // are rebuilt from the fan, in its order.
    head_[vs] = kNone;
    face_count_[vs] = 0;
    for (size_t i = fan_size_; i-- > 0;) PushCorner(fan_[i].face == UINT32_MAX ? vt : vs, fan_[i].corner);
    AddFace({vt, vs, vl});
    AddFace({vs, vt, *vr});
  }
  prepared_ = false;  // the fan is spent
  return true;
}

void LeafMesh::LinkClosedSplit(uint32_t vs, uint32_t vt, uint32_t vl, uint32_t vr, uint32_t wedge) {
  // Keeps the four touched lists in cycle order (counterclockwise about
  // their vertex; see the spec's section 12 for the faces). Around vs the
  // cycle was the walk (from vl to vr) then the rest (from vr back to vl).
  const uint32_t fa = static_cast<uint32_t>(faces_.size()), fb = fa + 1;
  faces_.push_back({vt, vs, vl});
  faces_.push_back({vs, vt, vr});
  if (corner_next_.size() < 3 * faces_.size()) corner_next_.resize(3 * faces_.size());
  const uint32_t n = fan_size_;
  // By value: the lists' stores could alias members for the compiler.
  const Corner* fan = fan_.data();
  const uint32_t p = walk_start_;
  auto fan_corner = [fan, p, n](uint32_t i) {  // i < n: one cycle
    const uint32_t at = p + i;
    return fan[at < n ? at : at - n].corner;
  };
  // vt: the walk, then (vt, vr, vs) and (vt, vs, vl).
  LinkCorners(vt, wedge, fan_corner, 3 * fb + 1, 3 * fa);
  // vs: the rest, then (vs, vl, vt) and (vs, vt, vr).
  const uint32_t rest = n - wedge;
  LinkCorners(vs, rest, [&](uint32_t i) { return fan_corner(wedge + i); }, 3 * fa + 1, 3 * fb);
  // vl: (vl, vt, vs) right after the walk's first face; vr: (vr, vs, vt)
  // right after the rest's first face. In both faces that vertex follows
  // vs's (or now vt's) corner.
  auto after_corner = [](uint32_t c) { return c % 3 == 2 ? c - 2 : c + 1; };
  InsertCornerAfter(vl, after_corner(fan_corner(0)), 3 * fa + 2);
  InsertCornerAfter(vr, after_corner(fan_corner(wedge)), 3 * fb + 2);
}

void LeafMesh::InsertCornerAfter(uint32_t v, uint32_t at, uint32_t corner) {
  corner_next_[corner] = corner_next_[at];
  corner_next_[at] = corner;
  ++face_count_[v];
}

GridPos LeafMesh::PredictLastSplit(const SplitPredictor& predictor) const {
  // The new vertex's faces are the walked wedge and the two added ones, so
  // its neighbours are vs and the walk's vertices b_0 = vl, b_1 .. b_w = vr
  // (last_ring_ holds vs then those). The spec averages the distinct ones;
  // these are distinct already: b_1 .. b_w are third vertices of distinct
  // faces round vs (no directed edge is in two faces), and a split whose
  // walk met vl again was refused.
  const uint32_t vs = last_ring_[0];
  const uint32_t across = last_ring_[1 + (last_ring_.size() - 2) / 2];  // b_(floor(w/2))
  int64_t sum[3] = {0, 0, 0};
  const int64_t n = static_cast<int64_t>(last_ring_.size()) - 1;
  for (size_t i = 1; i < last_ring_.size(); ++i)
    for (int k = 0; k < 3; ++k) sum[k] += positions_[last_ring_[i]][k];
  GridPos p{0, 0, 0};
  const int64_t den = int64_t(SplitPredictor::kWeightSum) * n;
  for (int k = 0; k < 3; ++k) {
    const int64_t num = (int64_t(predictor.vs) * positions_[vs][k] + int64_t(predictor.across) * positions_[across][k]) * n +
                        int64_t(predictor.others) * sum[k];
    p[k] = static_cast<int32_t>((num + den / 2) / den);
  }
  return p;
}

uint32_t LeafMesh::WedgeSize(uint32_t vs, uint32_t vl, uint32_t vr) const {
  uint32_t next = vl;
  for (uint32_t count = 1; count <= face_count_[vs]; ++count) {
    uint32_t f = FaceWithDirectedEdge(vs, next);
    if (f == UINT32_MAX) return 0;
    next = faces_[f][(CornerOf(faces_[f], vs) + 2) % 3];
    if (next == vr) return count;
  }
  return 0;
}

VertexSplit LeafMesh::LastSplit() const {
  // The split added vt last, and (vt, vs, vl) and (vs, vt, vr) last; vt's
  // other faces are the wedge (later splits that touched vt are undone).
  VertexSplit s;
  s.vs = split_vs_.back();
  s.wedge = face_count_.back() - 2;
  s.vl = faces_[faces_.size() - 2][2];
  s.position = positions_.back();
  return s;
}

void LeafMesh::UndoLastSplit() {
  const uint32_t vs = split_vs_.back();
  split_vs_.pop_back();
  if (record_fans_ && !fan_start_.empty()) {
    fan_store_.resize(fan_start_.back());
    fan_start_.pop_back();
    side_store_.resize(side_store_.size() - 2);
  }
  const uint32_t vt = static_cast<uint32_t>(positions_.size() - 1);
  const uint32_t fl = static_cast<uint32_t>(faces_.size() - 2);
  for (uint32_t f = fl + 2; f-- > fl;)
    for (int k = 0; k < 3; ++k) RemoveCorner(faces_[f][k], 3 * f + k);
  faces_.resize(fl);
  // What is left of vt is its wedge: it goes back to vs, in front of vs's
  // list, which keeps a list that was in cycle order in cycle order.
  uint32_t tail = kNone;
  for (uint32_t c = head_[vt]; c != kNone; c = corner_next_[c]) {
    faces_[c / 3][c % 3] = vs;
    tail = c;
  }
  if (tail != kNone) {
    corner_next_[tail] = head_[vs];
    head_[vs] = head_[vt];
    face_count_[vs] += face_count_[vt];
  }
  prepared_ = false;
  positions_.pop_back();
  head_.pop_back();
  face_count_.pop_back();
}

}  // namespace vdpm
