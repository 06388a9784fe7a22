// One leaf's mesh as the decoder refines it (spec/vdpm-format.md, "Vertex
// split"): local vertex ids (base vertices in key order, then one new id per
// vertex split), oriented triangles, and each vertex's incident faces.
//
// ApplySplit is the spec's vertex split: around vs, start at the face in
// which vs is followed by vl, walk `wedge` faces counter-clockwise (each next
// face is the one in which vs is followed by the previous face's third
// vertex); vr is the last face's third vertex. The walked faces move from vs
// to the new vertex vt, and faces (vt, vs, vl) and (vs, vt, vr) are added.
// Splits are undone strictly in reverse order of application; the mesh keeps
// what each split moved on its own stack, so undoing needs no record.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/grid.h"
#include "codec/mesh.h"

namespace vdpm {

// An applied vertex split, enough to apply it again (ApplySplit).
struct VertexSplit {
  uint32_t vs = 0, vl = 0, wedge = 0;
  GridPos position{0, 0, 0};
};

class LeafMesh {
 public:
  // Faces must index positions. Face order is irrelevant to every operation.
  void Init(std::vector<GridPos> positions, std::vector<Triangle> faces);

  uint32_t vertex_count() const { return static_cast<uint32_t>(positions_.size()); }
  const std::vector<GridPos>& positions() const { return positions_; }
  const std::vector<Triangle>& faces() const { return faces_; }

  // Whether v is a base vertex on an edge that lies in exactly one face of
  // the base (the mesh Init was given). Vertices added by splits are not.
  bool OnBaseBorder(uint32_t v) const { return v < base_border_.size() && base_border_[v]; }
  // The faces that contain v, in no particular order.
  const std::vector<uint32_t>& FacesAround(uint32_t v) const { return vertex_faces_[v]; }
  // Distinct neighbours of v in ascending id order.
  void SortedNeighbors(uint32_t v, std::vector<uint32_t>* out) const;

  // Returns false, changing nothing, when the split is not possible: vs or vl
  // out of range, no face in which vs is followed by vl, the walk leaves the
  // fan or revisits a face, or vr == vl. On success sets *vr.
  bool ApplySplit(uint32_t vs, uint32_t vl, uint32_t wedge, const GridPos& position, uint32_t* vr);

  // The same in steps, as layer chunks name vl (spec section 11): by its rank
  // among vs's distinct neighbours ordered by how far the wedge that starts
  // at each lies from vs. PrepareSplit gathers vs's fan and returns the
  // number of distinct neighbours (0 if vs is not a vertex); nothing may
  // change the mesh until ApplyPreparedSplit.
  uint32_t PrepareSplit(uint32_t vs);
  // The neighbour of rank `rank` for a wedge of `wedge` faces, or UINT32_MAX
  // when rank is not below the neighbour count.
  uint32_t PreparedNeighborByRank(uint32_t rank, uint32_t wedge);
  // The inverse: vl's rank, or UINT32_MAX if vl is not a neighbour.
  uint32_t PreparedRankOf(uint32_t vl, uint32_t wedge);
  // Splits the prepared vertex between vl and the walk's end; false (nothing
  // changed) when the split is not possible, as for ApplySplit.
  bool ApplyPreparedSplit(uint32_t vl, uint32_t wedge, const GridPos& position, uint32_t* vr);
  // The spec's prediction for the vertex the last split created: the
  // rounded mean of its distinct neighbours' grid positions, from the ring
  // the split walked (no rescan).
  GridPos PredictLastSplit() const;
  // Undoes the most recent split still applied. Needs one.
  void UndoLastSplit();
  // The most recent split still applied. Needs one.
  VertexSplit LastSplit() const;
  size_t applied_splits() const { return split_vs_.size(); }

  // Number of faces walked from vl until the third vertex is vr (the wedge a
  // split of vs between vl and vr moves), or 0 if the walk never gets there.
  uint32_t WedgeSize(uint32_t vs, uint32_t vl, uint32_t vr) const;
  void SetPosition(uint32_t v, const GridPos& p) { positions_[v] = p; }
  // Room for this many vertices and faces without reallocation.
  void Reserve(size_t vertices, size_t faces);

 private:
  // The face in which vs is directly followed by `next`, or UINT32_MAX.
  uint32_t FaceWithDirectedEdge(uint32_t vs, uint32_t next) const;
  // vs's faces as (vertex after vs, vertex after that, face).
  struct Corner {
    uint32_t next, third, face;
  };
  void GatherFan(uint32_t vs) const;
  // Spec section 12, step 1, on the gathered fan: walks `wedge` faces from
  // vl, leaving their fan indices in walk_; returns vr, or UINT32_MAX when a
  // face is missing or repeats, or vr == vl.
  uint32_t WalkFan(uint32_t vl, uint32_t wedge) const;
  // Orders prepared_neighbors_ into ranked_ (spec section 11, "vl rank").
  void RankPreparedNeighbors(uint32_t wedge);

  mutable std::vector<Corner> fan_;      // scratch for the split in progress
  mutable std::vector<uint32_t> walk_;   // fan indices of the last walk
  uint32_t prepared_vs_ = 0;
  std::vector<uint32_t> prepared_neighbors_;  // vs's distinct neighbours, unordered
  struct RankedNeighbor {
    int64_t score;
    uint32_t vertex;
  };
  std::vector<RankedNeighbor> ranked_;
  uint32_t ranked_wedge_ = 0;            // the wedge ranked_ was made for (0: none)
  std::vector<uint32_t> last_ring_;      // distinct neighbours of the last split's new vertex

  std::vector<GridPos> positions_;
  std::vector<Triangle> faces_;
  std::vector<bool> base_border_;
  std::vector<std::vector<uint32_t>> vertex_faces_;
  // Undo stack: per applied split its vs and how many faces it moved; the
  // moved faces themselves, back to back.
  std::vector<uint32_t> split_vs_, split_moved_count_, moved_faces_;
};

}  // namespace vdpm
