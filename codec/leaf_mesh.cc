#include "codec/leaf_mesh.h"

#include <algorithm>

namespace vdpm {
namespace {

// Position of v in t, or -1.
int CornerOf(const Triangle& t, uint32_t v) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == v) return k;
  return -1;
}


void EraseValue(std::vector<uint32_t>& list, uint32_t value) {
  auto it = std::find(list.begin(), list.end(), value);
  if (it != list.end()) list.erase(it);
}

}  // namespace

void LeafMesh::Init(std::vector<GridPos> positions, std::vector<Triangle> faces) {
  positions_ = std::move(positions);
  faces_ = std::move(faces);
  split_vs_.clear();
  split_moved_count_.clear();
  moved_faces_.clear();
  vertex_faces_.assign(positions_.size(), {});
  for (uint32_t f = 0; f < faces_.size(); ++f)
    for (uint32_t v : faces_[f]) vertex_faces_[v].push_back(f);
  // A base border vertex has an edge in one face: with every edge listed as
  // (low, high), border edges are the values that occur once.
  std::vector<uint64_t> edges;
  edges.reserve(3 * faces_.size());
  for (const Triangle& t : faces_)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      edges.push_back(uint64_t(std::min(a, b)) << 32 | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  base_border_.assign(positions_.size(), false);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) base_border_[edges[i] >> 32] = base_border_[edges[i] & 0xFFFFFFFFu] = true;
    i = j;
  }
}

void LeafMesh::Reserve(size_t vertices, size_t faces) {
  positions_.reserve(vertices);
  vertex_faces_.reserve(vertices);
  faces_.reserve(faces);
}

void LeafMesh::SortedNeighbors(uint32_t v, std::vector<uint32_t>* out) const {
  out->clear();
  // Each neighbour appears in two faces around v: skip repeats while
  // gathering, so the sort sees each once.
  for (uint32_t f : vertex_faces_[v])
    for (uint32_t w : faces_[f])
      if (w != v && std::find(out->begin(), out->end(), w) == out->end()) out->push_back(w);
  std::sort(out->begin(), out->end());
}

uint32_t LeafMesh::FaceWithDirectedEdge(uint32_t vs, uint32_t next) const {
  for (uint32_t f : vertex_faces_[vs]) {
    int c = CornerOf(faces_[f], vs);
    if (faces_[f][(c + 1) % 3] == next) return f;
  }
  return UINT32_MAX;
}

void LeafMesh::GatherFan(uint32_t vs) const {
  fan_.clear();
  for (uint32_t f : vertex_faces_[vs]) {
    const int c = CornerOf(faces_[f], vs);
    fan_.push_back({faces_[f][(c + 1) % 3], faces_[f][(c + 2) % 3], f});
  }
}

bool LeafMesh::ApplySplit(uint32_t vs, uint32_t vl, uint32_t wedge, const GridPos& position, uint32_t* vr) {
  if (PrepareSplit(vs) == 0 || vl >= positions_.size()) return false;
  return ApplyPreparedSplit(vl, wedge, position, vr);
}

uint32_t LeafMesh::PrepareSplit(uint32_t vs) {
  prepared_vs_ = vs;
  prepared_neighbors_.clear();
  ranked_wedge_ = 0;
  if (vs >= positions_.size()) return 0;
  GatherFan(vs);
  // Distinct neighbours from the fan: each appears as `next` or `third`.
  for (const Corner& c : fan_)
    for (uint32_t w : {c.next, c.third}) {
      const uint32_t* begin = prepared_neighbors_.data();
      const uint32_t* end = begin + prepared_neighbors_.size();
      const uint32_t* it = begin;
      while (it != end && *it != w) ++it;
      if (it == end) prepared_neighbors_.push_back(w);
    }
  return static_cast<uint32_t>(prepared_neighbors_.size());
}

uint32_t LeafMesh::WalkFan(uint32_t vl, uint32_t wedge) const {
  walk_.clear();
  if (wedge == 0 || wedge > fan_.size()) return UINT32_MAX;
  uint32_t next = vl;
  for (uint32_t i = 0; i < wedge; ++i) {
    // The first face of the fan in which vs is followed by `next`; walking
    // it twice fails the walk.
    uint32_t at = 0;
    while (at < fan_.size() && fan_[at].next != next) ++at;
    if (at == fan_.size() || std::find(walk_.begin(), walk_.end(), at) != walk_.end()) return UINT32_MAX;
    walk_.push_back(at);
    next = fan_[at].third;
  }
  return next == vl ? UINT32_MAX : next;
}

void LeafMesh::RankPreparedNeighbors(uint32_t wedge) {
  if (ranked_wedge_ == wedge && ranked_.size() == prepared_neighbors_.size()) return;
  ranked_wedge_ = wedge;
  ranked_.clear();
  const GridPos& s = positions_[prepared_vs_];
  for (uint32_t u : prepared_neighbors_) {
    int64_t score = -1;
    if (WalkFan(u, wedge) != UINT32_MAX) {
      score = 0;
      for (size_t i = 0; i + 1 < walk_.size(); ++i) {
        const GridPos& b = positions_[fan_[walk_[i]].third];
        for (int k = 0; k < 3; ++k) score += int64_t(b[k] - s[k]) * (b[k] - s[k]);
      }
    }
    ranked_.push_back({score, u});
  }
  std::sort(ranked_.begin(), ranked_.end(), [](const RankedNeighbor& a, const RankedNeighbor& b) {
    return a.score != b.score ? a.score > b.score : a.vertex < b.vertex;
  });
}

