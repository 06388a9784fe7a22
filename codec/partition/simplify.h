// A leaf's multi-layer structure (thesis 3.2): the leaf is simplified by
// half-edge collapses v0 -> v1 (v0 removed, v1 kept in place), ordered by
// quadric error, in passes of independent collapses. Each pass becomes one
// enhancement layer; the fully simplified leaf is the base layer.
//
// Every vertex on the leaf's boundary (a joint boundary with another leaf or
// an open border of the mesh) is locked: never removed, never moved. So a
// leaf's boundary is the same at every layer, and neighbouring leaves at any
// mix of layers meet without cracks. No collapse creates an edge between two
// boundary vertices, so the union of any leaves stays edge-manifold.
//
// Cost per pass: scoring a vertex's candidate collapses is O(valence) in
// all (not per candidate), and they are tested for legality in cost order
// until one is legal, each test looking first at the faces nearest the
// removed pair; so a vertex of high valence (a cone's apex) costs about
// O(valence log valence) where most candidates fail near the pair, as they
// do on the grid. (A candidate that fails only far round a long fan still
// costs O(valence).)
#pragma once

#include <cstdint>
#include <vector>

#include "codec/coding/grid.h"
#include "codec/io/mesh.h"

namespace vdpm {

struct Collapse {
  uint32_t v0 = 0, v1 = 0;  // v0 is removed onto v1
  uint32_t vl = 0, vr = 0;  // third vertices of faces (v0, v1, vl) and (v1, v0, vr)
  double cost = 0;          // quadric error plus the rate term (orders the collapses)
  double error = 0;         // RMS distance to the merged quadric's planes, in grid steps
  // With per-corner attributes: v0's value ids in its faces, fan order
  // (spec section 22: (v0, v1, vl), the wedge from vl round to vr,
  // (v1, v0, vr)), then vl's in (v0, v1, vl) and vr's in (v1, v0, vr):
  // fan_size + 2 per attribute from fan_offset in SimplifiedLeaf::fan_ids.
  uint32_t fan_offset = 0, fan_size = 0;
  // How many per-corner attributes the collapse moves a seam of (a vertex
  // on a seam collapsing off it, or where seams meet): such collapses wait
  // until no other is left.
  uint32_t seam_moves = 0;
};

struct SimplifyOptions {
  // Upper bound on passes (= enhancement layers); simplification stops early
  // when no legal collapse remains.
  uint32_t max_passes = 255;
  // Each pass considers only the cheapest fraction of candidate collapses.
  double pass_fraction = 1.0;
  // Weight of the rate term in a collapse's cost: the area-weighted squared
  // distance of the removed vertex from a rough prediction of it (the
  // midpoint of the kept vertex and the mean of the removed vertex's other
  // neighbours), standing for the bits its vertex split will spend on the
  // residual. Measured against 0 (12-bit, K=2, L=3): full transmission of
  // the cow -1.2%, the bunny -1.2%, the dragon -5.2%, with rate-distortion
  // curves as before on the cow and bunny (bench/rate_distortion.sh); 0.03
  // gains the cow 1.6% but raises its RMS error by up to 40% in the last
  // layers.
  double rate_weight = 0.005;
  // Weights of the attribute term in a collapse's cost, per kind (the
  // encoder turns them into SimplifyAttribute::weight): a collapse costs,
  // per attribute, weight x area x (grid extent x d)^2 for the attribute
  // change d it causes (SimplifyLeaf), d in unit normals, and colours and
  // texture coordinates in their range (0 .. 1), so that a change of d
  // over an area costs what moving that area d of the grid's extent off
  // its plane would, times the weight. Measured against 0
  // (bench/attribute_error, 12-bit, K=2, L=3; the leaves' mean bound per
  // layer, geometric mean of the ratios): the bunny with 12 bands of
  // vertex colour across its height (made for the measurement),
  // colour RMS (median over layers) -57%, bound +9%, full transmission
  // -6.4%; its smooth vertex normals, normal RMS -24%, bound +7%, +0.6%;
  // the assimp and glTF meshes of bench/attribute_sizes.sh within their
  // noise (bound 0.92 .. 1.04, bytes -0.4 .. +1.1%). 3e-4 gains little
  // more and raises the bounds 12 .. 19%; texture coordinates showed no
  // effect either way (their seams are kept by the per-corner rules).
  double normal_weight = 1e-4;
  double color_weight = 1e-4;
  double texcoord_weight = 1e-4;
};

// One attribute as SimplifyLeaf sees it. `values` holds `components`
// doubles per value, in the space the cost measures changes in; per vertex
// (corner_ids null) value v is vertex v's, per corner (corner_ids set)
// corner 3 f + k of `faces` takes value (*corner_ids)[3 f + k] (equal ids,
// equal values: a seam is where they differ). Both must outlive the call.
struct SimplifyAttribute {
  int components = 0;  // 1 .. 4
  double weight = 0;   // cost per area (grid steps squared) and squared unit of value
  const std::vector<double>* values = nullptr;
  const std::vector<uint32_t>* corner_ids = nullptr;
  // Per corner with every face's corners alike (a face's material): each
  // face keeps one value at every resolution too.
  bool per_face = false;
  bool per_corner() const { return corner_ids != nullptr; }
};

struct SimplifiedLeaf {
  std::vector<std::vector<Collapse>> passes;  // in collapse order
  std::vector<Triangle> base_faces;           // what remains, in the input's vertex ids
  std::vector<bool> removed;                  // per input vertex: collapsed away
  // Per-corner attributes, in the order given: per attribute, the value id
  // of each corner of base_faces (3 f + k); and the collapses' fans
  // (Collapse::fan_offset).
  std::vector<std::vector<uint32_t>> base_corner_ids;
  std::vector<uint32_t> fan_ids;
};

// `attributes` (none, or one of each kind the file keeps) are the leaf's
// normals, colours and texture coordinates.
//
// Per-corner attributes (texture seams, hard edges) constrain the
// collapses: every collapse is one whose split a decoder can restore
// exactly (spec section 22), and seams are kept while the leaf has other
// collapses: a vertex off every seam collapses onto any neighbour, a
// vertex on one seam line along it onto a vertex of the same seam; a pass
// moves seams (a vertex where seams meet, or one collapsing off its seam)
// only when no other collapse is left. A collapse gives vs, in the faces it
// takes over, the values undoing it restores. Collapse::fan_offset and the
// SimplifiedLeaf's corner ids count the per-corner attributes only, in the
// order given.
//
// Every attribute with a weight (and values) adds to a collapse's cost an
// estimate of the change it makes to the values the surface shows: per
// wedge of v0 (its faces of one value; all of them for a per-vertex
// attribute), the wedge's area times the squared difference between the
// value v0's faces take at v1 after the collapse and the value the
// wedge's own linear fit (a least-squares gradient in v0's tangent plane,
// through v0's value) predicts there, times the weight. Values linear over
// the surface so cost nothing; a collapse across a colour edge, a crease
// of smooth normals or a stretch of the texture mapping costs what it
// changes. Without attributes, or with weights 0, the collapses are the
// geometry's alone (the same as before the term existed). Values must be
// finite.
SimplifiedLeaf SimplifyLeaf(const std::vector<GridPos>& positions, const std::vector<Triangle>& faces,
                            const SimplifyOptions& options, const std::vector<SimplifyAttribute>& attributes = {});

}  // namespace vdpm
