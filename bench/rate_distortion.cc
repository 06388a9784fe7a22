// Rate-distortion: bytes received against geometric error as layers arrive.
//
// For a mesh: vdpm in full-mesh order (header, directory, hierarchy, the
// root's merged base, then layer 1 of every leaf, layer 2, ...), vdpm as a
// view-dependent stream for view (0,0,1), Draco single-rate at several
// quantization levels, and OpenMesh's progressive mesh as its vertex splits
// arrive (raw .pm, and each prefix of it compressed alone with zstd -19). Error: RMS and maximum distance from points sampled
// uniformly on the input surface to the received mesh, in units of the
// input's bounding-box diagonal. Prints CSV and writes an SVG plot.
//
// usage: rate_distortion INPUT_MESH OUT.svg [SAMPLES]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "codec/decoding/decoder.h"
#include "codec/coding/encoder.h"
#include "bitstream/packet.h"
#include "codec/view/server.h"
#include "codec/decoding/stream_decoder.h"
#include "draco/compression/decode.h"
#include "draco_peer.h"
#include "openmesh_peer.h"
#include "repaired_input.h"
#include "surface_distance.h"
#include "zstd_bytes.h"

namespace {

using vdpm::Vec3;
using vdpm::bench::TriangleGrid;
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

struct Point {
  double bytes, rms, max;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return std::fprintf(stderr, "usage: rate_distortion INPUT_MESH OUT.svg [SAMPLES]\n"), 1;
  const size_t samples = argc > 3 ? std::stoul(argv[3]) : 20000;
  auto input = ReadRepairedMesh(argv[1]);
  if (!input.ok()) return std::fprintf(stderr, "%s\n", input.status().message().c_str()), 1;
  const vdpm::Mesh& mesh = input.value();
  Vec3 lo = mesh.positions[0], hi = lo;
  for (const Vec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double diagonal = std::sqrt(Dot(Sub(hi, lo), Sub(hi, lo)));

  // Sample the input surface once.
  std::vector<double> area;
  double total = 0;
  for (const auto& t : mesh.triangles) {
    Vec3 a = Sub(mesh.positions[t[1]], mesh.positions[t[0]]), b = Sub(mesh.positions[t[2]], mesh.positions[t[0]]);
    Vec3 n = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    total += std::sqrt(Dot(n, n)) / 2;
    area.push_back(total);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> points;
  for (size_t i = 0; i < samples; ++i) {
    size_t f = std::lower_bound(area.begin(), area.end(), u(rng) * total) - area.begin();
    const auto& t = mesh.triangles[std::min(f, mesh.triangles.size() - 1)];
    double r1 = std::sqrt(u(rng)), r2 = u(rng);
    Vec3 p;
    for (int k = 0; k < 3; ++k)
      p[k] = (1 - r1) * mesh.positions[t[0]][k] + r1 * (1 - r2) * mesh.positions[t[1]][k] + r1 * r2 * mesh.positions[t[2]][k];
    points.push_back(p);
  }
  auto measure = [&](const std::vector<float>& pos, const std::vector<uint32_t>& idx, double bytes) {
    std::vector<Vec3> corners;
    for (uint32_t i : idx) corners.push_back({pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]});
    const double cell = diagonal / std::max(8.0, std::cbrt(double(idx.size() / 3)) * 2);
    TriangleGrid grid(corners, lo, cell);
    double sum = 0, mx = 0;
    for (const Vec3& p : points) {
      double d2 = grid.Nearest2(p);
      sum += d2;
      mx = std::max(mx, std::sqrt(d2));
    }
    return Point{bytes, std::sqrt(sum / points.size()) / diagonal, mx / diagonal};
  };

  std::vector<std::pair<std::string, std::vector<Point>>> series;
  // vdpm, full-mesh order.
  vdpm::EncodeReport er;
  const std::vector<uint8_t> file = vdpm::EncodeMesh(mesh, vdpm::EncodeOptions(), &er).value();
  {
    auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(file.data(), file.size())).value();
    const uint32_t leaves = d->leaf_count();
    uint32_t max_layers = 0;
    for (uint32_t l = 0; l < leaves; ++l) max_layers = std::max(max_layers, d->layer_count(l));
    std::vector<Point> s;
    for (uint32_t step = 0; step <= max_layers; ++step) {
      std::vector<int> sel(leaves);
      for (uint32_t l = 0; l < leaves; ++l) sel[l] = static_cast<int>(std::min(step, d->layer_count(l)));
      if (!d->Select(sel).ok()) return 1;
      vdpm::DecodedMesh m = d->Mesh();
      // header, directory and hierarchy are fetched at open; bytes_fetched counts them.
      s.push_back(measure(m.positions, m.indices, double(d->stats().bytes_fetched + 16 + d->index().directory_size)));
    }
    series.push_back({"vdpm, full-mesh order", s});
  }
  // vdpm, view-dependent stream for (0,0,1): packets in order.
  {
    auto server = vdpm::Server::Open(file).value();
    vdpm::View v;
    v.direction = Vec3{0, 0, 1};
    auto t = server->Transmit(v, vdpm::ViewingMode::kStatic, vdpm::DecisionSource::kVertexNormals,
                              vdpm::ReceiverState::Empty(server->hierarchy()));
    vdpm::View v2;
    v2.direction = Vec3{0, 0, -1};
    auto t2 = server->Transmit(v2, vdpm::ViewingMode::kDynamic, vdpm::DecisionSource::kVertexNormals, t->after);
    std::vector<uint8_t> stream = t->stream;
    stream.insert(stream.end(), t2->stream.begin(), t2->stream.end());
    vdpm::StreamDecoder dec;
    std::vector<Point> s;
    // Feed packet by packet; measure every few packets.
    vdpm::PacketReader reader;
    reader.Push(stream.data(), stream.size());
    vdpm::Packet p;
    std::string problem;
    std::vector<size_t> ends;
    while (reader.Next(&p, &problem) == vdpm::PacketReader::Result::kPacket) ends.push_back(reader.bytes_consumed());
    size_t fed = 0;
    const size_t every = std::max<size_t>(1, ends.size() / 24);
    for (size_t i = 0; i < ends.size(); ++i) {
      dec.Feed(stream.data() + fed, ends[i] - fed);
      fed = ends[i];
      if ((i + 1) % every && i + 1 != ends.size()) continue;
      vdpm::DecodedMesh m = dec.Mesh();
      if (m.face_count()) s.push_back(measure(m.positions, m.indices, double(fed)));
    }
    series.push_back({"vdpm, view (0,0,1) then (0,0,-1)", s});
  }
  // Draco single-rate at several quantizations.
  {
    std::vector<Point> s;
    for (int q : {6, 7, 8, 9, 10, 11, 12, 14}) {
      std::vector<char> bytes = DracoEncodeMesh(mesh, 10, q);
      draco::DecoderBuffer buf;
      buf.Init(bytes.data(), bytes.size());
      draco::Decoder decoder;
      auto dm = decoder.DecodeMeshFromBuffer(&buf);
      if (!dm.ok()) return 1;
      const draco::Mesh& m = *dm.value();
      const draco::PointAttribute* pa = m.GetNamedAttribute(draco::GeometryAttribute::POSITION);
      std::vector<float> pos(3 * m.num_points());
      for (uint32_t i = 0; i < m.num_points(); ++i) pa->ConvertValue<float, 3>(pa->mapped_index(draco::PointIndex(i)), &pos[3 * i]);
      std::vector<uint32_t> idx;
      for (uint32_t f = 0; f < m.num_faces(); ++f)
        for (int k = 0; k < 3; ++k) idx.push_back(m.face(draco::FaceIndex(f))[k].value());
      s.push_back(measure(pos, idx, double(bytes.size())));
    }
    series.push_back({"Draco -cl 10, 6..14 bits", s});
  }
  // OpenMesh's progressive mesh: its coarsest mesh, then prefixes of its
  // vertex splits at geometrically spaced counts.
  {
    const std::vector<uint8_t> pm = OpenMeshEncodePm(mesh).value();
    auto player = PmPlayer::Open(pm).value();
    std::vector<Point> raw, packed;
    std::vector<float> pos;
    std::vector<uint32_t> idx;
    const size_t n = player->split_count();
    size_t last = SIZE_MAX;
    for (int k = 0; k <= 24; ++k) {
      const size_t splits = k == 0 ? 0 : static_cast<size_t>(std::llround(std::pow(double(n), k / 24.0)));
      if (splits == last) continue;
      last = splits;
      player->RefineTo(splits);
      player->Arrays(&pos, &idx);
      const size_t prefix = player->PrefixBytes(splits);
      const size_t zsize = Zstd19(pm.data(), prefix).size();
      Point p = measure(pos, idx, double(prefix));
      raw.push_back(p);
      p.bytes = double(zsize);
      packed.push_back(p);
    }
    series.push_back({"OpenMesh .pm", raw});
    series.push_back({"OpenMesh .pm + zstd -19", packed});
  }

