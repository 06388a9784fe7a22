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
  const Vec3 pq = Cross(p, q);
  if (Dot(pq, pq) < 1e-30) return endpoints;  // a degenerate arc: a point
  const Vec3 n = Unit(pq);
  const double off = Dot(v, n);
  const Vec3 w{v[0] - off * n[0], v[1] - off * n[1], v[2] - off * n[2]};  // v in the arc's plane
  if (Dot(w, w) < 1e-24) return endpoints;
  // The foot of v on the circle lies inside the arc: the nearest point.
  if (Dot(Cross(p, w), n) >= 0 && Dot(Cross(w, q), n) >= 0) return std::atan2(std::fabs(off), std::sqrt(Dot(w, w)));
  return endpoints;
}

// The unit direction's point of the octahedral square (FromSquare's inverse).
void ToSquare(const Vec3& d, double* x, double* y) {
  const double l1 = std::fabs(d[0]) + std::fabs(d[1]) + std::fabs(d[2]);
  *x = d[0] / l1, *y = d[1] / l1;
  if (d[2] < 0) {
    const double fx = (1 - std::fabs(*y)) * SignOf(*x), fy = (1 - std::fabs(*x)) * SignOf(*y);
    *x = fx, *y = fy;
  }
}

// The angle between unit `v` and the image on the sphere of the square's
// segment from (xa, ya) to (xb, yb), which stays in one quadrant: a
// great-circle arc on each face of the octahedron it crosses, so split where
// it crosses the fold |x| + |y| = 1.
double AngleToSegment(const Vec3& v, double xa, double ya, double xb, double yb) {
  const double sx = SignOf(xa + xb), sy = SignOf(ya + yb);
  const double fa = sx * xa + sy * ya - 1, fb = sx * xb + sy * yb - 1;
  if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) {
    const double t = fa / (fa - fb), xm = xa + t * (xb - xa), ym = ya + t * (yb - ya);
    const Vec3 m = FromSquare(xm, ym);
    return std::min(AngleToArc(v, FromSquare(xa, ya), m), AngleToArc(v, m, FromSquare(xb, yb)));
  }
  return AngleToArc(v, FromSquare(xa, ya), FromSquare(xb, yb));
}

// The largest dot(n, v) over the directions n of the square's rectangle
// [x0, x1] x [y0, y1] (within one cell, so within one quadrant): 1 when v
// falls in it, else the cosine of the angle from v to its nearest side.
double RectangleCos(double x0, double x1, double y0, double y1, const Vec3& v) {
  double x, y;
  ToSquare(v, &x, &y);
  if (x >= x0 && x <= x1 && y >= y0 && y <= y1) return 1;
  const double cx[4] = {x0, x1, x1, x0}, cy[4] = {y0, y0, y1, y1};
  double nearest = M_PI;
  for (int side = 0; side < 4; ++side)
    nearest = std::min(nearest, AngleToSegment(v, cx[side], cy[side], cx[(side + 1) % 4], cy[(side + 1) % 4]));
  return std::cos(nearest);
}

constexpr int kExtentSteps = 4;  // quarters of a cell's side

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

bool ValidExtent(uint8_t e) { return (e & 3) <= (e >> 2 & 3) && (e >> 4 & 3) <= (e >> 6 & 3); }

double ExtentCos(uint32_t cell, uint8_t e, uint32_t resolution, const Vec3& v) {
  const double w = 2.0 / resolution, step = w / kExtentSteps;
  const double x0 = -1 + (cell % resolution) * w, y0 = -1 + (cell / resolution) * w;
  // Never above the whole cell's bound (CellCos decides "v in the cell" by
  // the cell index, which rounds differently on the cell's sides).
  return std::min(CellCos(cell, resolution, v),
                  RectangleCos(x0 + (e & 3) * step, x0 + ((e >> 2 & 3) + 1) * step, y0 + (e >> 4 & 3) * step,
                               y0 + ((e >> 6 & 3) + 1) * step, v));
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
    // Each cell's normals' first and last quarter column and row.
    std::vector<int> first_x(cells, kExtentSteps - 1), last_x(cells, 0), first_y(cells, kExtentSteps - 1), last_y(cells, 0);
    const double w = 2.0 / resolution;
    for (const Vec3& n : lv.normals) {
      if (!(Dot(n, n) > 0)) continue;
      const uint32_t c = OctahedralCell(n, resolution);
      ++vertex_count[c];
      double x, y;
      ToSquare(n, &x, &y);
      // Rounded outward: a normal on a quarter's side counts in both.
      auto quarter = [&](double t, double t0, int* first, int* last) {
        const double u = (t - t0) / w * kExtentSteps;
        *first = std::min(*first, std::clamp(int(std::floor(u - 1e-9)), 0, kExtentSteps - 1));
        *last = std::max(*last, std::clamp(int(std::floor(u + 1e-9)), 0, kExtentSteps - 1));
      };
      quarter(x, -1 + (c % resolution) * w, &first_x[c], &last_x[c]);
      quarter(y, -1 + (c / resolution) * w, &first_y[c], &last_y[c]);
    }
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
      d.vertex_extents.push_back(static_cast<uint8_t>(first_x[c] | last_x[c] << 2 | first_y[c] << 4 | last_y[c] << 6));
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
  for (uint8_t e : v.vertex_extents) out->U8(e);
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
  for (size_t i = 0; i < v.vertex_cells.size(); ++i) {
    const uint8_t e = in->U8();
    if (!in->ok()) return {};
    if (!ValidExtent(e)) {
      in->Fail("visibility: extent " + std::to_string(e) + " of vertex cell " + std::to_string(v.vertex_cells[i]) +
               " is empty (a first quarter past the last)");
      return {};
    }
    v.vertex_extents.push_back(e);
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
  for (size_t i = 0; i < d.vertex_cells.size(); ++i)
    best = std::max(best, ExtentCos(d.vertex_cells[i], d.vertex_extents[i], resolution, v));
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