uint32_t LeafMesh::PreparedNeighborByRank(uint32_t rank, uint32_t wedge) {
  if (rank >= prepared_neighbors_.size()) return UINT32_MAX;
  RankPreparedNeighbors(wedge);
  return ranked_[rank].vertex;
}

uint32_t LeafMesh::PreparedRankOf(uint32_t vl, uint32_t wedge) {
  RankPreparedNeighbors(wedge);
  for (uint32_t r = 0; r < ranked_.size(); ++r)
    if (ranked_[r].vertex == vl) return r;
  return UINT32_MAX;
}

bool LeafMesh::ApplyPreparedSplit(uint32_t vl, uint32_t wedge, const GridPos& position, uint32_t* vr) {
  if (prepared_neighbors_.empty()) return false;  // nothing prepared, or spent
  const uint32_t vs = prepared_vs_;
  const uint32_t end = WalkFan(vl, wedge);
  if (end == UINT32_MAX) return false;
  *vr = end;
  split_vs_.push_back(vs);
  split_moved_count_.push_back(wedge);
  const uint32_t vt = static_cast<uint32_t>(positions_.size());
  positions_.push_back(position);
  vertex_faces_.emplace_back();
  std::vector<uint32_t>& vt_faces = vertex_faces_.back();
  vt_faces.reserve(wedge + 2);
  last_ring_.assign(1, vs);
  last_ring_.push_back(vl);
  for (uint32_t at : walk_) {
    const uint32_t f = fan_[at].face;
    moved_faces_.push_back(f);
    faces_[f][CornerOf(faces_[f], vs)] = vt;
    vt_faces.push_back(f);
    last_ring_.push_back(fan_[at].third);
    fan_[at].face = UINT32_MAX;
  }
  // vs keeps the faces the walk did not take, in their order.
  std::vector<uint32_t>& vs_faces = vertex_faces_[vs];
  vs_faces.clear();
  for (const Corner& c : fan_)
    if (c.face != UINT32_MAX) vs_faces.push_back(c.face);
  const uint32_t fl = static_cast<uint32_t>(faces_.size());
  faces_.push_back({vt, vs, vl});
  faces_.push_back({vs, vt, *vr});
  for (uint32_t v : {vt, vs, vl}) vertex_faces_[v].push_back(fl);
  for (uint32_t v : {vs, vt, *vr}) vertex_faces_[v].push_back(fl + 1);
  prepared_neighbors_.clear();  // the fan is spent
  return true;
}

GridPos LeafMesh::PredictLastSplit() const {
  // The new vertex's faces are the walked wedge and the two added ones, so
  // its neighbours are vs and the walk's vertices vl .. vr; hostile input
  // can repeat one, hence the de-duplication the spec asks for.
  int64_t sum[3] = {0, 0, 0};
  int64_t n = 0;
  for (size_t i = 0; i < last_ring_.size(); ++i) {
    const uint32_t w = last_ring_[i];
    if (std::find(last_ring_.begin(), last_ring_.begin() + i, w) != last_ring_.begin() + i) continue;
    for (int k = 0; k < 3; ++k) sum[k] += positions_[w][k];
    ++n;
  }
  GridPos p{0, 0, 0};
  for (int k = 0; k < 3; ++k) p[k] = static_cast<int32_t>((sum[k] + n / 2) / n);
  return p;
}

uint32_t LeafMesh::WedgeSize(uint32_t vs, uint32_t vl, uint32_t vr) const {
  uint32_t next = vl;
  for (uint32_t count = 1; count <= vertex_faces_[vs].size(); ++count) {
    uint32_t f = FaceWithDirectedEdge(vs, next);
    if (f == UINT32_MAX) return 0;
    next = faces_[f][(CornerOf(faces_[f], vs) + 2) % 3];
    if (next == vr) return count;
  }
  return 0;
}

VertexSplit LeafMesh::LastSplit() const {
  // The split added (vt, vs, vl) and (vs, vt, vr) last and vt last.
  VertexSplit s;
  s.vs = split_vs_.back();
  s.wedge = split_moved_count_.back();
  s.vl = faces_[faces_.size() - 2][2];
  s.position = positions_.back();
  return s;
}

void LeafMesh::UndoLastSplit() {
  const uint32_t vs = split_vs_.back(), count = split_moved_count_.back();
  split_vs_.pop_back();
  split_moved_count_.pop_back();
  const uint32_t vt = static_cast<uint32_t>(positions_.size() - 1);
  const uint32_t fl = static_cast<uint32_t>(faces_.size() - 2);
  for (uint32_t f = fl; f < fl + 2; ++f)
    for (uint32_t v : faces_[f]) EraseValue(vertex_faces_[v], f);
  faces_.resize(fl);
  for (size_t i = moved_faces_.size() - count; i < moved_faces_.size(); ++i) {
    const uint32_t f = moved_faces_[i];
    faces_[f][CornerOf(faces_[f], vt)] = vs;
    vertex_faces_[vs].push_back(f);
  }
  moved_faces_.resize(moved_faces_.size() - count);
  positions_.pop_back();
  vertex_faces_.pop_back();
}

}  // namespace vdpm
