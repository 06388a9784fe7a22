#include "codec/partition/error_bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "codec/decoding/decoder.h"
#include "codec/coding/encoder.h"
#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

// Largest distance from points of `from` (its corners and a barycentric
// lattice of `n` steps per side on each face) to the surface `to`, by brute
// force: a lower bound of the one-sided Hausdorff distance.
double SampledDistance(const TriangleSurface& from, const TriangleSurface& to, int n) {
  double worst2 = 0;
  for (const Triangle& t : from.faces)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double u = double(i) / n, v = double(j) / n, w = 1 - u - v;
        Vec3 p;
        for (int k = 0; k < 3; ++k)
          p[k] = w * from.positions[t[0]][k] + u * from.positions[t[1]][k] + v * from.positions[t[2]][k];
        double best = INFINITY;
        for (const Triangle& s : to.faces)
          best = std::min(best, PointTriangleDistance2(p, to.positions[s[0]], to.positions[s[1]], to.positions[s[2]]));
        worst2 = std::max(worst2, best);
      }
  return std::sqrt(worst2);
}
double SampledHausdorff(const TriangleSurface& a, const TriangleSurface& b, int n) {
  return std::max(SampledDistance(a, b, n), SampledDistance(b, a, n));
}

// Tight: within the refinement tolerance (5% or 1/16) of the true value.
void ExpectBracket(const HausdorffBounds& r, double truth) {
  EXPECT_LE(r.lower, truth + 1e-9);
  EXPECT_GE(r.upper, truth - 1e-9);
  EXPECT_LE(r.upper, std::max(truth * 1.05, truth + 1.0 / 16) + 1e-9);
}

TEST(ErrorBounds, PointTriangleDistanceMatchesDenseSearch) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-3, 3);
  for (int trial = 0; trial < 200; ++trial) {
    Vec3 c[3], p;
    for (auto& v : c)
      for (double& x : v) x = coord(rng);
    for (double& x : p) x = coord(rng);
    if (trial % 10 == 0) c[2] = c[1];  // degenerate: a segment
    const double exact = PointTriangleDistance2(p, c[0], c[1], c[2]);
    double sampled = INFINITY;
    const int n = 200;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double u = double(i) / n, v = double(j) / n, w = 1 - u - v;
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
          const double q = w * c[0][k] + u * c[1][k] + v * c[2][k] - p[k];
          d2 += q * q;
        }
        sampled = std::min(sampled, d2);
      }
    EXPECT_LE(exact, sampled + 1e-12) << trial;  // a point of the triangle is no nearer
    EXPECT_GE(std::sqrt(exact), std::sqrt(sampled) - 0.05) << trial;  // lattice spacing 6 * sqrt(2) / 200
  }
}

TEST(ErrorBounds, BvhNearestMatchesBruteForce) {
  const Mesh sphere = test::UvSphere(24, 12);
  TriangleSurface s{sphere.positions, sphere.triangles};
  const TriangleBvh bvh(s);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 p{coord(rng), coord(rng), coord(rng)};
    double best = INFINITY;
    for (uint32_t f = 0; f < s.faces.size(); ++f) best = std::min(best, bvh.FaceDistance2(p, f));
    const TriangleBvh::Hit hit = bvh.Nearest(p, trial % 2 ? uint32_t(trial) : UINT32_MAX);
    EXPECT_EQ(hit.distance2, best);
    EXPECT_EQ(bvh.FaceDistance2(p, hit.face), best);
  }
}

// A tetrahedron against its own base face: the apex, 5 above a point
// inside the base, is the farthest point (the distance to the base's plane
// is convex on each face, so it peaks at a corner).
TEST(ErrorBounds, TetrahedronAgainstItsBase) {
  TriangleSurface base{{{0, 0, 0}, {8, 0, 0}, {0, 8, 0}, {2, 2, 5}}, {{0, 2, 1}}};
  TriangleSurface tetra{base.positions, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}}};
  ExpectBracket(HausdorffDistanceBounds(base, tetra), 5);
  ExpectBracket(HausdorffDistanceBounds(tetra, base), 5);
}

// A flat square fan against the same fan with its centre raised by 3: the
// raised centre is 3 from the plane, and every point of the flat square is
// within 3 (straight up) of the bump.
TEST(ErrorBounds, Bump) {
  TriangleSurface flat{{{0, 0, 0}, {8, 0, 0}, {8, 8, 0}, {0, 8, 0}, {4, 4, 0}}, {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}};
  TriangleSurface bump = flat;
  bump.positions[4][2] = 3;
  ExpectBracket(HausdorffDistanceBounds(flat, bump), 3);
  // Larger: the distance from the flat square to the bump is below 3
  // everywhere; the bump's side faces are what decide.
  bump.positions[4][2] = 40;
  ExpectBracket(HausdorffDistanceBounds(flat, bump), 40);
}

