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

bool LeafMesh::ApplySplit(uint32_t vs, uint32_t vl, uint32_t wedge, const GridPos& position, uint32_t* vr) {
  if (vs >= positions_.size() || vl >= positions_.size() || wedge == 0 || wedge > vertex_faces_[vs].size()) return false;
  const size_t first = moved_faces_.size();
  uint32_t next = vl;
  for (uint32_t i = 0; i < wedge; ++i) {
    uint32_t f = FaceWithDirectedEdge(vs, next);
    if (f == UINT32_MAX || std::find(moved_faces_.begin() + first, moved_faces_.end(), f) != moved_faces_.end()) {
      moved_faces_.resize(first);
      return false;
    }
    moved_faces_.push_back(f);
    next = faces_[f][(CornerOf(faces_[f], vs) + 2) % 3];
  }
  if (next == vl) {
    moved_faces_.resize(first);
    return false;
  }
  split_vs_.push_back(vs);
  split_moved_count_.push_back(wedge);
  *vr = next;
  const uint32_t vt = static_cast<uint32_t>(positions_.size());
  positions_.push_back(position);
  vertex_faces_.emplace_back();
  vertex_faces_.back().reserve(wedge + 2);
  for (size_t i = first; i < moved_faces_.size(); ++i) {
    const uint32_t f = moved_faces_[i];
    faces_[f][CornerOf(faces_[f], vs)] = vt;
    EraseValue(vertex_faces_[vs], f);
    vertex_faces_[vt].push_back(f);
  }
  const uint32_t fl = static_cast<uint32_t>(faces_.size());
  faces_.push_back({vt, vs, vl});
  faces_.push_back({vs, vt, *vr});
  for (uint32_t v : {vt, vs, vl}) vertex_faces_[v].push_back(fl);
  for (uint32_t v : {vs, vt, *vr}) vertex_faces_[v].push_back(fl + 1);
  return true;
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

GridPos LeafMesh::PredictPosition(uint32_t v) const {
  // Distinct neighbours, gathered without sorting (the mean ignores order).
  uint32_t local[32];
  std::vector<uint32_t> spill;
  size_t count = 0;
  auto seen = [&](uint32_t w) {
    for (size_t i = 0; i < std::min<size_t>(count, 32); ++i)
      if (local[i] == w) return true;
    return std::find(spill.begin(), spill.end(), w) != spill.end();
  };
  int64_t sum[3] = {0, 0, 0};
  for (uint32_t f : vertex_faces_[v])
    for (uint32_t w : faces_[f]) {
      if (w == v || seen(w)) continue;
      if (count < 32) local[count] = w;
      else spill.push_back(w);
      ++count;
      for (int k = 0; k < 3; ++k) sum[k] += positions_[w][k];
    }
  GridPos p{0, 0, 0};
  const int64_t n = static_cast<int64_t>(count);
  if (n)
    for (int k = 0; k < 3; ++k) p[k] = static_cast<int32_t>((sum[k] + n / 2) / n);
  return p;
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
