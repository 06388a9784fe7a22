// Helpers shared by the codec tests: meshes to test on, and comparisons that
// do not depend on vertex or face order.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "codec/coding/encoder.h"
#include "codec/decoding/decoder.h"
#include "codec/coding/hierarchy.h"
#include "codec/io/mesh.h"

namespace vdpm::test {

// A UV sphere: `slices` around, `stacks` from pole to pole. 38 x 21 is the
// thesis's BALL (762 vertices, 1520 faces).
Mesh UvSphere(int slices, int stacks);
// The bundled cow (data/cow.off).
Mesh Cow();
// Two separate spheres: a mesh with two components.
Mesh TwoSpheres();
// A grid of (n+1)^2 vertices in the z=0 plane, open boundary.
Mesh Grid(int n);

// Oriented triangles as position triples, rotation-normalised and sorted:
// two meshes with the same triangles compare equal whatever their order.
using PositionTriangle = std::array<std::array<float, 3>, 3>;
std::vector<PositionTriangle> CanonicalTriangles(const std::vector<float>& positions,
                                                 const std::vector<uint32_t>& indices);
std::vector<PositionTriangle> CanonicalTriangles(const DecodedMesh& mesh);

// How many undirected edges are used by exactly 1, exactly 2, and more than
// 2 faces. A crack shows up as edges used by one face.
struct EdgeUse {
  size_t one = 0, two = 0, more = 0;
};
EdgeUse CountEdgeUse(const DecodedMesh& mesh);

std::vector<uint8_t> EncodeOrDie(const Mesh& mesh, uint32_t k, uint32_t levels, int qbits = 12);
// The same at the default grid, with the encoder's report (its hierarchy,
// its warnings).
struct Encoded {
  std::vector<uint8_t> file;
  EncodeReport report;
};
Encoded EncodeReported(const Mesh& mesh, uint32_t k, uint32_t levels, int qbits = 12);

// `file` (a valid .vdpm) with its hierarchy changed by `edit` and every
// checksum recomputed: a crafted file that passes the integrity checks.
// `edit` must keep the chunks the hierarchy implies; the other chunks are
// copied unchanged, except the payload of `chunk_index` (directory order)
// when `edit_chunk` is given.
std::vector<uint8_t> Recrafted(const std::vector<uint8_t>& file, const std::function<void(Hierarchy&)>& edit,
                               size_t chunk_index = 0,
                               const std::function<void(std::vector<uint8_t>&)>& edit_chunk = nullptr);

}  // namespace vdpm::test