// Two triangulations of one non-planar quad: the corners coincide (a
// vertex-sampled distance is 0), the faces do not. The midpoint of one
// diagonal is 1/(2 sqrt 3) of the side from the other triangulation.
TEST(ErrorBounds, FaceInteriorsCount) {
  const std::vector<Vec3> quad{{0, 0, 0}, {16, 0, 0}, {16, 16, 0}, {0, 16, 16}};
  TriangleSurface a{quad, {{0, 1, 2}, {0, 2, 3}}}, b{quad, {{0, 1, 3}, {1, 2, 3}}};
  const HausdorffBounds r = HausdorffDistanceBounds(a, b);
  const double sampled = SampledHausdorff(a, b, 64);
  EXPECT_GE(sampled, 16 / (2 * std::sqrt(3.0)) - 1e-9);
  EXPECT_GE(r.upper, sampled);
  EXPECT_LE(r.lower, r.upper);
  EXPECT_LE(r.upper, sampled * 1.05 + 1.0 / 16 + 1e-9);
}

// A UV sphere of radius 64 (grid-like units) as a surface.
TriangleSurface ScaledSphere(int slices, int stacks) {
  const Mesh m = test::UvSphere(slices, stacks);
  TriangleSurface s{m.positions, m.triangles};
  for (Vec3& p : s.positions)
    for (double& x : p) x *= 64;
  return s;
}

// Coarse and fine spheres: the bound holds over dense samples both ways,
// and stays near them.
TEST(ErrorBounds, SpheresAboveDenseSamples) {
  const TriangleSurface f = ScaledSphere(30, 16), c = ScaledSphere(8, 5);
  const HausdorffBounds r = HausdorffDistanceBounds(c, f);
  const double sampled = SampledHausdorff(c, f, 24);
  EXPECT_GT(sampled, 1);
  EXPECT_GE(r.upper, sampled);
  EXPECT_GE(r.upper, r.lower);
  EXPECT_LE(r.upper, sampled * 1.08);
  const HausdorffBounds same = HausdorffDistanceBounds(f, f);
  EXPECT_EQ(same.upper, 0);
}

