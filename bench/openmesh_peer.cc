#include "openmesh_peer.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModProgMeshT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

namespace {

struct DecimationTraits : OpenMesh::DefaultTraits {
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
};
using DecimationMesh = OpenMesh::TriMesh_ArrayKernelT<DecimationTraits>;
using PlaybackMesh = OpenMesh::TriMesh_ArrayKernelT<>;

constexpr char kMagic[8] = {'P', 'r', 'o', 'g', 'M', 'e', 's', 'h'};
constexpr size_t kHeaderBytes = 8 + 3 * 4;
constexpr size_t kVertexBytes = 12, kFaceBytes = 12, kSplitBytes = 24;
constexpr uint32_t kNoVertex = 0xFFFFFFFFu;

uint32_t ReadU32(const uint8_t* p) { return p[0] | p[1] << 8 | p[2] << 16 | uint32_t(p[3]) << 24; }
float ReadF32(const uint8_t* p) {
  uint32_t u = ReadU32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

struct Split {
  PlaybackMesh::Point position;
  uint32_t v1, vl, vr;
};

}  // namespace

vdpm::StatusOr<std::vector<uint8_t>> OpenMeshEncodePm(const vdpm::Mesh& mesh) {
  DecimationMesh tm;
  std::vector<DecimationMesh::VertexHandle> vh;
  vh.reserve(mesh.positions.size());
  for (const vdpm::Vec3& p : mesh.positions) vh.push_back(tm.add_vertex(DecimationMesh::Point(p[0], p[1], p[2])));
  for (const vdpm::Triangle& t : mesh.triangles) tm.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
  OpenMesh::Decimater::DecimaterT<DecimationMesh> decimater(tm);
  OpenMesh::Decimater::ModQuadricT<DecimationMesh>::Handle quadric;
  OpenMesh::Decimater::ModProgMeshT<DecimationMesh>::Handle progressive;
  decimater.add(quadric);
  decimater.add(progressive);
  decimater.initialize();
  decimater.decimate_to(1);
  // ModProgMeshT writes only to a named file.
  const char* dir = std::getenv("TMPDIR");
  std::string path = std::string(dir && *dir ? dir : "/tmp") + "/vdpm_pm_XXXXXX";
  int fd = mkstemp(&path[0]);
  if (fd < 0) return vdpm::Status::Error("cannot create a scratch file for OpenMesh's .pm writer");
  close(fd);
  const bool written = decimater.module(progressive).write(path);
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> pm((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  if (!written || pm.empty()) return vdpm::Status::Error("OpenMesh could not write its .pm file");
  return pm;
}

struct PmPlayer::Impl {
  PlaybackMesh mesh;
  std::vector<Split> splits;
  size_t applied = 0;
  size_t base_bytes = 0;
};

PmPlayer::PmPlayer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PmPlayer::~PmPlayer() = default;

vdpm::StatusOr<std::unique_ptr<PmPlayer>> PmPlayer::Open(const std::vector<uint8_t>& pm) {
  const uint8_t* p = pm.data();
  if (pm.size() < kHeaderBytes || std::memcmp(p, kMagic, 8) != 0) return vdpm::Status::Error(".pm: no ProgMesh header");
  const uint64_t base_vertices = ReadU32(p + 8), base_faces = ReadU32(p + 12), split_count = ReadU32(p + 16);
  const uint64_t expected =
      kHeaderBytes + kVertexBytes * base_vertices + kFaceBytes * base_faces + kSplitBytes * split_count;
  if (pm.size() != expected)
    return vdpm::Status::Error(".pm: " + std::to_string(pm.size()) + " bytes where the counts call for " +
                               std::to_string(expected));
  auto impl = std::make_unique<Impl>();
  PlaybackMesh& m = impl->mesh;
  m.reserve(base_vertices + split_count, 3 * (base_vertices + split_count), base_faces + 2 * split_count);
  p += kHeaderBytes;
  for (uint64_t i = 0; i < base_vertices; ++i, p += kVertexBytes)
    m.add_vertex(PlaybackMesh::Point(ReadF32(p), ReadF32(p + 4), ReadF32(p + 8)));
  for (uint64_t i = 0; i < base_faces; ++i, p += kFaceBytes) {
    uint32_t a = ReadU32(p), b = ReadU32(p + 4), c = ReadU32(p + 8);
    if (a >= base_vertices || b >= base_vertices || c >= base_vertices)
      return vdpm::Status::Error(".pm: base face " + std::to_string(i) + " names a vertex past the base");
    m.add_face(PlaybackMesh::VertexHandle(a), PlaybackMesh::VertexHandle(b), PlaybackMesh::VertexHandle(c));
  }
  impl->base_bytes = kHeaderBytes + kVertexBytes * base_vertices + kFaceBytes * base_faces;
  impl->splits.resize(split_count);
  for (uint64_t i = 0; i < split_count; ++i, p += kSplitBytes) {
    Split& s = impl->splits[i];
    s.position = PlaybackMesh::Point(ReadF32(p), ReadF32(p + 4), ReadF32(p + 8));
    s.v1 = ReadU32(p + 12), s.vl = ReadU32(p + 16), s.vr = ReadU32(p + 20);
    const uint64_t present = base_vertices + i;
    if (s.v1 >= present || (s.vl != kNoVertex && s.vl >= present) || (s.vr != kNoVertex && s.vr >= present))
      return vdpm::Status::Error(".pm: vertex split " + std::to_string(i) + " names a vertex not yet present");
  }
  return std::unique_ptr<PmPlayer>(new PmPlayer(std::move(impl)));
}

size_t PmPlayer::split_count() const { return impl_->splits.size(); }
size_t PmPlayer::splits_applied() const { return impl_->applied; }
size_t PmPlayer::PrefixBytes(size_t splits) const {
  return impl_->base_bytes + kSplitBytes * std::min(splits, impl_->splits.size());
}

void PmPlayer::RefineTo(size_t splits) {
  auto handle = [](uint32_t v) { return v == kNoVertex ? PlaybackMesh::VertexHandle() : PlaybackMesh::VertexHandle(v); };
  for (; impl_->applied < std::min(splits, impl_->splits.size()); ++impl_->applied) {
    const Split& s = impl_->splits[impl_->applied];
    impl_->mesh.vertex_split(s.position, handle(s.v1), handle(s.vl), handle(s.vr));
  }
}

void PmPlayer::Arrays(std::vector<float>* positions, std::vector<uint32_t>* indices) const {
  const PlaybackMesh& m = impl_->mesh;
  positions->resize(3 * m.n_vertices());
  for (size_t v = 0; v < m.n_vertices(); ++v) {
    const auto& q = m.point(PlaybackMesh::VertexHandle(static_cast<int>(v)));
    (*positions)[3 * v] = q[0], (*positions)[3 * v + 1] = q[1], (*positions)[3 * v + 2] = q[2];
  }
  indices->clear();
  indices->reserve(3 * m.n_faces());
  for (PlaybackMesh::FaceHandle f : m.faces())
    for (PlaybackMesh::VertexHandle v : m.fv_range(f)) indices->push_back(static_cast<uint32_t>(v.idx()));
}
