// Encode and decode speed, beside Draco coding the same mesh at the same
// quantization, OpenMesh's progressive mesh and meshoptimizer + zstd, all in
// one run. Meshes: the bundled cow, the bunny when
// VDPM_MESH_CACHE points at scripts/fetch-meshes.sh's cache, and the dragon
// when VDPM_DRAGON names its PLY (bench/README.md says where to get it);
// with attributes (normals, texture coordinates; per corner at seams), from
// the same cache: wuson (assimp's PLY_Wuson), spider (OBJ_spider) and engine
// (glTF 2CylinderEngine), beside Draco coding the same attributes.
// Quote medians (--benchmark_repetitions=5) and the ratios to Draco.
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <cstdlib>
#include <map>

#include "codec/decoding/decoder.h"
#include "codec/coding/encoder.h"
#include "codec/io/mesh_io.h"
#include "codec/view/server.h"
#include "draco/compression/decode.h"
#include "draco_peer.h"
#include "meshopt_peer.h"
#include "openmesh_peer.h"
#include "repaired_input.h"
#include "zstd_bytes.h"

namespace {

struct Fixture {
  vdpm::Mesh mesh;
  std::vector<uint8_t> vdpm_file;
  std::map<int, std::vector<char>> draco_file;  // by compression level
  MeshoptFile meshopt_file;
  std::vector<uint8_t> pm_file, pm_zstd_file;  // OpenMesh .pm, raw and zstd -19; made on first use (slow)
};

// The meshes with attributes: read as they are (vdpm's encoder repairs its
// input itself, draco_encoder reads the file as it is).
const std::map<std::string, std::string> kAttributeMeshes = {
    {"wuson", "assimp/PLY_Wuson.ply"}, {"spider", "assimp/OBJ_spider.obj"}, {"engine", "gltf/2CylinderEngine/2CylinderEngine.gltf"}};

std::string MeshPath(const std::string& name) {
  if (name == "cow") return std::string(VDPM_SOURCE_DIR) + "/data/cow.off";
  if (kAttributeMeshes.count(name)) {
    const char* cache = std::getenv("VDPM_MESH_CACHE");
    return cache ? std::string(cache) + "/" + kAttributeMeshes.at(name) : "";
  }
  if (name == "dragon") {
    const char* dragon = std::getenv("VDPM_DRAGON");
    return dragon ? dragon : "";
  }
  const char* cache = std::getenv("VDPM_MESH_CACHE");
  return cache ? std::string(cache) + "/" + name + ".obj" : "";
}

Fixture* Get(const std::string& name) {
  static std::map<std::string, Fixture> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return &it->second;
  std::string path = MeshPath(name);
  if (path.empty()) return nullptr;
  const bool attributes = kAttributeMeshes.count(name) > 0;
  auto mesh = attributes ? vdpm::ReadMeshFile(path) : ReadRepairedMesh(path);
  if (!mesh.ok()) return nullptr;
  Fixture f;
  f.mesh = mesh.value();
  vdpm::EncodeReport report;
  auto encoded = vdpm::EncodeMesh(f.mesh, vdpm::EncodeOptions(), &report);
  if (!encoded.ok()) return nullptr;
  f.vdpm_file = std::move(encoded.value());
  for (int level : {7, 10})
    f.draco_file[level] = attributes ? DracoEncodeMeshWithAttributes(f.mesh, level, 12) : DracoEncodeMesh(f.mesh, level, 12);
  if (attributes) return &cache.emplace(name, std::move(f)).first->second;
  f.meshopt_file = MeshoptEncodeMesh(f.mesh, 12);
  return &cache.emplace(name, std::move(f)).first->second;
}

Fixture* GetWithPm(const std::string& name) {
  Fixture* f = Get(name);
  if (!f || !f->pm_file.empty()) return f;
  auto pm = OpenMeshEncodePm(f->mesh);
  if (!pm.ok()) return nullptr;
  f->pm_file = pm.value();
  f->pm_zstd_file = Zstd19(f->pm_file);
  return f;
}

// `threads` encoding threads (leaves and nodes are independent; the file is
// the same for any count). Draco and OpenMesh encode on one.
void BM_Encode(benchmark::State& state, const std::string& name, unsigned threads) {
  Fixture* f = Get(name);
  if (!f) return state.SkipWithError("mesh not available");
  vdpm::EncodeOptions options;
  options.threads = threads;
  for (auto _ : state) {
    vdpm::EncodeReport report;
    auto bytes = vdpm::EncodeMesh(f->mesh, options, &report);
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["faces"] = double(f->mesh.triangles.size());
}

// Full resolution from a memory buffer to mesh arrays.
// `threads` decoding threads (leaves are independent; Draco uses one).
// `attributes` false: positions only (Decoder::set_attributes(false)).
void BM_DecodeFull(benchmark::State& state, const std::string& name, unsigned threads, bool attributes) {
  Fixture* f = Get(name);
  if (!f) return state.SkipWithError("mesh not available");
  uint64_t splits = 0;
  for (auto _ : state) {
    auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(f->vdpm_file.data(), f->vdpm_file.size()));
    d.value()->set_threads(threads);
    d.value()->set_attributes(attributes);
    std::vector<int> sel(d.value()->leaf_count());
    for (uint32_t i = 0; i < sel.size(); ++i) sel[i] = d.value()->layer_count(i);
    d.value()->Select(sel);
    vdpm::DecodedMesh m = d.value()->Mesh();
    benchmark::DoNotOptimize(m);
    splits = d.value()->stats().vsplits_applied;
  }
  state.counters["vsplits/s"] = benchmark::Counter(double(splits), benchmark::Counter::kIsIterationInvariantRate);
}

// The first static view: every leaf's base, visible leaves at R = Rmax cos
// (view (0,0,1)), as a receiver of `vdpm stream --view 0,0,1` decodes it.
void BM_DecodeFirstView(benchmark::State& state, const std::string& name, unsigned threads) {
  Fixture* f = Get(name);
  if (!f) return state.SkipWithError("mesh not available");
  auto server = vdpm::Server::Open(f->vdpm_file).value();
  vdpm::View view;
  view.direction = vdpm::Vec3{0, 0, 1};
  auto t = server->Transmit(view, vdpm::ViewingMode::kStatic, vdpm::DecisionSource::kVertexNormals,
                            vdpm::ReceiverState::Empty(server->hierarchy()));
  std::vector<int> sel;
  for (const vdpm::LeafDecision& d : t->decisions) sel.push_back(static_cast<int>(d.layers));
  for (auto _ : state) {
    auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(f->vdpm_file.data(), f->vdpm_file.size()));
    d.value()->set_threads(threads);
    d.value()->Select(sel);
    benchmark::DoNotOptimize(d.value()->Mesh());
  }
  state.counters["stream_bytes"] = double(t->stream.size());
}

