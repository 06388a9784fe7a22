// Measures the hierarchy's geometric errors against the surfaces they stand
// for (spec section 8): for every leaf and every layer count below full,
// samples points uniformly on the leaf's surface at that layer count and at
// full resolution (plus their vertices) and measures the distance from each
// sample to the other surface (both directions: the sampled Hausdorff
// distance). A stored error below a measured distance is an undershoot
// (version 1's errors are estimates, so undershoots are expected; a bound
// never has one); bound / measured says how loose the errors are. Prints one
// line per file:
//   NAME layers_checked undershoots max_measured_over_stored median_stored_over_measured
// and, with --strict, exits 1 on an undershoot.
// usage: error_bounds [--strict] NAME=FILE.vdpm ...
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "codec/decoder.h"
#include "codec/mesh_io.h"
#include "surface_distance.h"

namespace {

using vdpm::Vec3;

// A leaf's triangles as corner triples.
std::vector<Vec3> LeafCorners(const vdpm::DecodedMesh& m) {
  std::vector<Vec3> out;
  for (uint32_t i : m.indices) out.push_back({m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]});
  return out;
}

// Largest distance from samples of `from` (its corners, and about `samples`
// points spread by area) to the surface `to`.
double Farthest(const std::vector<Vec3>& from, const std::vector<Vec3>& to, size_t samples, std::mt19937* rng) {
  if (from.empty() || to.empty()) return 0;
  const vdpm::bench::TriangleGrid grid = vdpm::bench::TriangleGrid::Fitted(to);
  std::vector<double> area(from.size() / 3);
  double total = 0;
  for (size_t t = 0; t < area.size(); ++t) {
    const Vec3 &a = from[3 * t], &b = from[3 * t + 1], &c = from[3 * t + 2];
    const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    total += area[t] = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / 2;
  }
  std::uniform_real_distribution<double> unit(0, 1);
  double worst2 = 0;
  for (const Vec3& p : from) worst2 = std::max(worst2, grid.Nearest2(p));
  for (size_t t = 0; t < area.size() && total > 0; ++t) {
    const size_t k = static_cast<size_t>(std::ceil(samples * area[t] / total));
    for (size_t i = 0; i < k; ++i) {
      const double r1 = std::sqrt(unit(*rng)), r2 = unit(*rng);
      Vec3 p;
      for (int j = 0; j < 3; ++j)
        p[j] = (1 - r1) * from[3 * t][j] + r1 * (1 - r2) * from[3 * t + 1][j] + r1 * r2 * from[3 * t + 2][j];
      worst2 = std::max(worst2, grid.Nearest2(p));
    }
  }
  return std::sqrt(worst2);
}

}  // namespace

int main(int argc, char** argv) {
  const bool strict = argc > 1 && std::string(argv[1]) == "--strict";
  if (argc < 2 + strict) return std::fprintf(stderr, "usage: error_bounds [--strict] NAME=FILE.vdpm ...\n"), 1;
  int status = 0;
  for (int i = 1 + strict; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    const std::string name = arg.substr(0, eq), path = eq == std::string::npos ? arg : arg.substr(eq + 1);
    auto bytes = vdpm::ReadFileBytes(path);
    if (!bytes.ok()) return std::fprintf(stderr, "error_bounds: %s\n", bytes.status().message().c_str()), 1;
    auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(bytes->data(), bytes->size()));
    if (!d.ok()) return std::fprintf(stderr, "error_bounds: %s: %s\n", path.c_str(), d.status().message().c_str()), 1;
    vdpm::Decoder& dec = *d.value();
    const vdpm::Hierarchy& h = dec.hierarchy();
    // Decoded coordinates are binary32: allow their rounding.
    const double slack = 1e-6 * h.grid.step * double(1u << h.grid.bits);
    std::mt19937 rng(20261218);
    size_t checked = 0, violations = 0;
    double worst_ratio = 0;
    std::vector<double> looseness;
    for (uint32_t leaf = 0; leaf < dec.leaf_count(); ++leaf) {
      const uint32_t layers = dec.layer_count(leaf);
      std::vector<int> sel(dec.leaf_count(), vdpm::Decoder::kAbsent);
      sel[leaf] = static_cast<int>(layers);
      if (!dec.Select(sel).ok()) return std::fprintf(stderr, "error_bounds: %s: decode failed\n", path.c_str()), 1;
      const std::vector<Vec3> full = LeafCorners(dec.Mesh());
      if (full.empty()) continue;
      for (uint32_t l = 0; l < layers; ++l) {
        sel[leaf] = static_cast<int>(l);
        if (!dec.Select(sel).ok()) return std::fprintf(stderr, "error_bounds: %s: decode failed\n", path.c_str()), 1;
        const std::vector<Vec3> coarse = LeafCorners(dec.Mesh());
        const double measured = std::max(Farthest(full, coarse, 20000, &rng), Farthest(coarse, full, 20000, &rng));
        const double bound = vdpm::GeometricError(h.grid, h.leaf_layers[leaf][l]);
        ++checked;
        if (measured > bound + slack) {
          ++violations;
          if (strict)
            std::fprintf(stderr, "%s: leaf %u at %u layers: measured %.6g above the stored error %.6g\n", name.c_str(), leaf,
                         l, measured, bound);
        }
        if (bound > 0) worst_ratio = std::max(worst_ratio, measured / bound);
        if (measured > 0) looseness.push_back(bound / measured);
      }
    }
    std::sort(looseness.begin(), looseness.end());
    std::printf("%s %zu %zu %.3f %.3f\n", name.c_str(), checked, violations, worst_ratio,
                looseness.empty() ? 0.0 : looseness[looseness.size() / 2]);
    if (violations && strict) status = 1;
  }
  return status;
}
