// Measures the hierarchy's geometric errors against the surfaces they stand
// for (spec section 8): for every leaf and every layer count below full,
// samples points uniformly on the leaf's surface at that layer count and at
// full resolution (plus their vertices) and measures the distance from each
// sample to the other surface (both directions: the sampled Hausdorff
// distance). A stored error below a measured distance is an undershoot
// (version 1's errors are estimates, so undershoots are expected; a bound
// never has one); bound / measured says how loose the errors are.
//
// NAME=FILE.vdpm checks the file's stored errors (error_q). Prints:
//   NAME layers_checked undershoots max_measured_over_stored median_stored_over_measured
// NAME=MESH (.obj .off .ply .stl) encodes the mesh as format 1 (defaults,
// one thread) twice, without and with EncodeOptions::compute_error_bounds,
// checks that the bytes are the same, and checks both the estimates
// (error_q) and the bounds (error_bound_q, which format 1 does not store
// and format 2 stores as its errors) against the decoded leaves. Prints:
//   NAME layers_checked estimate_undershoots bound_undershoots
//        bound_over_measured_median bound_over_measured_max
//        estimate_over_measured_median encode_s encode_with_bounds_s
// (ratios over the layers whose measured distance is above 0).
// --strict exits 1 on an undershoot (of the stored errors for a .vdpm, of
// the bounds for a mesh).
// usage: error_bounds [--strict] NAME=FILE.vdpm|NAME=MESH ...
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "codec/decoding/decoder.h"
#include "codec/coding/encoder.h"
#include "codec/io/file_io.h"
#include "codec/io/mesh_io.h"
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

struct Measured {
  double measured;  // sampled two-sided distance
  uint32_t leaf, layer;
};

// The sampled distance of every leaf at every layer count below full.
std::vector<Measured> MeasureLayers(vdpm::Decoder& dec, const std::string& path, bool* ok) {
  std::mt19937 rng(20261218);
  std::vector<Measured> out;
  *ok = true;
  for (uint32_t leaf = 0; leaf < dec.leaf_count(); ++leaf) {
    const uint32_t layers = dec.layer_count(leaf);
    std::vector<int> sel(dec.leaf_count(), vdpm::Decoder::kAbsent);
    sel[leaf] = static_cast<int>(layers);
    if (!dec.Select(sel).ok()) return std::fprintf(stderr, "error_bounds: %s: decode failed\n", path.c_str()), *ok = false, out;
    const std::vector<Vec3> full = LeafCorners(dec.Mesh());
    if (full.empty()) continue;
    for (uint32_t l = 0; l < layers; ++l) {
      sel[leaf] = static_cast<int>(l);
      if (!dec.Select(sel).ok()) return std::fprintf(stderr, "error_bounds: %s: decode failed\n", path.c_str()), *ok = false, out;
      const std::vector<Vec3> coarse = LeafCorners(dec.Mesh());
      out.push_back({std::max(Farthest(full, coarse, 20000, &rng), Farthest(coarse, full, 20000, &rng)), leaf, l});
    }
  }
  return out;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

bool IsVdpm(const std::string& path) { return path.size() > 5 && path.compare(path.size() - 5, 5, ".vdpm") == 0; }

}  // namespace

