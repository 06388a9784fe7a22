#include "codec/partition/node_visibility.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "codec/view/view.h"

namespace vdpm {
namespace {

double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double Angle(const Vec3& a, const Vec3& b) { return std::acos(std::clamp(Dot(a, b), -1.0, 1.0)); }
Vec3 Unit(const Vec3& a) {
  const double n = std::sqrt(Dot(a, a));
  return n > 0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : Vec3{0, 0, 0};
}
double SignOf(double x) { return x < 0 ? -1.0 : 1.0; }  // +1 at 0

// The point of the octahedral square [-1, 1]^2 to a unit direction.
Vec3 FromSquare(double x, double y) {
  double z = 1 - std::fabs(x) - std::fabs(y);
  if (z < 0) {
    const double fx = (1 - std::fabs(y)) * SignOf(x), fy = (1 - std::fabs(x)) * SignOf(y);
    x = fx, y = fy;
  }
  return Unit({x, y, z});
}

// The angle between unit `v` and the great-circle arc from unit p to unit q
// (shorter than a half turn).
double AngleToArc(const Vec3& v, const Vec3& p, const Vec3& q) {
  const double endpoints = std::min(Angle(v, p), Angle(v, q));
  const Vec3 n = Unit(Cross(p, q));
  const double off = Dot(v, n);
  const Vec3 w{v[0] - off * n[0], v[1] - off * n[1], v[2] - off * n[2]};  // v in the arc's plane
  if (Dot(w, w) < 1e-24) return endpoints;
  // The foot of v on the circle lies inside the arc: the nearest point.
  if (Dot(Cross(p, w), n) >= 0 && Dot(Cross(w, q), n) >= 0) return std::atan2(std::fabs(off), std::sqrt(Dot(w, w)));
  return endpoints;
}

size_t MaskBytes(uint32_t resolution) { return (resolution * resolution + 7) / 8; }

void WriteMask(const std::vector<uint16_t>& cells, uint32_t resolution, ByteWriter* out) {
  std::vector<uint8_t> mask(MaskBytes(resolution), 0);
  for (uint16_t c : cells) mask[c / 8] |= static_cast<uint8_t>(1u << (c % 8));
  out->Bytes(mask);
}

std::vector<uint16_t> ReadMask(ByteReader* in, uint32_t resolution, const char* what) {
  std::vector<uint16_t> cells;
  const size_t bytes = MaskBytes(resolution);
  const uint8_t* mask = in->Bytes(bytes);
  if (!mask) return cells;
  const uint32_t count = resolution * resolution;
  for (uint32_t c = 0; c < 8 * bytes; ++c) {
    if (!(mask[c / 8] >> (c % 8) & 1)) continue;
    if (c >= count) {
      in->Fail(std::string(what) + ": bit " + std::to_string(c) + " set past the " + std::to_string(count) + " cells");
      return {};
    }
    cells.push_back(static_cast<uint16_t>(c));
  }
  return cells;
}

}  // namespace

uint32_t OctahedralCell(const Vec3& d, uint32_t resolution) {
  const double l1 = std::fabs(d[0]) + std::fabs(d[1]) + std::fabs(d[2]);
  double x = d[0] / l1, y = d[1] / l1;
  if (d[2] < 0) {
    const double fx = (1 - std::fabs(y)) * SignOf(x), fy = (1 - std::fabs(x)) * SignOf(y);
    x = fx, y = fy;
  }
  auto index = [&](double t) {
    const double i = std::floor((t + 1) / 2 * resolution);
    return static_cast<uint32_t>(std::clamp(i, 0.0, double(resolution - 1)));
  };
  return index(y) * resolution + index(x);
}

Vec3 CellCentre(uint32_t cell, uint32_t resolution) {
  const double w = 2.0 / resolution;
  return FromSquare(-1 + (cell % resolution + 0.5) * w, -1 + (cell / resolution + 0.5) * w);
}

double CellCos(uint32_t cell, uint32_t resolution, const Vec3& v) {
  if (OctahedralCell(v, resolution) == cell) return 1;
  // Outside the cell its nearest point is on one of the four sides, each a
  // straight segment of the square and so a great-circle arc.
  const double w = 2.0 / resolution;
  const double x0 = -1 + (cell % resolution) * w, y0 = -1 + (cell / resolution) * w;
  const Vec3 corner[4] = {FromSquare(x0, y0), FromSquare(x0 + w, y0), FromSquare(x0 + w, y0 + w), FromSquare(x0, y0 + w)};
  double nearest = M_PI;
  for (int side = 0; side < 4; ++side) nearest = std::min(nearest, AngleToArc(v, corner[side], corner[(side + 1) % 4]));
  return std::cos(nearest);
}

Status CheckVisibilityResolution(uint32_t resolution) {
  if (resolution < 2 || resolution > kMaxVisibilityResolution || resolution % 2)
    return Status::Error("visibility resolution " + std::to_string(resolution) + " out of range (even, 2.." +
                         std::to_string(kMaxVisibilityResolution) + ")");
  return Status();
}

std::vector<NodeVisibility> ComputeLeafVisibility(const std::vector<LeafVertices>& leaves, uint32_t resolution) {
  std::vector<NodeVisibility> out(leaves.size());
  const uint32_t cells = resolution * resolution;
  for (size_t leaf = 0; leaf < leaves.size(); ++leaf) {
    const LeafVertices& lv = leaves[leaf];
    std::vector<uint64_t> vertex_count(cells, 0);
    std::vector<bool> face_hit(cells, false);
    for (const Vec3& n : lv.normals)
      if (Dot(n, n) > 0) ++vertex_count[OctahedralCell(n, resolution)];
    for (const Vec3& n : lv.face_normals)
      if (Dot(n, n) > 0) face_hit[OctahedralCell(n, resolution)] = true;
    const uint64_t largest = *std::max_element(vertex_count.begin(), vertex_count.end());
    const bool any_face = std::find(face_hit.begin(), face_hit.end(), true) != face_hit.end();
    // Both sets or neither (the record's rule): a leaf whose normals are all
    // zero counts as having none.
    if (largest == 0 || !any_face) continue;
    NodeVisibility& d = out[leaf];
    for (uint32_t c = 0; c < cells; ++c) {
      if (face_hit[c]) d.face_cells.push_back(static_cast<uint16_t>(c));
      if (!vertex_count[c]) continue;
      d.vertex_cells.push_back(static_cast<uint16_t>(c));
      const double w = std::round(255.0 * double(vertex_count[c]) / double(largest));
      d.vertex_weights.push_back(static_cast<uint8_t>(std::clamp(w, 1.0, 255.0)));
    }
  }
  return out;
}

void WriteNodeVisibility(const NodeVisibility& v, uint32_t resolution, ByteWriter* out) {
  WriteMask(v.vertex_cells, resolution, out);
  WriteMask(v.face_cells, resolution, out);
  for (uint8_t w : v.vertex_weights) out->U8(w);
}

NodeVisibility ReadNodeVisibility(ByteReader* in, uint32_t resolution) {
  NodeVisibility v;
  v.vertex_cells = ReadMask(in, resolution, "visibility vertex cells");
  v.face_cells = ReadMask(in, resolution, "visibility face cells");
  if (!in->ok()) return {};
  if (v.vertex_cells.empty() != v.face_cells.empty()) {
    in->Fail(v.vertex_cells.empty() ? "visibility: face cells without vertex cells"
                                    : "visibility: vertex cells without face cells");
    return {};
  }
  for (size_t i = 0; i < v.vertex_cells.size(); ++i) {
    const uint8_t w = in->U8();
    if (!in->ok()) return {};
    if (w == 0) {
      in->Fail("visibility: weight 0 for vertex cell " + std::to_string(v.vertex_cells[i]) + " (range 1..255)");
      return {};
    }
    v.vertex_weights.push_back(w);
  }
  return v;
}

double EstimatedMeanAngle(const NodeVisibility& d, uint32_t resolution, const Vec3& v, bool visible_only) {
  double sum = 0, weight = 0, visible_sum = 0, visible_weight = 0;
  for (size_t i = 0; i < d.vertex_cells.size(); ++i) {
    const double c = std::clamp(Dot(CellCentre(d.vertex_cells[i], resolution), v), -1.0, 1.0);
    sum += d.vertex_weights[i] * std::acos(c);
    weight += d.vertex_weights[i];
    if (c > 0) visible_sum += d.vertex_weights[i] * std::acos(c), visible_weight += d.vertex_weights[i];
  }
  return visible_only && visible_weight > 0 ? visible_sum / visible_weight : sum / weight;
}

double EstimatedLargestCos(const NodeVisibility& d, uint32_t resolution, const Vec3& v) {
  double best = -1;
  for (uint16_t cell : d.vertex_cells) best = std::max(best, CellCos(cell, resolution, v));
  return std::clamp(best, -1.0, 1.0);
}

double FaceCosBound(const NodeVisibility& d, uint32_t resolution, const Vec3& u) {
  double best = -1;
  for (uint16_t cell : d.face_cells) best = std::max(best, CellCos(cell, resolution, u));
  // A little slack for rounding: a normal on a cell's edge may fall either side.
  return std::min(1.0, best + 1e-9);
}

bool MayFaceEye(const NodeVisibility& d, uint32_t resolution, const Vec3& centre, double radius, const Vec3& eye) {
  const Vec3 to_eye{eye[0] - centre[0], eye[1] - centre[1], eye[2] - centre[2]};
  const double distance = std::sqrt(Dot(to_eye, to_eye));
  if (distance <= radius) return true;
  return distance * FaceCosBound(d, resolution, Unit(to_eye)) + radius > 0;
}

}  // namespace vdpm
