// Helpers shared by the codec tests: meshes to test on, and comparisons that
// do not depend on vertex or face order.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "codec/decoder.h"
#include "codec/mesh.h"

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

}  // namespace vdpm::test