void BM_DecodeBase(benchmark::State& state, const std::string& name) {
  Fixture* f = Get(name);
  if (!f) return state.SkipWithError("mesh not available");
  for (auto _ : state) {
    auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(f->vdpm_file.data(), f->vdpm_file.size()));
    d.value()->Select(std::vector<int>(d.value()->leaf_count(), 0));
    benchmark::DoNotOptimize(d.value()->Mesh());
  }
}

void BM_DracoDecode(benchmark::State& state, const std::string& name, int level) {
  Fixture* f = Get(name);
  if (!f) return state.SkipWithError("mesh not available");
  const std::vector<char>& bytes = f->draco_file[level];
  for (auto _ : state) {
    draco::DecoderBuffer buf;
    buf.Init(bytes.data(), bytes.size());
    draco::Decoder dec;
    auto m = dec.DecodeMeshFromBuffer(&buf);
    benchmark::DoNotOptimize(m);
  }
  state.counters["bytes"] = double(bytes.size());
}

void BM_DracoEncode(benchmark::State& state, const std::string& name, int level) {
  Fixture* f = Get(name);
  if (!f) return state.SkipWithError("mesh not available");
  for (auto _ : state) benchmark::DoNotOptimize(DracoEncodeMesh(f->mesh, level, 12));
}

// OpenMesh's progressive mesh: quadric decimation recording every collapse.
void BM_OpenMeshPmEncode(benchmark::State& state, const std::string& name) {
  Fixture* f = Get(name);
  if (!f) return state.SkipWithError("mesh not available");
  for (auto _ : state) benchmark::DoNotOptimize(OpenMeshEncodePm(f->mesh));
}