TEST(ErrorBounds, EmptySurfaces) {
  TriangleSurface empty, one{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  EXPECT_EQ(HausdorffDistanceBounds(empty, empty).upper, 0);
  EXPECT_TRUE(std::isinf(HausdorffDistanceBounds(empty, one).upper));
  EXPECT_TRUE(std::isinf(HausdorffDistanceBounds(one, empty).upper));
}

TEST(ErrorBounds, QuantizeRoundsUp) {
  EXPECT_EQ(QuantizeErrorBoundUp(0), 0u);
  EXPECT_EQ(QuantizeErrorBoundUp(INFINITY), UINT32_MAX);
  EXPECT_EQ(QuantizeErrorBoundUp(NAN), UINT32_MAX);
  EXPECT_EQ(QuantizeErrorBoundUp(1e12), UINT32_MAX);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(0, 100);
  for (int i = 0; i < 1000; ++i) {
    const double x = value(rng);
    const uint32_t q = QuantizeErrorBoundUp(x);
    EXPECT_GE(q / 16.0, x);
    EXPECT_LE(q / 16.0, x + 1.0 / 16 + 1e-6);
  }
}

// Bounds over resolutions that are not monotone (a larger bump after a
// smaller one) come out non-increasing, each still above its own.
TEST(ErrorBounds, LeafBoundsAreMonotone) {
  const std::vector<GridPos> flat{{0, 0, 0}, {8, 0, 0}, {8, 8, 0}, {0, 8, 0}, {4, 4, 0}};
  const std::vector<Triangle> fan{{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  LeafErrorBounds bounds(flat, fan);
  std::vector<GridPos> bump = flat;
  bump[4][2] = 1;
  bounds.AddResolution(bump, fan);
  bump[4][2] = 3;
  bounds.AddResolution(bump, fan);
  bounds.AddFullResolution();
  const std::vector<uint32_t> q = bounds.Quantized();
  ASSERT_EQ(q.size(), 3u);
  EXPECT_GE(q[0], 48u);
  EXPECT_EQ(q[0], q[1]);
  EXPECT_LE(q[1], 48u * 105 / 100 + 2);  // within the 5% tolerance, rounded up
  EXPECT_EQ(q[2], 0u);
}

// Faces promised within the floor (shared with a finer resolution) are not
// measured: with the promise, the bound is the floor or what the other
// faces and the other direction give, still above the dense samples when
// the promise holds; a false promise (floor 0) shows they were skipped.
TEST(ErrorBounds, FacesWithinTheFloorAreSkipped) {
  const TriangleSurface f = ScaledSphere(30, 16), c = ScaledSphere(8, 5);
  const TriangleBvh f_index(f), c_index(c);
  const double coarse_to_fine = SampledDistance(c, f, 24), fine_to_coarse = SampledDistance(f, c, 8);
  ASSERT_GT(coarse_to_fine, 0);
  HausdorffOptions options;
  options.floor = HausdorffDistanceBounds(c_index, f_index, options, nullptr).upper;  // a true promise
  const HausdorffBounds kept = HausdorffDistanceBounds(c_index, f_index, options, &c_index);
  EXPECT_GE(kept.upper, coarse_to_fine);
  EXPECT_GE(kept.upper, fine_to_coarse);
  EXPECT_GE(kept.upper, options.floor);
  options.floor = 0;  // a false promise: only the fine surface's faces are measured
  const HausdorffBounds one_sided = HausdorffDistanceBounds(c_index, f_index, options, &c_index);
  EXPECT_GE(one_sided.upper, fine_to_coarse);
  EXPECT_LE(one_sided.upper, fine_to_coarse * 1.08 + 1.0 / 16);
  EXPECT_LT(one_sided.upper, HausdorffDistanceBounds(c, f).upper);
}

// The encoder's bounds against the decoded leaves, densely sampled: never
// below, non-increasing, 0 at full resolution; version 2 stores them as its
// errors, and version 1's bytes do not change when they are computed.
TEST(ErrorBounds, EncoderBoundsHoldOnDecodedLeaves) {
  const Mesh mesh = test::UvSphere(38, 21);
  EncodeOptions options;
  options.k = 2;
  options.levels = 2;
  options.qbits = 10;
  EncodeReport report, plain_report, v1_report;
  auto bytes = EncodeMesh(mesh, options, &report);  // version 2: the errors are the bounds
  ASSERT_TRUE(bytes.ok());
  // Version 1 stores estimates; asked for, the bounds are computed alike
  // and the file's bytes do not change.
  options.format_version = 1;
  auto plain = EncodeMesh(mesh, options, &plain_report);
  ASSERT_TRUE(plain.ok());
  for (const auto& layers : plain_report.hierarchy.leaf_layers)
    for (const LayerInfo& l : layers) EXPECT_EQ(l.error_bound_q, 0u);
  options.compute_error_bounds = true;
  auto v1 = EncodeMesh(mesh, options, &v1_report);
  ASSERT_TRUE(v1.ok());
  EXPECT_EQ(v1.value(), plain.value());
  for (uint32_t leaf = 0; leaf < report.hierarchy.leaf_layers.size(); ++leaf)
    for (size_t l = 0; l < report.hierarchy.leaf_layers[leaf].size(); ++l) {
      EXPECT_EQ(v1_report.hierarchy.leaf_layers[leaf][l].error_bound_q, report.hierarchy.leaf_layers[leaf][l].error_bound_q);
      EXPECT_EQ(report.hierarchy.leaf_layers[leaf][l].error_q, report.hierarchy.leaf_layers[leaf][l].error_bound_q);
    }

  auto dec = Decoder::Open(std::make_unique<MemorySource>(bytes->data(), bytes->size()));
  ASSERT_TRUE(dec.ok());
  Decoder& d = *dec.value();
  const Grid& grid = d.hierarchy().grid;
  ASSERT_EQ(report.hierarchy.leaf_layers.size(), d.leaf_count());
  auto leaf_surface = [&](uint32_t leaf, int layers) {
    std::vector<int> sel(d.leaf_count(), Decoder::kAbsent);
    sel[leaf] = layers;
    EXPECT_TRUE(d.Select(sel).ok());
    const DecodedMesh m = d.Mesh();
    TriangleSurface s;
    for (size_t v = 0; v < m.vertex_count(); ++v)
      s.positions.push_back({(m.positions[3 * v] - grid.origin[0]) / grid.step,
                             (m.positions[3 * v + 1] - grid.origin[1]) / grid.step,
                             (m.positions[3 * v + 2] - grid.origin[2]) / grid.step});
    for (size_t f = 0; f < m.face_count(); ++f) s.faces.push_back({m.indices[3 * f], m.indices[3 * f + 1], m.indices[3 * f + 2]});
    return s;
  };
  size_t checked = 0;
  for (uint32_t leaf = 0; leaf < d.leaf_count(); ++leaf) {
    const auto& layers = report.hierarchy.leaf_layers[leaf];
    ASSERT_EQ(layers.size(), d.layer_count(leaf) + 1);
    EXPECT_EQ(layers.back().error_bound_q, 0u);
    const TriangleSurface full = leaf_surface(leaf, static_cast<int>(d.layer_count(leaf)));
    for (uint32_t l = 0; l < d.layer_count(leaf); ++l) {
      EXPECT_GE(layers[l].error_bound_q, layers[l + 1].error_bound_q);
      const double sampled = SampledHausdorff(leaf_surface(leaf, static_cast<int>(l)), full, 6);
      // Decoded coordinates are binary32: a thousandth of a step of slack.
      EXPECT_GE(layers[l].error_bound_q / 16.0 + 1e-3, sampled) << "leaf " << leaf << " layer " << l;
      ++checked;
    }
  }
  EXPECT_GT(checked, 8u);
}

}  // namespace
}  // namespace vdpm