  std::printf("series,bytes,rms_over_diagonal,max_over_diagonal\n");
  for (const auto& [name, pts] : series)
    for (const Point& p : pts) std::printf("%s,%.0f,%.6g,%.6g\n", name.c_str(), p.bytes, p.rms, p.max);

  // SVG: log-log, bytes against RMS error. The .pm's last point is the float
  // input itself (an error of float rounding, ~1e-9): it would stretch the
  // axis to nothing, so points below kExact stay in the CSV only.
  constexpr double kExact = 1e-7;
  const double W = 720, H = 440, L = 70, R = 20, T = 30, B = 50;
  double bmin = 1e300, bmax = 0, emin = 1e300, emax = 0;
  for (const auto& [name, pts] : series)
    for (const Point& p : pts)
      if (p.rms > kExact) bmin = std::min(bmin, p.bytes), bmax = std::max(bmax, p.bytes), emin = std::min(emin, p.rms), emax = std::max(emax, p.rms);
  auto X = [&](double b) { return L + (std::log10(b) - std::log10(bmin)) / (std::log10(bmax) - std::log10(bmin)) * (W - L - R); };
  auto Y = [&](double e) { return T + (std::log10(emax) - std::log10(e)) / (std::log10(emax) - std::log10(emin)) * (H - T - B); };
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' font-family='sans-serif' font-size='12'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << L << "' y='18'>" << argv[1] << ": RMS distance (whole surface) / bbox diagonal vs bytes received, log-log</text>\n"
      << "<line x1='" << L << "' y1='" << H - B << "' x2='" << W - R << "' y2='" << H - B << "' stroke='black'/>\n"
      << "<line x1='" << L << "' y1='" << T << "' x2='" << L << "' y2='" << H - B << "' stroke='black'/>\n";
  for (double b = std::pow(10, std::floor(std::log10(bmin))); b <= bmax * 1.01; b *= 10)
    if (b >= bmin) svg << "<text x='" << X(b) - 15 << "' y='" << H - B + 18 << "'>" << b << "</text>\n";
  for (double e = std::pow(10, std::floor(std::log10(emin))); e <= emax * 1.01; e *= 10)
    if (e >= emin) svg << "<text x='5' y='" << Y(e) + 4 << "'>" << e << "</text>\n";
  const char* colours[] = {"#c0392b", "#2e86c1", "#27ae60", "#8e44ad", "#d68910"};
  const size_t kColours = sizeof(colours) / sizeof(colours[0]);
  for (size_t i = 0; i < series.size(); ++i) {
    svg << "<polyline fill='none' stroke='" << colours[i % kColours] << "' stroke-width='2' points='";
    for (const Point& p : series[i].second)
      if (p.rms > kExact) svg << X(p.bytes) << "," << Y(p.rms) << " ";
    svg << "'/>\n<text x='" << W - 300 << "' y='" << T + 20 + 16 * i << "' fill='" << colours[i % kColours] << "'>"
        << series[i].first << "</text>\n";
  }
  svg << "<text x='" << (W / 2) << "' y='" << H - 10 << "'>bytes</text>\n</svg>\n";
  std::ofstream(argv[2]) << svg.str();
  return 0;
}