// OpenMesh's progressive mesh played back to full resolution, as OpenMesh's
// ProgViewer does: parse, build the coarsest mesh, every vertex split, then
// the arrays; `zstd` first decompresses the .pm it was sent.
void BM_OpenMeshPmDecode(benchmark::State& state, const std::string& name, bool zstd) {
  Fixture* f = GetWithPm(name);
  if (!f) return state.SkipWithError("mesh not available");
  std::vector<uint8_t> pm;
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  size_t splits = 0;
  for (auto _ : state) {
    if (zstd && !Unzstd(f->pm_zstd_file, &pm)) return state.SkipWithError("zstd decode failed");
    auto player = PmPlayer::Open(zstd ? pm : f->pm_file);
    if (!player.ok()) return state.SkipWithError(player.status().message().c_str());
    splits = player.value()->split_count();
    player.value()->RefineTo(splits);
    player.value()->Arrays(&positions, &indices);
    benchmark::DoNotOptimize(positions.data());
  }
  state.counters["vsplits/s"] = benchmark::Counter(double(splits), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes"] = double(zstd ? f->pm_zstd_file.size() : f->pm_file.size());
}

// meshoptimizer's codecs after zstd: the speed reference.
void BM_MeshoptDecode(benchmark::State& state, const std::string& name) {
  Fixture* f = Get(name);
  if (!f) return state.SkipWithError("mesh not available");
  std::vector<uint16_t> positions;
  std::vector<uint32_t> indices;
  for (auto _ : state) {
    if (!MeshoptDecodeMesh(f->meshopt_file, &positions, &indices)) return state.SkipWithError("meshopt decode failed");
    benchmark::DoNotOptimize(positions.data());
    benchmark::DoNotOptimize(indices.data());
  }
  state.counters["bytes"] = double(f->meshopt_file.bytes());
}

void Register() {
  // With attributes: full decode with and without them, beside Draco's
  // decode of a file with the same attributes.
  for (const auto& [name, path] : kAttributeMeshes) {
    benchmark::RegisterBenchmark(("DecodeFull/" + name).c_str(), BM_DecodeFull, name, 1u, true)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("DecodeFullPositionsOnly/" + name).c_str(), BM_DecodeFull, name, 1u, false)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("DracoDecode_cl7/" + name).c_str(), BM_DracoDecode, name, 7)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("DracoDecode_cl10/" + name).c_str(), BM_DracoDecode, name, 10)->Unit(benchmark::kMillisecond);
  }
  for (std::string name : {"cow", "bunny", "dragon"}) {
    benchmark::RegisterBenchmark(("Encode/" + name).c_str(), BM_Encode, name, 1u)->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("Encode_2threads/" + name).c_str(), BM_Encode, name, 2u)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("DecodeFull/" + name).c_str(), BM_DecodeFull, name, 1u, true)->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("DecodeFull_2threads/" + name).c_str(), BM_DecodeFull, name, 2u, true)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("DecodeBase/" + name).c_str(), BM_DecodeBase, name)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("DecodeFirstView/" + name).c_str(), BM_DecodeFirstView, name, 1u)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("DecodeFirstView_2threads/" + name).c_str(), BM_DecodeFirstView, name, 2u)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("DracoDecode_cl7/" + name).c_str(), BM_DracoDecode, name, 7)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("DracoDecode_cl10/" + name).c_str(), BM_DracoDecode, name, 10)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("MeshoptZstdDecode/" + name).c_str(), BM_MeshoptDecode, name)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("OpenMeshPmDecode/" + name).c_str(), BM_OpenMeshPmDecode, name, false)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("OpenMeshPmZstdDecode/" + name).c_str(), BM_OpenMeshPmDecode, name, true)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("DracoEncode_cl7/" + name).c_str(), BM_DracoEncode, name, 7)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("DracoEncode_cl10/" + name).c_str(), BM_DracoEncode, name, 10)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("OpenMeshPmEncode/" + name).c_str(), BM_OpenMeshPmEncode, name)->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  // glibc serves large requests by mmap and gives freed memory back to the
  // system by thresholds that move with the heap's history, i.e. with what
  // the fixtures' encodes allocated and freed; a decode whose buffers are
  // mmapped anew each iteration pays for faulting their pages in. Fixed
  // here for every codec alike: on the bunny, Draco -cl 7's decode measured
  // 5.3 or 19.3 ms per call depending on which vdpm encoder had built the
  // fixtures, and vdpm's 15.1 or 24.8 ms.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  Register();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
