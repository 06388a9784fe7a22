// Per-leaf visibility data for the visibility chunk (issue 16;
// spec/vdpm-format-v2.md section 21): a small distribution of a leaf's
// full-resolution normals, from which a client that holds only the
// hierarchy reproduces the per-vertex decision of codec/view/view.h.
//
// The sphere of directions is cut into N x N cells of the octahedral map
// (N even, 2 .. kMaxVisibilityResolution). For each leaf:
//  * vertex cells: the cells holding some vertex normal (the thesis's
//    vertex normals, eq. 3.7, as LeafVertexNormals computes them), each with
//    a weight 1 .. 255, the cell's share of the leaf's vertices relative to
//    the largest cell's (255);
//  * vertex extents: for each vertex cell, the rectangle of the cell's
//    square (in quarters of its side) that holds its vertex normals;
//  * face cells: the cells holding some unit face normal.
// From them (v the view vector, unit):
//  * static: theta_A ~ the weighted mean over vertex cells of the angle
//    between the cell's centre direction and v (the mean of theta_j);
//  * dynamic: cos theta_A ~ the largest cos between v and any direction of
//    a vertex cell's extent (the vertex that faces the viewer most);
//  * screen space: a conservative "some face may face the eye from
//    somewhere in the bounding sphere", from the face cells' extents.
// Only leaf nodes carry the data: a decision is per leaf.
#pragma once

#include <cstdint>
#include <vector>

#include "bitstream/byte_io.h"
#include "bitstream/status.h"
#include "codec/io/mesh.h"

namespace vdpm {

struct LeafVertices;

constexpr uint32_t kMaxVisibilityResolution = 16;
// The resolution the reference encoder uses (bench/hierarchy_decisions
// measured it against the others).
constexpr uint32_t kDefaultVisibilityResolution = 8;

struct NodeVisibility {
  // Cell c = row * N + column, N the resolution (see OctahedralCell).
  // vertex_cells and face_cells are in increasing order, without repeats;
  // vertex_weights[i] (1 .. 255) belongs to vertex_cells[i].
  std::vector<uint16_t> vertex_cells;
  std::vector<uint8_t> vertex_weights;
  std::vector<uint16_t> face_cells;
  // vertex_extents[i] bounds the vertex normals of vertex_cells[i] within
  // the cell's square, in quarters of its side: bits 0-1 the first quarter
  // column, 2-3 the last, 4-5 the first quarter row, 6-7 the last (first <=
  // last; 0xcc is the whole cell). See ExtentCos.
  std::vector<uint8_t> vertex_extents;
  bool empty() const { return vertex_cells.empty() && face_cells.empty(); }
  bool operator==(const NodeVisibility& o) const {
    return vertex_cells == o.vertex_cells && vertex_weights == o.vertex_weights && face_cells == o.face_cells &&
           vertex_extents == o.vertex_extents;
  }
};

// The octahedral map (spec v2 section 21, "Cells"): the cell of a non-zero
// direction, and the unit direction of a cell's centre. `resolution` must
// be even and 2 .. kMaxVisibilityResolution; `cell` below resolution^2.
uint32_t OctahedralCell(const Vec3& direction, uint32_t resolution);
Vec3 CellCentre(uint32_t cell, uint32_t resolution);

// The largest dot(n, v) over the directions n of the cell (unit `v`): 1 when
// v is in the cell, else the cosine of the angle from v to the nearest of
// the cell's four sides (great-circle arcs between its corners' directions).
double CellCos(uint32_t cell, uint32_t resolution, const Vec3& v);

// The largest dot(n, v) over the directions n of the part of `cell` that
// `extent` (NodeVisibility::vertex_extents) names (unit `v`; a valid
// resolution, cell and extent): 1 when v falls in it, else the cosine of
// the angle from v to its nearest side. At most CellCos(cell, ...).
double ExtentCos(uint32_t cell, uint8_t extent, uint32_t resolution, const Vec3& v);
// Whether `extent` names a rectangle: its first column and row are at most
// its last.
bool ValidExtent(uint8_t extent);

// The data of each leaf from its full-resolution vertices and faces
// (LeafVertexNormals, codec/view/view.h). A vertex or face whose normal is zero
// (degenerate) is left out; a leaf with no faces gets empty data.
std::vector<NodeVisibility> ComputeLeafVisibility(const std::vector<LeafVertices>& leaves, uint32_t resolution);

// The record (spec v2 section 21, "Record"): vertex cell mask, face cell mask
// (each ceil(N^2 / 8) bytes, bit c of the mask in byte c / 8 at bit c % 8),
// then one weight byte per vertex cell in cell order, then one extent byte
// per vertex cell in cell order. Requires data that ComputeLeafVisibility
// could give for `resolution` (cells below N^2, increasing; weights 1 ..
// 255 and valid extents, as many of each as vertex cells).
void WriteNodeVisibility(const NodeVisibility& v, uint32_t resolution, ByteWriter* out);
// Reads one record, checking every value: mask bits at or past N^2 must be
// 0, a weight must be 1 .. 255, an extent valid (ValidExtent), and a leaf
// has vertex cells exactly when it has face cells. On a bad value sets `in`'s error (a one-line message
// naming the field) and returns empty data; never reads past `in`'s end.
// `resolution` must be valid (check it with CheckVisibilityResolution).
NodeVisibility ReadNodeVisibility(ByteReader* in, uint32_t resolution);
// Ok when `resolution` is even and 2 .. kMaxVisibilityResolution.
Status CheckVisibilityResolution(uint32_t resolution);

// The estimates and bound a client decides from (`v`, `u` unit vectors).
// Each requires non-empty data and a valid resolution.
// The weighted mean over vertex cells of angle(cell centre, v), radians;
// with `visible_only`, over the cells whose centre has dot(centre, v) > 0
// when there are any (the thesis's text, View::theta_over_visible).
double EstimatedMeanAngle(const NodeVisibility& d, uint32_t resolution, const Vec3& v, bool visible_only = false);
// The largest ExtentCos over vertex cells: at least the largest dot(n, v)
// over the vertex normals, and equal to it when a normal lies at the
// nearest corner or side of the nearest extent.
double EstimatedLargestCos(const NodeVisibility& d, uint32_t resolution, const Vec3& v);
// An upper bound of dot(n, u) over every face normal n of the leaf: the
// largest CellCos over face cells (plus 1e-9 for rounding).
double FaceCosBound(const NodeVisibility& d, uint32_t resolution, const Vec3& u);
// Whether some face of the leaf may face `eye` (dot(n, eye - p) > 0 for a
// point p of the face) given that every vertex lies in the sphere (centre,
// radius): true inside the sphere, otherwise when
// |eye - centre| * FaceCosBound(u) + radius > 0, u = unit(eye - centre).
// Conservative: never false when a face faces the eye.
bool MayFaceEye(const NodeVisibility& d, uint32_t resolution, const Vec3& centre, double radius, const Vec3& eye);

}  // namespace vdpm
