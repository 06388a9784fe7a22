// How far the surface a receiver decodes lies from the full-resolution mesh
// where the viewer looks: points sampled uniformly on the full-resolution
// faces that face the view (normal toward it; occlusion ignored), distance to
// the nearest received triangle. Two regions: front faces of the leaves the
// decision calls visible (the thesis's "visible parts"), and all front faces.
// Prints "rms_visible max_visible rms_front max_front half_step" in model
// units, for the static transmission for VIEW, or with FROM, after the
// static transmission for FROM and the dynamic one for VIEW. Distances are
// to the mesh on the grid, so quantization itself counts zero.
// With VDPM_VISIBLE_FULL=1 in the environment, visible leaves are sent at
// full resolution (vdpm's --visible-full).
// usage: view_quality IN.vdpm VX,VY,VZ [FX,FY,FZ]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "codec/io/mesh_io.h"
#include "codec/io/mesh_repair.h"
#include "codec/view/server.h"
#include "surface_distance.h"

namespace {

using vdpm::Vec3;
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

bool ParseVec(const char* s, Vec3* v) { return std::sscanf(s, "%lf,%lf,%lf", &(*v)[0], &(*v)[1], &(*v)[2]) == 3; }

}  // namespace

int main(int argc, char** argv) {
  Vec3 view, from;
  if (argc < 3 || !ParseVec(argv[2], &view) || (argc > 3 && !ParseVec(argv[3], &from)))
    return std::fprintf(stderr, "usage: view_quality IN.vdpm VX,VY,VZ [FX,FY,FZ]\n"), 1;
  const bool dynamic = argc > 3;
  auto file = vdpm::ReadFileBytes(argv[1]);
  if (!file.ok()) return std::fprintf(stderr, "%s\n", file.status().message().c_str()), 1;
  auto server = vdpm::Server::Open(std::move(file.value()));
  if (!server.ok()) return std::fprintf(stderr, "%s\n", server.status().message().c_str()), 1;
  vdpm::Server& s = *server.value();
  vdpm::ReceiverState state = vdpm::ReceiverState::Empty(s.hierarchy());
  vdpm::View v;
  v.visible_full = std::getenv("VDPM_VISIBLE_FULL") != nullptr;
  if (dynamic) {
    v.direction = from;
    state = s.Transmit(v, vdpm::ViewingMode::kStatic, vdpm::DecisionSource::kVertexNormals, state).value().after;
  }
  v.direction = view;
  auto last = s.Transmit(v, dynamic ? vdpm::ViewingMode::kDynamic : vdpm::ViewingMode::kStatic,
                         vdpm::DecisionSource::kVertexNormals, state)
                  .value();
  state = last.after;
  // Decode what the receiver holds.
  std::vector<int> sel(s.hierarchy().tree.leaf_count(), vdpm::Decoder::kAbsent);
  for (uint32_t leaf = 0; leaf < sel.size(); ++leaf)
    if (state.has_base[leaf]) sel[leaf] = static_cast<int>(state.layers[leaf]);
  auto bytes = vdpm::ReadFileBytes(argv[1]).value();
  auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(bytes.data(), bytes.size())).value();
  if (!d->Select(sel).ok()) return std::fprintf(stderr, "decode failed\n"), 1;
  vdpm::DecodedMesh m = d->Mesh();
  std::vector<Vec3> tri;
  for (uint32_t i : m.indices) tri.push_back({m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]});
  const vdpm::bench::TriangleGrid grid = vdpm::bench::TriangleGrid::Fitted(tri);

  // The full-resolution mesh on the grid.
  auto full_decoder = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(bytes.data(), bytes.size())).value();
  std::vector<int> all(sel.size());
  for (uint32_t leaf = 0; leaf < all.size(); ++leaf) all[leaf] = full_decoder->layer_count(leaf);
  if (!full_decoder->Select(all).ok()) return std::fprintf(stderr, "decode failed\n"), 1;
  vdpm::DecodedMesh full = full_decoder->Mesh();
  auto corner = [&](size_t f, int k) {
    uint32_t i = full.indices[3 * f + k];
    return Vec3{full.positions[3 * i], full.positions[3 * i + 1], full.positions[3 * i + 2]};
  };

  const double len = std::sqrt(Dot(view, view));
  const Vec3 dir = {view[0] / len, view[1] / len, view[2] / len};
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0, 1);
  double area_total = 0;
  std::vector<std::pair<size_t, double>> front;
  for (size_t f = 0; f < full.face_count(); ++f) {
    Vec3 n = Cross(Sub(corner(f, 1), corner(f, 0)), Sub(corner(f, 2), corner(f, 0)));
    double area = std::sqrt(Dot(n, n)) / 2;
    if (Dot(n, dir) > 0 && area > 0) front.push_back({f, area}), area_total += area;
  }
  double sum2[2] = {0, 0}, max_d[2] = {0, 0};
  size_t count[2] = {0, 0};
  const size_t target = 20000;
  for (const auto& [f, area] : front) {
    const bool in_visible_leaf = last.decisions[full.face_leaf[f]].visible;
    size_t k = std::max<size_t>(1, static_cast<size_t>(std::lround(target * area / area_total)));
    for (size_t i = 0; i < k; ++i) {
      double r1 = std::sqrt(u(rng)), r2 = u(rng);
      Vec3 p, a = corner(f, 0), b = corner(f, 1), c = corner(f, 2);
      for (int j = 0; j < 3; ++j) p[j] = (1 - r1) * a[j] + r1 * (1 - r2) * b[j] + r1 * r2 * c[j];
      const double best = grid.Nearest2(p);
      for (int region = 0; region < 2; ++region) {
        if (region == 0 && !in_visible_leaf) continue;
        sum2[region] += best;
        max_d[region] = std::max(max_d[region], std::sqrt(best));
        ++count[region];
      }
    }
  }
  // Four significant digits, and rounding noise far below the grid step as
  // 0: the README quotes this output and a test compares it (bench/readme_figures.sh).
  const double step = s.hierarchy().grid.step;
  auto shown = [&](double d) { return d < 1e-6 * step ? 0.0 : d; };
  std::printf("%.4g %.4g %.4g %.4g %.4g\n", shown(std::sqrt(sum2[0] / std::max<size_t>(1, count[0]))), shown(max_d[0]),
              shown(std::sqrt(sum2[1] / std::max<size_t>(1, count[1]))), shown(max_d[1]), step / 2);
  return 0;
}
