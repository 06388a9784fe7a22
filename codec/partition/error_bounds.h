// Error bounds (issue 16): an upper bound on the two-sided Hausdorff distance
// between two triangle surfaces, every point of every face counted (not only
// the vertices), for the hierarchy's per-layer error_bound_q.
//
// How (spec/vdpm-format-v2.md, section 8, "Errors are bounds"):
//  * exact point-triangle distances, nearest faces found through a bounding
//    volume hierarchy (TriangleBvh);
//  * a face whose three corners are a face of the other surface (same
//    positions, any order or orientation) is at distance 0 and skipped;
//  * every other face gets an upper bound on the distance of its points to
//    the other surface, the smaller of two conservative rules:
//      - Lipschitz: the distance to a set is 1-Lipschitz, so every point of
//        a triangle with corner distances d_i is within max d_i + c of the
//        set, c the triangle's covering radius (the farthest any of its
//        points lies from its nearest corner: the circumradius when no
//        angle is obtuse, else half the longest side);
//      - convexity: the distance to one face t of the other surface is
//        convex, so on the triangle it is below the linear interpolation of
//        its corner values; the surface's distance is below the lower
//        envelope of these interpolations over a few candidate faces (the
//        nearest faces of the corners and of the centroid, and those of the
//        piece it was split from), whose maximum is computed exactly;
//  * faces whose bound exceeds the largest distance measured exactly so far
//    (a lower bound of the Hausdorff distance) by more than the tolerance
//    are split in two at the midpoint of their longest side, depth first
//    (one face's pieces after another's), until none does.
// The result is deterministic: it depends only on the two surfaces (their
// positions and face lists, in order) and the options.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/coding/grid.h"
#include "codec/io/mesh.h"

namespace vdpm {

// A triangle surface: faces index positions. Unused positions are ignored.
struct TriangleSurface {
  std::vector<Vec3> positions;
  std::vector<Triangle> faces;
};

// Squared distance from p to the closed triangle abc (region tests after
// Ericson, Real-Time Collision Detection, 5.1.5). Degenerate triangles
// (zero area, repeated corners) give the distance to their segments/point.
double PointTriangleDistance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Nearest-face queries on a surface. Keeps a reference: `surface` must
// outlive it, unchanged.
class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleSurface& surface);

  struct Hit {
    double distance2;  // squared distance to the nearest face; INFINITY if there is none
    uint32_t face;     // that face's index; UINT32_MAX if there is none
  };
  // The nearest face to p (ties: any of them). `hint`, a face index or
  // UINT32_MAX, is tried first: a nearby face speeds the search up, the
  // answer's distance does not depend on it.
  Hit Nearest(const Vec3& p, uint32_t hint = UINT32_MAX) const;
  double FaceDistance2(const Vec3& p, uint32_t face) const;
  // Whether some face has exactly the corner positions of {a, b, c} (in
  // any order).
  bool HasFace(const Vec3& a, const Vec3& b, const Vec3& c) const;
  // A face with a corner at exactly p, or UINT32_MAX: p's nearest face at
  // distance 0, found without a search (a coarser resolution's vertices are
  // the full one's, and most full vertices are the coarser one's).
  uint32_t FaceAtCorner(const Vec3& p) const;
  const TriangleSurface& surface() const { return surface_; }

 private:
  // Boxes in binary32, rounded outwards (exact for grid coordinates): half
  // the memory the traversal reads.
  struct Box {
    float lo[3], hi[3];
  };
  struct Node {
    Box box;
    uint32_t first, count;  // leaf: faces order_[first .. first + count); inner: count 0, children first, first + 1
  };
  // Siblings share one cache line (node 2i and 2i + 1; node 0 the root).
  struct alignas(64) NodePair {
    Node node[2];
  };
  Node& NodeAt(uint32_t i) { return pairs_[i >> 1].node[i & 1]; }
  const Node& NodeAt(uint32_t i) const { return pairs_[i >> 1].node[i & 1]; }
  struct FaceCorners {
    Vec3 a, b, c;
  };
  using Key = std::array<Vec3, 3>;  // corners, sorted
  Key FaceKey(uint32_t face) const;
  const TriangleSurface& surface_;
  std::vector<uint32_t> order_;         // the faces in leaf order
  std::vector<uint32_t> slot_;          // each face's place in order_
  struct FloatCorners {
    float a[3], b[3], c[3];
  };
  FaceCorners CornersAt(uint32_t slot) const;
  bool corners_are_float_ = false;      // every corner exact in binary32: kept in float_corners_
  std::vector<FaceCorners> corners_;    // else here; both in leaf order
  std::vector<FloatCorners> float_corners_;
  std::vector<Box> face_boxes_;         // each face's box, in leaf order
  std::vector<NodePair> pairs_;
  std::vector<uint32_t> key_table_;   // hash table of faces by sorted corners; UINT32_MAX: empty
  std::vector<uint32_t> corner_table_;  // hash table of vertices (as a face with that corner, 3 f + k); UINT32_MAX: empty
};

