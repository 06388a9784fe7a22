// meshoptimizer's vertex and index codecs followed by zstd, the speed
// reference beside vdpm and Draco: positions on the same grid as vdpm's
// (Grid::Fit at `qbits`, at most 16), four uint16 per vertex, the index
// buffer reordered for the vertex cache and the vertices for fetch order
// first, as meshoptimizer's documentation recommends before encoding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/io/mesh.h"

struct MeshoptFile {
  uint32_t vertex_count = 0, index_count = 0;
  std::vector<uint8_t> vertices, indices;  // each meshopt-encoded, then zstd -19
  size_t bytes() const { return vertices.size() + indices.size(); }
};

// Aborts if the result does not decode back to the buffers it encoded.
MeshoptFile MeshoptEncodeMesh(const vdpm::Mesh& mesh, int qbits);

// Decodes into 4 x uint16 per vertex and 32-bit indices; false when the data
// does not decode.
bool MeshoptDecodeMesh(const MeshoptFile& file, std::vector<uint16_t>* positions, std::vector<uint32_t>* indices);
