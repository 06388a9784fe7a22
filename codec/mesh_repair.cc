#include "codec/mesh_repair.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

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

StatusOr<Mesh> RepairMesh(const Mesh& input, RepairReport* report) {
  *report = RepairReport();
  if (input.triangles.empty()) return Status::Error("empty mesh: no faces");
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

  // 2. Drop degenerate and duplicate faces.
  std::vector<Triangle> faces;
  faces.reserve(input.triangles.size());
  std::unordered_map<uint64_t, std::vector<uint32_t>> seen;  // hash of sorted triple -> faces
  for (const Triangle& t : input.triangles) {
    Triangle w = {weld[t[0]], weld[t[1]], weld[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      ++report->degenerate_faces;
      continue;
    }
    Triangle s = w;
    std::sort(s.begin(), s.end());
    uint64_t h = (static_cast<uint64_t>(s[0]) * 0x9E3779B97F4A7C15ull) ^ (static_cast<uint64_t>(s[1]) << 21) ^ s[2];
    bool duplicate = false;
    for (uint32_t f : seen[h]) {
      Triangle o = faces[f];
      std::sort(o.begin(), o.end());
      if (o == s) duplicate = true;
    }
    if (duplicate) {
      ++report->duplicate_faces;
      continue;
    }
    seen[h].push_back(static_cast<uint32_t>(faces.size()));
    faces.push_back(w);
  }
  if (faces.empty()) return Status::Error("empty mesh: every face is degenerate");

  // 3. Edge -> faces; reject non-manifold edges.
  std::unordered_map<uint64_t, std::vector<uint32_t>> edge_faces;
  edge_faces.reserve(faces.size() * 2);
  for (uint32_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      auto& list = edge_faces[EdgeKey(faces[f][k], faces[f][(k + 1) % 3])];
      list.push_back(f);
      if (list.size() > 2)
        return Status::Error("non-manifold edge between input vertices " + std::to_string(faces[f][k]) + " and " +
                             std::to_string(faces[f][(k + 1) % 3]) + " (in 3 or more faces)");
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
        for (uint32_t g : edge_faces[EdgeKey(a, b)]) {
          if (g == f) continue;
          bool consistent = has_directed(faces[g], b, a);
          if (!state[g]) {
            if (!consistent) {
              std::swap(faces[g][1], faces[g][2]);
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
  }

  // 5. Split pinched vertices: one vertex per fan of faces joined by edges.
  std::vector<std::vector<uint32_t>> vertex_faces(n);
  for (uint32_t f = 0; f < faces.size(); ++f)
    for (uint32_t v : faces[f]) vertex_faces[v].push_back(f);
  std::vector<Vec3> positions;
  std::vector<uint32_t> new_index(n, UINT32_MAX);
  // Vertices keep their input order; extra fans' copies are appended after.
  // Corners of split vertices are remapped once every fan is known.
  std::vector<uint32_t> corner_index(3 * faces.size(), UINT32_MAX);
  for (uint32_t v = 0; v < n; ++v)
    if (!vertex_faces[v].empty()) {
      new_index[v] = static_cast<uint32_t>(positions.size());
      positions.push_back(input.positions[v]);
    }
  for (uint32_t v = 0; v < n; ++v) {
    if (weld[v] == v && vertex_faces[v].empty()) ++report->unused_vertices;
    const auto& vf = vertex_faces[v];
    if (vf.size() < 2) continue;
    std::map<uint32_t, int> fan;  // face -> fan id
    int fans = 0;
    for (uint32_t f0 : vf) {
      if (fan.count(f0)) continue;
      fan[f0] = fans;
      std::vector<uint32_t> stack = {f0};
      while (!stack.empty()) {
        uint32_t f = stack.back();
        stack.pop_back();
        for (uint32_t w : faces[f]) {
          if (w == v) continue;
          for (uint32_t g : edge_faces[EdgeKey(v, w)])
            if (!fan.count(g)) {
              fan[g] = fans;
              stack.push_back(g);
            }
        }
      }
      ++fans;
    }
    if (fans == 1) continue;
    report->split_vertices += fans - 1;
    std::vector<uint32_t> copy(fans);
    copy[0] = new_index[v];
    for (int i = 1; i < fans; ++i) {
      copy[i] = static_cast<uint32_t>(positions.size());
      positions.push_back(input.positions[v]);
    }
    for (uint32_t f : vf)
      for (int k = 0; k < 3; ++k)
        if (faces[f][k] == v) corner_index[3 * f + k] = copy[fan[f]];
  }
  for (uint32_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      faces[f][k] = corner_index[3 * f + k] != UINT32_MAX ? corner_index[3 * f + k] : new_index[faces[f][k]];

  Mesh out;
  out.positions = std::move(positions);
  out.triangles = std::move(faces);
  return out;
}

}  // namespace vdpm
