// The attribute error of a decoded resolution against the full one
// (issue 15): how far the normals, colours and texture coordinates a
// coarser surface shows are from the full resolution's, where the full
// resolution's corners lie.
//
// For each corner of the full resolution (whatever the attribute's
// domain: a vertex counts once per face), the nearest point of the coarse
// surface is found (exact point-triangle distance through
// codec/partition/error_bounds.h's TriangleBvh) and the coarse face's
// corner values are interpolated there (barycentric; normals
// renormalized), then compared with the corner's own value. The corner is
// sampled a hair inside its own face (kCornerInset of the way to its
// centroid) and compared with the full face's value there: on a texture
// seam or a hard edge the nearest coarse face is then the one on the
// corner's side of it, and the value compared is the corner's up to that
// hair (a value linear in position compares exactly). Where the coarse
// surface still has the corner's own face (the same corner positions,
// facing the same way), that face is taken; otherwise among coarse faces
// equally near (within 1e-5 of the coarse surface's diagonal: coincident
// faces, as a double-sided sheet has), one facing the corner's face's way.
//
// Units: normals in degrees, texture coordinates in texels of a 1024 x 1024
// texture (the uv distance times 1024), colours in 1/255 steps (the RGB(A)
// distance times 255).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "codec/coding/attributes.h"
#include "codec/decoding/decoder.h"

namespace vdpm::bench {

constexpr double kCornerInset = 1e-3;

struct AttributeError {
  AttributeKind kind = AttributeKind::kNormal;
  size_t samples = 0;
  double max = 0;
  double sum2 = 0;  // sum of squared errors, for pooling several measurements
  double rms() const { return samples ? std::sqrt(sum2 / double(samples)) : 0; }
  void Add(const AttributeError& o) {
    samples += o.samples;
    max = std::max(max, o.max);
    sum2 += o.sum2;
  }
};

// The error of `coarse`'s attributes against `full`'s, one entry per record
// of `attributes` (the file's, in order), each with 3 samples per face of
// `full` when both meshes carry it (as vdpm::Decoder outputs them:
// DecodedMesh's per-vertex arrays, per-corner values as one vertex copy per
// distinct value). Faces of either mesh whose cross product (twice the
// area) is at most `min_double_area` are left out: they show nothing, and
// a point of theirs is as near to their neighbours' values on the other
// side of a hard edge as to their own (attribute_error passes a quarter
// of a grid step squared: on the grid, a face of any area has at least
// one step squared). A record either mesh lacks, or a coarse mesh without
// faces left, gives 0 samples.
std::vector<AttributeError> MeasureAttributeErrors(const DecodedMesh& full, const DecodedMesh& coarse,
                                                   const std::vector<AttributeInfo>& attributes, double min_double_area = 0);

// The point of triangle abc nearest p, as barycentric weights (w[0] a +
// w[1] b + w[2] c, each weight in 0 .. 1, summing to 1). Degenerate
// triangles give a nearest point of their segments.
void NearestBarycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double w[3]);

}  // namespace vdpm::bench
