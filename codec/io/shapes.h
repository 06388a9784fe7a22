// Procedural meshes for tests, conformance vectors and benchmarks.
#pragma once

#include "codec/io/mesh.h"

namespace vdpm::shapes {

// A UV sphere of unit radius: `slices` around, `stacks` from pole to pole.
// 38 x 21 has the vertex and face counts of the thesis's BALL (762 and 1520), our
// stand-in for it: the thesis does not give its BALL's shape beyond them.
Mesh UvSphere(int slices, int stacks);
// A wavy (n+1) x (n+1) grid of vertices near z = 0: an open surface.
Mesh WavyGrid(int n);
// `b` moved by `dx` along x, appended to `a`: a mesh of several components.
Mesh Join(Mesh a, const Mesh& b, double dx);
// A tetrahedron: four faces.
Mesh Tetrahedron();
// UvSphere with per-corner attributes: texture coordinates with a seam where
// the longitude wraps (each face's corners take the longitude continuous
// within the face), and normals smooth in the southern half and flat (each
// face its own normal: a hard edge everywhere) in the northern half.
Mesh SeamedSphere(int slices, int stacks);
// UvSphere in three bands of material by each face's centroid height: 0
// "north" (z > 0.35, red), 1 "belt" (a base colour texture: a stand-in PNG
// of a few bytes, double sided), 2 "south" (below -0.35, alpha mode MASK).
Mesh BandedSphere(int slices, int stacks);

}  // namespace vdpm::shapes