struct HausdorffOptions {
  // Refinement stops once no face's bound exceeds the largest measured
  // distance D by more than max(relative_tolerance * D, absolute_tolerance)
  // (absolute_tolerance in the positions' unit; the encoder works in grid
  // steps, and 1/16 step is the unit error_bound_q is coded in).
  double relative_tolerance = 0.05;
  double absolute_tolerance = 1.0 / 16;
  // Splits at most; past it the bound is what the remaining faces' bounds
  // give (still a bound, only looser).
  size_t max_refinements = size_t{1} << 20;
  // The caller takes the largest of the result and `floor` anyway: pieces
  // whose bound is at most floor are not refined, and the upper bound
  // returned is at least floor.
  double floor = 0;
};

struct HausdorffBounds {
  double lower = 0;  // a distance attained by some point: lower <= Hausdorff distance
  double upper = 0;  // Hausdorff distance <= upper (INFINITY when one surface has no faces and the other has)
};

// Two-sided Hausdorff distance between the surfaces `a` and `b` (the
// indexed surface), bracketed. Both surfaces' faces count as point sets;
// their orientation does not matter.
HausdorffBounds HausdorffDistanceBounds(const TriangleSurface& a, const TriangleBvh& b,
                                        const HausdorffOptions& options = {});
HausdorffBounds HausdorffDistanceBounds(const TriangleSurface& a, const TriangleSurface& b,
                                        const HausdorffOptions& options = {});
// The same with `a` indexed too (a_index.surface() is a), and a promise
// from the caller: every face of `a` that is also a face of `within_floor`'s
// surface (null: none) lies within options.floor of b (as a face of a finer
// resolution whose bound is the floor does). Those faces are not measured:
// the result is a bound if the promise holds.
HausdorffBounds HausdorffDistanceBounds(const TriangleBvh& a_index, const TriangleBvh& b_index,
                                        const HausdorffOptions& options, const TriangleBvh* within_floor);

// A distance in grid steps as error_bound_q codes it (1/16ths of a step,
// like error_q), rounded up with a margin for the rounding of the
// computation: never below `grid_steps`. 0 gives 0; anything at or above
// 2^32 - 1 units, infinity and NaN give UINT32_MAX.
uint32_t QuantizeErrorBoundUp(double grid_steps);

// One leaf's bounds, resolution by resolution (base = layer 0, then each
// layer), against its full-resolution surface, as the encoder computes
// them: positions are grid points, distances in grid steps.
class LeafErrorBounds {
 public:
  LeafErrorBounds(const std::vector<GridPos>& full_positions, const std::vector<Triangle>& full_faces,
                  const HausdorffOptions& options = {});
  LeafErrorBounds(const LeafErrorBounds&) = delete;  // full_index_ refers to full_
  LeafErrorBounds& operator=(const LeafErrorBounds&) = delete;
  // The next resolution's surface (base first), kept until Quantized().
  void AddResolution(const std::vector<GridPos>& positions, const std::vector<Triangle>& faces);
  // The full resolution, last: bound 0, nothing kept or computed.
  void AddFullResolution();
  // Computes, finest first, each resolution's bound and returns the
  // error_bound_q of each resolution added, in order: QuantizeErrorBoundUp of
  // the largest bound of that resolution and every later one (so a
  // resolution is refined only down to the next finer one's bound). Each is
  // a bound of its own resolution, the sequence is non-increasing, 0 at the
  // full resolution; UINT32_MAX (from INFINITY) when exactly one of a
  // resolution and the full one has no faces.
  std::vector<uint32_t> Quantized() const;

 private:
  TriangleSurface full_;
  TriangleBvh full_index_;
  HausdorffOptions options_;
  std::vector<TriangleSurface> resolutions_;
  bool full_added_ = false;
};

// The Vec3 surface of grid points (exact: coordinates below 2^24).
TriangleSurface GridSurface(const std::vector<GridPos>& positions, const std::vector<Triangle>& faces);

}  // namespace vdpm
