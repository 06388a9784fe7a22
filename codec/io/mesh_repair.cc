#include "codec/io/mesh_repair.h"

#include <algorithm>
#include <numeric>

namespace vdpm {
namespace {

uint64_t EdgeKey(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | b;
}

}  // namespace

std::vector<std::string> RepairReport::warnings() const {
  std::vector<std::string> w;
  auto add = [&](size_t n, const char* what) {
    if (n) w.push_back(std::to_string(n) + " " + what);
  };
  add(welded_vertices, "vertices welded into others at identical positions");
  add(degenerate_faces, "degenerate faces dropped (a vertex repeated after welding)");
  add(duplicate_faces, "duplicate faces dropped");
  add(flipped_faces, "faces flipped to make orientation consistent");
  add(split_vertices, "pinched (non-manifold) vertices split");
  add(unused_vertices, "unused vertices dropped");
  return w;
}

StatusOr<Mesh> RepairMesh(const Mesh& input, RepairReport* report, std::vector<uint32_t>* source_vertex,
                          std::vector<uint32_t>* source_face) {
  *report = RepairReport();
  if (input.triangles.empty()) return Status::Error("empty mesh: no faces");
  // Face sides are numbered 3f + k in 32 bits.
  if (input.triangles.size() > UINT32_MAX / 3)
    return Status::Error("too many faces: " + std::to_string(input.triangles.size()) + " (at most " +
                         std::to_string(UINT32_MAX / 3) + ")");
  const size_t n = input.positions.size();

  // 1. Weld identical positions (-0.0 equals 0.0). Order: by first occurrence.
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto pos = [&](uint32_t i) {
    Vec3 p = input.positions[i];
    for (double& c : p) c = c + 0.0;  // folds -0.0 into 0.0
    return p;
  };
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return pos(a) < pos(b); });
  std::vector<uint32_t> weld(n);
  for (size_t i = 0; i < n; ++i) {
    bool same = i > 0 && pos(order[i]) == pos(order[i - 1]);
    weld[order[i]] = same ? weld[order[i - 1]] : order[i];
    if (same) ++report->welded_vertices;
  }

  // 2. Drop degenerate and duplicate faces: a face is a duplicate of the
  // first face with the same three vertices (in any order).
  std::vector<Triangle> welded, sorted;
  std::vector<uint32_t> welded_source;
  welded.reserve(input.triangles.size());
  for (uint32_t f = 0; f < input.triangles.size(); ++f) {
    const Triangle& t = input.triangles[f];
    Triangle w = {weld[t[0]], weld[t[1]], weld[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      ++report->degenerate_faces;
      continue;
    }
    welded.push_back(w);
    welded_source.push_back(f);
    std::sort(w.begin(), w.end());
    sorted.push_back(w);
  }
  std::vector<uint32_t> by_vertices(welded.size());
  std::iota(by_vertices.begin(), by_vertices.end(), 0u);
  std::stable_sort(by_vertices.begin(), by_vertices.end(),
                   [&](uint32_t a, uint32_t b) { return sorted[a] < sorted[b]; });
  std::vector<bool> duplicate(welded.size(), false);
  for (size_t i = 1; i < by_vertices.size(); ++i)
    if (sorted[by_vertices[i]] == sorted[by_vertices[i - 1]]) duplicate[by_vertices[i]] = true;
  std::vector<Triangle> faces;
  faces.reserve(welded.size());
  if (source_face) source_face->clear();
  for (size_t i = 0; i < welded.size(); ++i)
    if (duplicate[i]) {
      ++report->duplicate_faces;
    } else {
      faces.push_back(welded[i]);
      if (source_face) source_face->push_back(welded_source[i]);
    }
  if (faces.empty()) return Status::Error("empty mesh: every face is degenerate");

  // 3. Edges: reject an edge in three or more faces (naming the first face,
  // in face order, that makes it so); then for every side k of every face f
  // (from corner k to corner k+1), the other face on that edge, across[3f+k].
  struct Side {
    uint64_t edge;
    uint32_t side;  // 3f + k
    bool operator<(const Side& o) const { return edge != o.edge ? edge < o.edge : side < o.side; }
  };
  std::vector<Side> sides(3 * faces.size());
  for (uint32_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) sides[3 * f + k] = {EdgeKey(faces[f][k], faces[f][(k + 1) % 3]), 3 * f + k};
  std::sort(sides.begin(), sides.end());
  constexpr uint32_t kNone = UINT32_MAX;
  uint32_t first_third = kNone;
  std::vector<uint32_t> across(3 * faces.size(), kNone);
  for (size_t i = 0; i < sides.size();) {
    size_t j = i;
    while (j < sides.size() && sides[j].edge == sides[i].edge) ++j;
    if (j - i > 2) first_third = std::min(first_third, sides[i + 2].side);
    if (j - i == 2) across[sides[i].side] = sides[i + 1].side / 3, across[sides[i + 1].side] = sides[i].side / 3;
    i = j;
  }
  if (first_third != kNone) {
    const Triangle& t = faces[first_third / 3];
    const int k = static_cast<int>(first_third % 3);
    return Status::Error("non-manifold edge between input vertices " + std::to_string(t[k]) + " and " +
                         std::to_string(t[(k + 1) % 3]) + " (in 3 or more faces)");
  }

  // 4. Consistent orientation per component, by breadth-first flood.
  auto has_directed = [&](const Triangle& t, uint32_t a, uint32_t b) {
    for (int k = 0; k < 3; ++k)
      if (t[k] == a && t[(k + 1) % 3] == b) return true;
    return false;
  };
  std::vector<int8_t> state(faces.size(), 0);  // 0 unvisited, 1 visited
  std::vector<uint32_t> queue;
  for (uint32_t start = 0; start < faces.size(); ++start) {
    if (state[start]) continue;
    state[start] = 1;
    queue.assign(1, start);
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      uint32_t f = queue[qi];
      for (int k = 0; k < 3; ++k) {
        uint32_t a = faces[f][k], b = faces[f][(k + 1) % 3];
        const uint32_t g = across[3 * f + k];
        if (g == kNone) continue;
        bool consistent = has_directed(faces[g], b, a);
        if (!state[g]) {
          if (!consistent) {
            // Reversing g swaps its corners 1 and 2, so its sides 0 and 2.
            std::swap(faces[g][1], faces[g][2]);
            std::swap(across[3 * g], across[3 * g + 2]);
            ++report->flipped_faces;
          }
          state[g] = 1;
          queue.push_back(g);
        } else if (!consistent) {
          return Status::Error("non-orientable surface (at the edge between input vertices " + std::to_string(a) +
                               " and " + std::to_string(b) + ")");
        }
      }
    }
  }

  // 5. Split pinched vertices: one vertex per fan of faces joined by edges.
  std::vector<std::vector<uint32_t>> vertex_faces(n);
  for (uint32_t f = 0; f < faces.size(); ++f)
    for (uint32_t v : faces[f]) vertex_faces[v].push_back(f);
  std::vector<Vec3> positions;
  std::vector<uint32_t> source;  // input vertex of each vertex of `positions`
  std::vector<uint32_t> new_index(n, UINT32_MAX);
  // Vertices keep their input order; extra fans' copies are appended after.
  // Corners of split vertices are remapped once every fan is known.
  std::vector<uint32_t> corner_index(3 * faces.size(), UINT32_MAX);
  for (uint32_t v = 0; v < n; ++v)
    if (!vertex_faces[v].empty()) {
      new_index[v] = static_cast<uint32_t>(positions.size());
      positions.push_back(input.positions[v]);
      source.push_back(v);
    }
  std::vector<int> fan(faces.size(), -1);  // face -> fan id round the vertex in hand; reset after it
  std::vector<uint32_t> stack;
  for (uint32_t v = 0; v < n; ++v) {
    if (weld[v] == v && vertex_faces[v].empty()) ++report->unused_vertices;
    const auto& vf = vertex_faces[v];
    if (vf.size() < 2) continue;
    int fans = 0;
    for (uint32_t f0 : vf) {
      if (fan[f0] >= 0) continue;
      fan[f0] = fans;
      stack.assign(1, f0);
      while (!stack.empty()) {
        uint32_t f = stack.back();
        stack.pop_back();
        // The two sides of f at v: the faces across them share an edge with f at v.
        for (int k = 0; k < 3; ++k) {
          if (faces[f][k] != v && faces[f][(k + 1) % 3] != v) continue;
          const uint32_t g = across[3 * f + k];
          if (g != kNone && fan[g] < 0) {
            fan[g] = fans;
            stack.push_back(g);
          }
        }
      }
      ++fans;
    }
    if (fans > 1) {
      report->split_vertices += fans - 1;
      std::vector<uint32_t> copy(fans);
      copy[0] = new_index[v];
      for (int i = 1; i < fans; ++i) {
        copy[i] = static_cast<uint32_t>(positions.size());
        positions.push_back(input.positions[v]);
        source.push_back(v);
      }
      for (uint32_t f : vf)
        for (int k = 0; k < 3; ++k)
          if (faces[f][k] == v) corner_index[3 * f + k] = copy[fan[f]];
    }
    for (uint32_t f : vf) fan[f] = -1;
  }
  for (uint32_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      faces[f][k] = corner_index[3 * f + k] != UINT32_MAX ? corner_index[3 * f + k] : new_index[faces[f][k]];

  if (source_vertex) *source_vertex = std::move(source);
  Mesh out;
  out.positions = std::move(positions);
  out.triangles = std::move(faces);
  return out;
}

}  // namespace vdpm
