// One leaf's mesh as the decoder refines it (spec/vdpm-format.md, "Vertex
// split"): local vertex ids (base vertices in key order, then one new id per
// vertex split), oriented triangles, and each vertex's incident faces.
//
// ApplySplit is the spec's vertex split: around vs, start at the face in
// which vs is followed by vl, walk `wedge` faces counter-clockwise (each next
// face is the one in which vs is followed by the previous face's third
// vertex); vr is the last face's third vertex. The walked faces move from vs
// to the new vertex vt, and faces (vt, vs, vl) and (vs, vt, vr) are added.
// Splits are undone strictly in reverse order of application; a split's new
// vertex still holds exactly the faces it moved (plus the two it added), so
// undoing needs only the split vertex's id.
//
// Storage: each vertex's incident faces are a singly linked list of corners
// (corner 3f + k is position k of face f), 24 bytes a face and 8 a vertex
// on top of the faces and positions, with no allocation per vertex.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "codec/coding/grid.h"
#include "codec/io/mesh.h"

namespace vdpm {

// An applied vertex split, enough to apply it again (ApplySplit).
struct VertexSplit {
  uint32_t vs = 0, vl = 0, wedge = 0;
  GridPos position{0, 0, 0};
};

// A layer chunk's position predictor (spec section 11, step 7): weights, out
// of kWeightSum, of vs, of the walk vertex across the new vertex's ring from
// vs, and of the mean of the new vertex's other neighbours.
struct SplitPredictor {
  static constexpr int kWeightSum = 10;
  int vs, across, others;
};

class LeafMesh {
 public:
  // Faces must index positions. Face order is irrelevant to every operation.
  // Returns false when a directed edge (a then b in a face's order) is in
  // two faces, which spec section 10 makes decoders reject: such a mesh
  // makes the split's walk ambiguous and must not be decoded against.
  // Linear in the faces, whatever the vertex degrees.
  [[nodiscard]] bool Init(std::vector<GridPos> positions, std::vector<Triangle> faces);

  uint32_t vertex_count() const { return static_cast<uint32_t>(positions_.size()); }
  const std::vector<GridPos>& positions() const { return positions_; }
  const std::vector<Triangle>& faces() const { return faces_; }

  // Whether v is a base vertex on an edge that lies in exactly one face of
  // the base (the mesh Init was given; one direction of it, if Init returned
  // false). Vertices added by splits are not.
  bool OnBaseBorder(uint32_t v) const { return v < base_border_.size() && base_border_[v]; }
  // The number of faces that contain v.
  uint32_t FaceCount(uint32_t v) const { return face_count_[v]; }
  // Calls fn(face) for each face that contains v, in no particular order.
  template <class Fn>
  void ForEachFace(uint32_t v, Fn&& fn) const {
    for (uint32_t c = head_[v]; c != kNone; c = corner_next_[c]) fn(c / 3);
  }
  // Distinct neighbours of v in ascending id order.
  void SortedNeighbors(uint32_t v, std::vector<uint32_t>* out) const;

  // Returns false, changing nothing, when the split is not possible: vs or vl
  // out of range, no face in which vs is followed by vl, the walk leaves the
  // fan or revisits a face, or vr == vl. On success sets *vr.
  bool ApplySplit(uint32_t vs, uint32_t vl, uint32_t wedge, const GridPos& position, uint32_t* vr);

