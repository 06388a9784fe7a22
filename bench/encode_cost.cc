// One encode in a process of its own, for bench/encode_cost.sh: the wall time
// of the encode and the process's peak resident memory, beside the peak after
// reading the input (what every codec's run has in common).
//
// Reading and repairing a mesh file peaks far above the mesh's own arrays
// (about 300 MB for the dragon, more than any encoder here needs), which
// would hide the encoders' peaks; so `prepare` writes the repaired mesh as
// raw arrays once, and each encode reads those.
//
// usage: encode_cost prepare INPUT OUT.raw
//        encode_cost vdpm|draco-cl10|draco-cl7|openmesh-pm IN.raw [THREADS]
//        (prints "seconds peak_mib input_mib bytes")
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <string>

#include "codec/coding/encoder.h"
#include "draco_peer.h"
#include "openmesh_peer.h"
#include "repaired_input.h"

namespace {

double PeakMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // kilobytes on Linux
}

constexpr char kRawMagic[8] = {'v', 'd', 'p', 'm', 'r', 'a', 'w', '1'};

bool WriteRaw(const vdpm::Mesh& mesh, const char* path) {
  FILE* f = std::fopen(path, "wb");
  if (!f) return false;
  const uint64_t counts[2] = {mesh.positions.size(), mesh.triangles.size()};
  bool ok = std::fwrite(kRawMagic, 8, 1, f) == 1 && std::fwrite(counts, sizeof counts, 1, f) == 1 &&
            std::fwrite(mesh.positions.data(), sizeof(vdpm::Vec3), counts[0], f) == counts[0] &&
            std::fwrite(mesh.triangles.data(), sizeof(vdpm::Triangle), counts[1], f) == counts[1];
  return std::fclose(f) == 0 && ok;
}

// Only files WriteRaw wrote on this machine: the arrays in memory order.
bool ReadRaw(const char* path, vdpm::Mesh* mesh) {
  FILE* f = std::fopen(path, "rb");
  if (!f) return false;
  char magic[8];
  uint64_t counts[2];
  bool ok = std::fread(magic, 8, 1, f) == 1 && std::memcmp(magic, kRawMagic, 8) == 0 &&
            std::fread(counts, sizeof counts, 1, f) == 1 && counts[0] < (1ull << 32) && counts[1] < (1ull << 32);
  if (ok) {
    mesh->positions.resize(counts[0]);
    mesh->triangles.resize(counts[1]);
    ok = std::fread(mesh->positions.data(), sizeof(vdpm::Vec3), counts[0], f) == counts[0] &&
         std::fread(mesh->triangles.data(), sizeof(vdpm::Triangle), counts[1], f) == counts[1];
  }
  std::fclose(f);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "prepare") == 0) {
    auto mesh = ReadRepairedMesh(argv[2]);
    if (!mesh.ok()) return std::fprintf(stderr, "encode_cost: %s\n", mesh.status().message().c_str()), 1;
    if (!WriteRaw(mesh.value(), argv[3])) return std::fprintf(stderr, "encode_cost: cannot write %s\n", argv[3]), 1;
    return 0;
  }
  if (argc < 3 || argc > 4)
    return std::fprintf(stderr,
                        "usage: encode_cost prepare INPUT OUT.raw\n"
                        "       encode_cost vdpm|draco-cl10|draco-cl7|openmesh-pm IN.raw [THREADS]\n"),
           2;
  const std::string codec = argv[1];
  vdpm::Mesh mesh;
  if (!ReadRaw(argv[2], &mesh)) return std::fprintf(stderr, "encode_cost: %s is not a raw mesh from 'prepare'\n", argv[2]), 1;
  const double input_mib = PeakMiB();
  const auto start = std::chrono::steady_clock::now();
  size_t bytes = 0;
  if (codec == "vdpm") {
    vdpm::EncodeOptions options;
    options.threads = argc > 3 ? static_cast<unsigned>(std::atoi(argv[3])) : 1;
    vdpm::EncodeReport report;
    auto file = vdpm::EncodeMesh(mesh, options, &report);
    if (!file.ok()) return std::fprintf(stderr, "encode_cost: %s\n", file.status().message().c_str()), 1;
    bytes = file->size();
  } else if (codec == "draco-cl10" || codec == "draco-cl7") {
    bytes = DracoEncodeMesh(mesh, codec == "draco-cl10" ? 10 : 7, 12).size();
  } else if (codec == "openmesh-pm") {
    auto pm = OpenMeshEncodePm(mesh);
    if (!pm.ok()) return std::fprintf(stderr, "encode_cost: %s\n", pm.status().message().c_str()), 1;
    bytes = pm->size();
  } else {
    return std::fprintf(stderr, "encode_cost: unknown codec '%s'\n", codec.c_str()), 2;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (bytes == 0) return std::fprintf(stderr, "encode_cost: %s produced nothing\n", codec.c_str()), 1;
  std::printf("%.3f %.1f %.1f %zu\n", seconds, PeakMiB(), input_mib, bytes);
  return 0;
}
