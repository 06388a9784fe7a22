// Procedural meshes for tests, conformance vectors and benchmarks.
#pragma once

#include "codec/mesh.h"

namespace vdpm::shapes {

// A UV sphere of unit radius: `slices` around, `stacks` from pole to pole.
// 38 x 21 is the thesis's BALL (762 vertices, 1520 faces).
Mesh UvSphere(int slices, int stacks);
// A wavy (n+1) x (n+1) grid of vertices near z = 0: an open surface.
Mesh WavyGrid(int n);
// `b` moved by `dx` along x, appended to `a`: a mesh of several components.
Mesh Join(Mesh a, const Mesh& b, double dx);
// A tetrahedron: four faces.
Mesh Tetrahedron();

}  // namespace vdpm::shapes