  // The same in steps, as layer chunks name vl (spec section 11): by its rank
  // among vs's distinct neighbours ordered by how far the wedge that starts
  // at each lies from vs. PrepareSplit gathers vs's fan and returns the
  // number of distinct neighbours (0 if vs is not a vertex, or if Init
  // returned false: splits need no directed edge in two faces); nothing may
  // change the mesh until ApplyPreparedSplit. Whatever the input, each of
  // these steps takes O(F log F) for a fan of F faces.
  uint32_t PrepareSplit(uint32_t vs);
  // The prepared vertex's distinct neighbours, in no particular order
  // (valid until the mesh changes).
  VertexRange PreparedNeighbors() const {
    return {prepared_neighbors_.data(), prepared_neighbors_.data() + neighbor_count_};
  }
  // The neighbour of rank `rank` for a wedge of `wedge` faces, or UINT32_MAX
  // when rank is not below the neighbour count.
  uint32_t PreparedNeighborByRank(uint32_t rank, uint32_t wedge);
  // The inverse: vl's rank, or UINT32_MAX if vl is not a neighbour.
  uint32_t PreparedRankOf(uint32_t vl, uint32_t wedge);
  // Splits the prepared vertex between vl and the walk's end; false (nothing
  // changed) when the split is not possible, as for ApplySplit.
  bool ApplyPreparedSplit(uint32_t vl, uint32_t wedge, const GridPos& position, uint32_t* vr);
  // The spec's prediction for the vertex the last split created (section
  // 11, step 7), from the ring the split walked (no rescan).
  GridPos PredictLastSplit(const SplitPredictor& predictor) const;
  // The last split's new vertex's neighbours in counterclockwise order: vs,
  // then the walk's vertices b_0 = vl, b_1 .. b_w = vr, all distinct.
  const std::vector<uint32_t>& LastRing() const { return last_ring_; }
  // Per-corner attributes need each applied split's fan (spec section 22):
  // with recording on (before the first split), every split keeps its new
  // vertex's corners in fan order -- in (vt, vs, vl), the wedge's faces from
  // vl round to vr, (vs, vt, vr) -- and vs's corners in the faces across
  // vs - vl and vs - vr from the wedge (kNoCorner on the border), until it
  // is undone.
  static constexpr uint32_t kNoCorner = UINT32_MAX;
  void set_record_fans(bool on) { record_fans_ = on; }
  // The fan of the split `back` places before the last applied (0: the last).
  VertexRange SplitFan(size_t back = 0) const {
    const size_t i = fan_start_.size() - 1 - back;
    const uint32_t* base = fan_store_.data();
    return {base + fan_start_[i], base + (i + 1 < fan_start_.size() ? fan_start_[i + 1] : fan_store_.size())};
  }
  uint32_t SplitSide(int side, size_t back = 0) const { return side_store_[2 * (fan_start_.size() - 1 - back) + side]; }
  // Undoes the most recent split still applied. Needs one.
  void UndoLastSplit();
  // The most recent split still applied. Needs one.
  VertexSplit LastSplit() const;
  size_t applied_splits() const { return split_vs_.size(); }

  // Number of faces walked from vl until the third vertex is vr (the wedge a
  // split of vs between vl and vr moves), or 0 if the walk never gets there.
  uint32_t WedgeSize(uint32_t vs, uint32_t vl, uint32_t vr) const;
  void SetPosition(uint32_t v, const GridPos& p) { positions_[v] = p; }

 private:
  // The face in which vs is directly followed by `next`, or UINT32_MAX.
  uint32_t FaceWithDirectedEdge(uint32_t vs, uint32_t next) const;
  static constexpr uint32_t kNone = UINT32_MAX;
  // vs's faces as (vertex after vs, vertex after that, face, vs's corner).
  struct Corner {
    uint32_t next, third, face, corner;
  };
  void PushCorner(uint32_t v, uint32_t corner);
  // Makes v's list the corners corner_at(0 .. count - 1), in that order
  // (count >= 1), then `tail` ones (in order; kNone ends the list early).
  template <class CornerAt>
  void LinkCorners(uint32_t v, uint32_t count, CornerAt&& corner_at, uint32_t tail_a = kNone,
                   uint32_t tail_b = kNone) {
    uint32_t prev = corner_at(0);
    head_[v] = prev;
    for (uint32_t i = 1; i < count; ++i) {
      const uint32_t c = corner_at(i);
      corner_next_[prev] = c;
      prev = c;
    }
    for (uint32_t c : {tail_a, tail_b}) {
      if (c == kNone) break;
      corner_next_[prev] = c;
      prev = c;
      ++count;
    }
    corner_next_[prev] = kNone;
    face_count_[v] = count;
  }
  void InsertCornerAfter(uint32_t v, uint32_t at, uint32_t corner);
  // ApplyPreparedSplit's end for a closed fan: adds the two faces and
  // relinks the lists of vs, vt, vl and vr, each in cycle order.
  void LinkClosedSplit(uint32_t vs, uint32_t vt, uint32_t vl, uint32_t vr, uint32_t wedge);
  void RemoveCorner(uint32_t v, uint32_t corner);
  void AddFace(const Triangle& t);
  // Fills fan_ and prepared_neighbors_ (next vertices) in vs's list order;
  // returns whether that order is one cycle (then it is the run order).
  bool GatherFan(uint32_t vs);
  // Spec section 12, step 1, on the gathered fan: walks `wedge` faces from
  // vl, from fan index walk_start_ (WalkCorner); returns vr, or UINT32_MAX when a
  // face is missing or repeats, or vr == vl.
  uint32_t WalkFan(uint32_t vl, uint32_t wedge) const;
  // Splits the gathered fan into runs (below) when vs's list is not one
  // cycle in its own order, and puts fan_ in run order; relinks the list
  // when the runs are one cycle after all.
  void FindRuns();
  // Whether the gathered fan is one cycle (vs is an interior vertex of a
  // manifold fan), the case splits keep the touched lists in order for.
  bool OneCycle() const { return runs_.size() == 1 && runs_[0].closed; }
  // Fills ranked_, unordered, with each neighbour's score for a wedge of
  // `wedge` faces (spec section 11, "vl rank").
  void ScorePreparedNeighbors(uint32_t wedge);
  // The squared distance of fan_[i]'s third vertex from the prepared vertex.
  int64_t ThirdDist2(uint32_t i) const;
  // Rank 0 for a wedge of `wedge` faces when the fan is one cycle.
  uint32_t BestOfCycle(uint32_t wedge);

