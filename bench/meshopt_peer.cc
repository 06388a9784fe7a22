#include "meshopt_peer.h"

#include <meshoptimizer.h>

#include <cstdio>
#include <cstdlib>

#include "codec/coding/grid.h"
#include "zstd_bytes.h"

namespace {
constexpr size_t kVertexSize = 4 * sizeof(uint16_t);

}  // namespace

MeshoptFile MeshoptEncodeMesh(const vdpm::Mesh& mesh, int qbits) {
  const vdpm::Grid grid = vdpm::Grid::Fit(mesh.positions, qbits);
  std::vector<uint16_t> vertices;
  for (const vdpm::Vec3& p : mesh.positions) {
    const vdpm::GridPos q = grid.Quantize(p);
    vertices.insert(vertices.end(), {uint16_t(q[0]), uint16_t(q[1]), uint16_t(q[2]), 0});
  }
  std::vector<uint32_t> indices;
  for (const vdpm::Triangle& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  MeshoptFile f;
  f.vertex_count = static_cast<uint32_t>(mesh.positions.size());
  f.index_count = static_cast<uint32_t>(indices.size());
  meshopt_optimizeVertexCache(indices.data(), indices.data(), indices.size(), f.vertex_count);
  std::vector<uint16_t> fetched(vertices.size());
  f.vertex_count = static_cast<uint32_t>(
      meshopt_optimizeVertexFetch(fetched.data(), indices.data(), indices.size(), vertices.data(), f.vertex_count, kVertexSize));
  fetched.resize(4 * size_t(f.vertex_count));
  std::vector<uint8_t> vb(meshopt_encodeVertexBufferBound(f.vertex_count, kVertexSize));
  vb.resize(meshopt_encodeVertexBuffer(vb.data(), vb.size(), fetched.data(), f.vertex_count, kVertexSize));
  meshopt_encodeIndexVersion(1);
  std::vector<uint8_t> ib(meshopt_encodeIndexBufferBound(indices.size(), f.vertex_count));
  ib.resize(meshopt_encodeIndexBuffer(ib.data(), ib.size(), indices.data(), indices.size()));
  f.vertices = Zstd19(vb);
  f.indices = Zstd19(ib);
  // What the benchmarks time must be a decode that gives the mesh back (the
  // index codec keeps triangle order but may rotate a triangle's corners).
  std::vector<uint16_t> decoded_vertices;
  std::vector<uint32_t> decoded_indices;
  bool same = MeshoptDecodeMesh(f, &decoded_vertices, &decoded_indices) && decoded_vertices == fetched &&
              decoded_indices.size() == indices.size();
  for (size_t t = 0; same && t < indices.size(); t += 3) {
    bool rotation = false;
    for (int r = 0; r < 3; ++r)
      rotation = rotation || (decoded_indices[t] == indices[t + r] && decoded_indices[t + 1] == indices[t + (r + 1) % 3] &&
                              decoded_indices[t + 2] == indices[t + (r + 2) % 3]);
    same = rotation;
  }
  if (!same) {
    std::fprintf(stderr, "meshopt_peer: the encoded mesh does not decode back\n");
    std::abort();
  }
  return f;
}

bool MeshoptDecodeMesh(const MeshoptFile& file, std::vector<uint16_t>* positions, std::vector<uint32_t>* indices) {
  std::vector<uint8_t> vb, ib;
  if (!Unzstd(file.vertices, &vb) || !Unzstd(file.indices, &ib)) return false;
  positions->resize(4 * size_t(file.vertex_count));
  indices->resize(file.index_count);
  return meshopt_decodeVertexBuffer(positions->data(), file.vertex_count, kVertexSize, vb.data(), vb.size()) == 0 &&
         meshopt_decodeIndexBuffer(indices->data(), file.index_count, sizeof(uint32_t), ib.data(), ib.size()) == 0;
}
