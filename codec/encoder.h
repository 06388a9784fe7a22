// The vdpm encoder: mesh in, .vdpm bytes out (spec/vdpm-format.md).
//
//   repair (mesh_repair.h) -> quantize onto one grid (grid.h)
//   -> hierarchical partition (partition.h) -> per leaf, simplify into a base
//   and enhancement layers (simplify.h) -> code merged bases per node
//   (base_layer.h) and vertex-split layers (layer_coding.h)
//   -> hierarchy chunk (hierarchy.h) -> container (bitstream/container.h)
//
// Deterministic: the same mesh and options give the same bytes, whatever the
// thread count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/status.h"
#include "codec/hierarchy.h"
#include "codec/mesh.h"
#include "codec/mesh_repair.h"
#include "codec/simplify.h"

namespace vdpm {

struct EncodeOptions {
  uint32_t k = 2;       // children per node, 1..64
  uint32_t levels = 3;  // levels below the root; k^levels <= 65536 leaves
  int qbits = 12;       // grid bits per coordinate, 1..23
  // Enhancement layers per leaf, at most (the thesis's Rmax). The encoder's
  // simplification rounds are grouped into this many layers so that the
  // vertex count grows by about the same factor with each layer.
  uint32_t max_layers = 8;
  SimplifyOptions simplify;
  // Threads for the per-leaf and per-node work; 0: one per hardware thread.
  // The output is byte-identical for every thread count. Threads the system
  // cannot create are done without, never an exception.
  unsigned threads = 0;
  // Fill LayerInfo::error_bound_q (codec/error_bounds.h): a bound, per leaf
  // and layer, on the distance to the leaf's full-resolution surface.
  // Format v1 does not store it: the file's bytes are the same either way.
  bool compute_error_bounds = true;
};

struct EncodeReport {
  RepairReport repair;
  uint32_t empty_leaves = 0;
  uint64_t vertices = 0, faces = 0;  // after repair
  // Everything the user should hear about: repairs, empty leaves.
  std::vector<std::string> warnings;
  // Per leaf, the hierarchy's layer records as the encoder made them
  // ([0] base .. [layer_count]), error_bound_q included.
  std::vector<std::vector<LayerInfo>> leaf_layers;
};

// Groups rounds (in decoding order, `round_splits` vertex splits each) into at
// most `max_layers` layers with roughly geometric growth of the vertex count
// from `base_vertices`. Returns each layer's end (exclusive round index).
std::vector<size_t> GroupRounds(size_t base_vertices, const std::vector<size_t>& round_splits, uint32_t max_layers);

// Checks options; the message names the bad option (both --k and --levels
// when there would be too many leaves).
Status ValidateOptions(const EncodeOptions& options);

// Errors, never a file its decoder rejects: bad options, what RepairMesh
// refuses, and coordinates the grid cannot represent (Grid::CheckForEncoding:
// a bounding box whose side overflows a double or whose grid step underflows
// to 0 or a denormal, or a grid reaching past FLT_MAX, the float range of
// decoded positions).
StatusOr<std::vector<uint8_t>> EncodeMesh(const Mesh& mesh, const EncodeOptions& options, EncodeReport* report);

}  // namespace vdpm