  // The fan's corner whose next vertex is v, or kNone (needs by_next_).
  uint32_t CornerWithNext(uint32_t v) const;
  // The gathered fan as runs of corners: each corner's next vertex is the
  // previous corner's third. A closed run is a cycle.
  struct Run {
    uint32_t begin, length;  // a range of fan_ (FindRuns puts it in run order)
    bool closed;
  };
  // The run that holds fan index i.
  const Run& RunOf(uint32_t i) const { return runs_[runs_.size() == 1 ? 0 : run_of_[i]]; }
  // Whether a walk of `wedge` corners from corner `start` along its run is
  // possible.
  bool RunWalk(uint32_t start, uint32_t wedge) const;
  // The fan index of the last walk's i-th corner (i below its run's length).
  uint32_t WalkCorner(uint32_t i) const {
    const Run& r = RunOf(walk_start_);
    const uint32_t at = walk_start_ + i;
    return at < r.begin + r.length ? at : at - r.length;
  }
  std::vector<std::pair<uint32_t, uint32_t>> by_next_;  // (next vertex, fan index), sorted
  std::vector<Run> runs_;                   // ranges of the fan, which FindRuns puts in run order
  std::vector<uint32_t> run_order_;         // FindRuns' scratch: fan indices in run order
  std::vector<uint32_t> run_of_;            // per fan index its run; unset when there is one (RunOf)

  std::vector<Corner> fan_;              // scratch for the split in progress; GatherFan never shrinks it
  uint32_t fan_size_ = 0;                // corners of fan_ in use
  std::vector<Corner> fan_sorted_;       // FindRuns' scratch
  mutable uint32_t walk_start_ = 0;      // the fan index of the last walk's first corner
  uint32_t chosen_start_ = kNone;        // fan index whose next vertex BestOfCycle chose, or kNone
  bool unique_directed_edges_ = false;   // Init's faces had no directed edge twice
  uint32_t prepared_vs_ = 0;
  std::vector<uint32_t> prepared_neighbors_;  // vs's distinct neighbours, unordered; only grows
  uint32_t neighbor_count_ = 0;               // of prepared_neighbors_ in use
  bool prepared_ = false;                     // a split is prepared and not yet applied
  struct RankedNeighbor {
    int64_t score;
    uint32_t vertex;
  };
  std::vector<RankedNeighbor> ranked_;
  std::vector<uint32_t> fan_succ_, fan_seen_;  // ranking scratch, per fan corner
  std::vector<int64_t> fan_dist2_;
  uint32_t ranked_wedge_ = kNone;        // the wedge ranked_ was made for (kNone: none)
  std::vector<uint32_t> last_ring_;      // see LastRing()

  std::vector<GridPos> positions_;
  std::vector<Triangle> faces_;
  std::vector<uint8_t> base_border_;  // bytes, not bits: read for every flag
  std::vector<uint32_t> head_;         // per vertex: its first corner, or kNone
  std::vector<uint32_t> face_count_;   // per vertex: its corners
  std::vector<uint32_t> corner_next_;  // per corner: the next of its vertex's, or kNone
  std::vector<uint32_t> split_vs_;     // undo stack: per applied split its vs
  bool record_fans_ = false;
  std::vector<uint32_t> fan_store_, fan_start_, side_store_;  // see SplitFan
};

}  // namespace vdpm
