#include "codec/testing/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "bitstream/container.h"
#include "codec/coding/encoder.h"
#include "codec/io/mesh_io.h"
#include "codec/io/shapes.h"

namespace vdpm::test {

Mesh UvSphere(int slices, int stacks) { return shapes::UvSphere(slices, stacks); }

Mesh Cow() {
  auto mesh = ReadMeshFile(std::string(VDPM_SOURCE_DIR) + "/data/cow.off");
  EXPECT_TRUE(mesh.ok()) << mesh.status().message();
  return mesh.ok() ? mesh.value() : Mesh();
}

Mesh TwoSpheres() { return shapes::Join(shapes::UvSphere(12, 8), shapes::UvSphere(10, 7), 3); }

Mesh Grid(int n) { return shapes::WavyGrid(n); }

std::vector<PositionTriangle> CanonicalTriangles(const std::vector<float>& positions,
                                                 const std::vector<uint32_t>& indices) {
  std::vector<PositionTriangle> out;
  for (size_t f = 0; f + 2 < indices.size(); f += 3) {
    PositionTriangle t;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) t[k][c] = positions[3 * indices[f + k] + c];
    // the lexicographically smallest rotation (orientation kept)
    PositionTriangle best = t;
    for (int m = 1; m < 3; ++m) best = std::min(best, PositionTriangle{t[m], t[(m + 1) % 3], t[(m + 2) % 3]});
    out.push_back(best);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<PositionTriangle> CanonicalTriangles(const DecodedMesh& mesh) {
  return CanonicalTriangles(mesh.positions, mesh.indices);
}

EdgeUse CountEdgeUse(const DecodedMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> use;
  for (size_t f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = mesh.indices[3 * f + k], b = mesh.indices[3 * f + (k + 1) % 3];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  EdgeUse e;
  for (const auto& [edge, n] : use) (n == 1 ? e.one : n == 2 ? e.two : e.more)++;
  return e;
}

Encoded EncodeReported(const Mesh& mesh, uint32_t k, uint32_t levels, int qbits) {
  EncodeOptions options;
  options.k = k;
  options.levels = levels;
  options.qbits = qbits;
  Encoded e;
  auto bytes = EncodeMesh(mesh, options, &e.report);
  EXPECT_TRUE(bytes.ok()) << bytes.status().message();
  if (bytes.ok()) e.file = std::move(bytes.value());
  return e;
}

std::vector<uint8_t> EncodeOrDie(const Mesh& mesh, uint32_t k, uint32_t levels, int qbits) {
  return EncodeReported(mesh, k, levels, qbits).file;
}

std::vector<uint8_t> Recrafted(const std::vector<uint8_t>& file, const std::function<void(Hierarchy&)>& edit,
                               size_t chunk_index, const std::function<void(std::vector<uint8_t>&)>& edit_chunk) {
  auto index = ParseContainerIndex(file.data(), file.size(), file.size());
  EXPECT_TRUE(index.ok()) << index.status().message();
  if (!index.ok()) return {};
  const ChunkEntry& first = index->chunks[0];
  auto h = ReadHierarchy(file.data() + first.offset, first.length, index->version);
  EXPECT_TRUE(h.ok()) << h.status().message();
  if (!h.ok() || !NameChunks(ImpliedChunks(h.value()), &index.value()).ok()) return {};
  edit(h.value());
  ContainerWriter w(h->format_version);
  w.AddChunk(ChunkKind::kHierarchy, 0, 0, WriteHierarchy(h.value()));
  for (size_t i = 1; i < index->chunks.size(); ++i) {
    const ChunkEntry& e = index->chunks[i];
    std::vector<uint8_t> payload(file.begin() + static_cast<std::ptrdiff_t>(e.offset),
                                 file.begin() + static_cast<std::ptrdiff_t>(e.offset + e.length));
    if (i == chunk_index && edit_chunk) edit_chunk(payload);
    w.AddChunk(e.kind, e.node, e.layer, std::move(payload));
  }
  auto out = w.Finish();
  EXPECT_TRUE(out.ok()) << out.status().message();
  return out.ok() ? out.value() : std::vector<uint8_t>();
}

}  // namespace vdpm::test