int main(int argc, char** argv) {
  const bool strict = argc > 1 && std::string(argv[1]) == "--strict";
  if (argc < 2 + strict) return std::fprintf(stderr, "usage: error_bounds [--strict] NAME=FILE.vdpm|NAME=MESH ...\n"), 1;
  int status = 0;
  for (int i = 1 + strict; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    const std::string name = arg.substr(0, eq), path = eq == std::string::npos ? arg : arg.substr(eq + 1);
    std::vector<uint8_t> bytes;
    std::vector<std::vector<vdpm::LayerInfo>> bound_layers;  // from the encoder, for a mesh
    double encode_s = 0, encode_bounds_s = 0;
    if (IsVdpm(path)) {
      auto read = vdpm::ReadFileBytes(path);
      if (!read.ok()) return std::fprintf(stderr, "error_bounds: %s\n", read.status().message().c_str()), 1;
      bytes = std::move(read.value());
    } else {
      auto mesh = vdpm::ReadMeshFile(path);
      if (!mesh.ok()) return std::fprintf(stderr, "error_bounds: %s: %s\n", path.c_str(), mesh.status().message().c_str()), 1;
      vdpm::EncodeOptions options;
      options.threads = 1;
      // Version 1, whose errors are estimates: the bounds beside them,
      // computed but not stored (version 2 stores the bounds as its errors).
      options.format_version = 1;
      vdpm::EncodeReport report;
      for (bool with_bounds : {false, true}) {
        options.compute_error_bounds = with_bounds;
        const auto start = std::chrono::steady_clock::now();
        auto encoded = vdpm::EncodeMesh(mesh.value(), options, &report);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!encoded.ok())
          return std::fprintf(stderr, "error_bounds: %s: %s\n", path.c_str(), encoded.status().message().c_str()), 1;
        (with_bounds ? encode_bounds_s : encode_s) = s;
        if (with_bounds && encoded.value() != bytes)
          return std::fprintf(stderr, "error_bounds: %s: the bounds changed the file's bytes\n", path.c_str()), 1;
        bytes = std::move(encoded.value());
      }
      bound_layers = report.hierarchy.leaf_layers;
    }
    auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(bytes.data(), bytes.size()));
    if (!d.ok()) return std::fprintf(stderr, "error_bounds: %s: %s\n", path.c_str(), d.status().message().c_str()), 1;
    vdpm::Decoder& dec = *d.value();
    const vdpm::Hierarchy& h = dec.hierarchy();
    // Decoded coordinates are binary32: allow their rounding.
    const double slack = 1e-6 * h.grid.step * double(1u << h.grid.bits);
    bool ok = true;
    const std::vector<Measured> measured = MeasureLayers(dec, path, &ok);
    if (!ok) return 1;
    size_t estimate_under = 0, bound_under = 0;
    double worst_ratio = 0;
    std::vector<double> estimate_looseness, bound_looseness;
    for (const Measured& m : measured) {
      const double estimate = vdpm::GeometricError(h.grid, h.leaf_layers[m.leaf][m.layer]);
      if (m.measured > estimate + slack) {
        ++estimate_under;
        if (strict && bound_layers.empty())
          std::fprintf(stderr, "%s: leaf %u at %u layers: measured %.6g above the stored error %.6g\n", name.c_str(), m.leaf,
                       m.layer, m.measured, estimate);
      }
      if (estimate > 0) worst_ratio = std::max(worst_ratio, m.measured / estimate);
      if (m.measured > 0) estimate_looseness.push_back(estimate / m.measured);
      if (bound_layers.empty()) continue;
      const double bound = vdpm::ErrorBound(h.grid, bound_layers[m.leaf][m.layer]);
      if (m.measured > bound + slack) {
        ++bound_under;
        std::fprintf(stderr, "%s: leaf %u at %u layers: measured %.6g above the bound %.6g\n", name.c_str(), m.leaf, m.layer,
                     m.measured, bound);
      }
      if (m.measured > 0) bound_looseness.push_back(bound / m.measured);
    }
    if (bound_layers.empty()) {
      std::printf("%s %zu %zu %.3f %.3f\n", name.c_str(), measured.size(), estimate_under, worst_ratio,
                  Median(estimate_looseness));
      if (estimate_under && strict) status = 1;
    } else {
      std::printf("%s %zu %zu %zu %.3f %.3f %.3f %.2f %.2f\n", name.c_str(), measured.size(), estimate_under, bound_under,
                  Median(bound_looseness),
                  bound_looseness.empty() ? 0.0 : *std::max_element(bound_looseness.begin(), bound_looseness.end()),
                  Median(estimate_looseness), encode_s, encode_bounds_s);
      if (bound_under && strict) status = 1;
    }
  }
  return status;
}
