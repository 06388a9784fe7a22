// libFuzzer target: any bytes as a layer chunk (vertex splits) applied to a
// fixed leaf: an octahedron, closed or with one face missing (so that both
// LeafMesh's closed-fan and open-fan walks meet hostile records). Exercises
// the vsplit decoder and LeafMesh's split and undo.
#include <cstddef>
#include <cstdint>

#include "codec/coding/layer_coding.h"
#include "codec/coding/leaf_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  vdpm::LeafMesh mesh;
  // An octahedron: 6 vertices, 8 faces.
  std::vector<vdpm::GridPos> p = {{8, 8, 0}, {16, 8, 8}, {8, 16, 8}, {0, 8, 8}, {8, 0, 8}, {8, 8, 16}};
  std::vector<vdpm::Triangle> f = {{0, 2, 1}, {0, 3, 2}, {0, 4, 3}, {0, 1, 4}, {5, 1, 2}, {5, 2, 3}, {5, 3, 4}, {5, 4, 1}};
  // The first byte's top bit opens the mesh; the rest picks the vertex count
  // the layer must reach.
  if (data[0] & 0x80) f.pop_back();
  if (!mesh.Init(p, f)) __builtin_trap();  // the octahedron is oriented
  const uint32_t expected = 6 + (data[0] & 0x7F) % 64;
  vdpm::LayerModels models;
  vdpm::DecodeLayer(data + 1, size - 1, 5, expected, &mesh, &models, nullptr);
  while (mesh.applied_splits() > 0) mesh.UndoLastSplit();
  if (mesh.vertex_count() != 6 || mesh.faces() != f) __builtin_trap();  // undo must restore exactly
  return 0;
}
