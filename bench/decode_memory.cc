// Peak heap of a full-resolution decode, beside Draco's decoder on its -cl 7
// file of the same mesh, in the same run. Counts every operator new of the
// process (Draco's included) from just before the decoder starts until the
// output arrays exist; the input bytes are allocated before counting starts.
//
//   decode_memory MESH [QBITS]    (MESH: .obj .off .ply .stl)
//
// Prints, per decoder: input bytes, output array bytes (xyz float32 per
// vertex, three uint32 per face, plus vdpm's leaf per face), peak heap, and
// peak / (arrays + input), the figure issue 5's 3x target is about.
#include <malloc.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>

#include "codec/decoding/decoder.h"
#include "codec/coding/encoder.h"
#include "draco/compression/decode.h"
#include "draco_peer.h"
#include "repaired_input.h"

namespace {
std::atomic<size_t> g_live{0}, g_peak{0};

void Count(void* p) {
  if (!p) return;
  const size_t now = g_live += malloc_usable_size(p);
  size_t peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
}

// Heap in use above what was live when measuring started.
struct Peak {
  size_t start = 0;
  void Begin() { start = g_live, g_peak = start; }
  size_t End() const { return g_peak - start; }
};

void Report(const char* who, size_t input, size_t arrays, size_t peak) {
  std::printf("%-8s input %9zu  arrays %10zu  peak heap %10zu  peak/(arrays+input) %.2f\n", who, input, arrays, peak,
              double(peak) / double(arrays + input));
}
}  // namespace

void* operator new(size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  Count(p);
  return p;
}
void operator delete(void* p) noexcept {
  if (p) g_live -= malloc_usable_size(p);
  std::free(p);
}
void operator delete(void* p, size_t) noexcept { operator delete(p); }

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: decode_memory MESH [QBITS]\n");
    return 1;
  }
  const int qbits = argc > 2 ? std::atoi(argv[2]) : 12;
  auto mesh = ReadRepairedMesh(argv[1]);
  if (!mesh.ok()) {
    std::fprintf(stderr, "decode_memory: %s\n", mesh.status().message().c_str());
    return 1;
  }
  vdpm::EncodeOptions options;
  options.qbits = qbits;
  vdpm::EncodeReport report;
  const std::vector<uint8_t> file = vdpm::EncodeMesh(mesh.value(), options, &report).value();
  const std::vector<char> draco = DracoEncodeMesh(mesh.value(), 7, qbits);

  Peak peak;
  {
    peak.Begin();
    auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(file.data(), file.size())).value();
    std::vector<int> all(d->leaf_count());
    for (uint32_t i = 0; i < d->leaf_count(); ++i) all[i] = static_cast<int>(d->layer_count(i));
    d->set_threads(1);
    if (!d->Select(all).ok()) return 1;
    const vdpm::DecodedMesh out = d->Mesh();
    const size_t arrays = (out.positions.size() + out.indices.size() + out.face_leaf.size()) * 4;
    Report("vdpm", file.size(), arrays, peak.End());
  }
  {
    peak.Begin();
    draco::DecoderBuffer buffer;
    buffer.Init(draco.data(), draco.size());
    draco::Decoder decoder;
    auto m = decoder.DecodeMeshFromBuffer(&buffer).value();
    const size_t arrays = size_t(m->num_points()) * 12 + size_t(m->num_faces()) * 12;
    Report("draco", draco.size(), arrays, peak.End());
  }
  return 0;
}
