// Turns a mesh as read into the mesh the encoder codes: one vertex per
// distinct position, consistently oriented, manifold.
//
// Rejected with an error: no triangles, more than (2^32 - 1) / 3 of them,
// non-manifold edges (an edge in three or more faces), a non-orientable
// component. Repaired, each with a warning that counts what changed: welded
// positions, faces made degenerate by welding, duplicate faces, flipped
// faces, split pinched vertices, unused vertices. Several components and
// open boundaries are normal input.
#pragma once

#include <string>
#include <vector>

#include "bitstream/status.h"
#include "codec/io/mesh.h"

namespace vdpm {

struct RepairReport {
  size_t welded_vertices = 0;
  size_t degenerate_faces = 0;
  size_t duplicate_faces = 0;
  size_t flipped_faces = 0;
  size_t split_vertices = 0;
  size_t unused_vertices = 0;
  // One line per kind of change made, for the user.
  std::vector<std::string> warnings() const;
};

// `source_vertex`, if given, receives for each vertex of the result the
// input vertex it comes from (a welded group's first vertex in input order;
// every copy of a split pinched vertex names the same input vertex);
// `source_face` for each face of the result the input face it is (its
// corners possibly in another order, when it was flipped).
StatusOr<Mesh> RepairMesh(const Mesh& input, RepairReport* report, std::vector<uint32_t>* source_vertex = nullptr,
                          std::vector<uint32_t>* source_face = nullptr);

}  // namespace vdpm
