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

#include "bitstream/container.h"
#include "bitstream/status.h"
#include "codec/coding/attribute_input.h"
#include "codec/coding/hierarchy.h"
#include "codec/io/mesh.h"
#include "codec/io/mesh_repair.h"
#include "codec/partition/simplify.h"

namespace vdpm {

struct EncodeOptions {
  // The format version to write (spec section 3): 2 by default; 1 for
  // decoders that read only it. Both are released and frozen.
  uint16_t format_version = kLatestFormatVersion;
  // Version 2: add a vertex map chunk (vertex_map.h) naming the input vertex
  // of every decoded vertex. Costs about log2(input vertices) bits a vertex
  // in the file, a directory entry in a transmission.
  bool vertex_map = false;
  uint32_t k = 2;       // children per node, 1..64
  uint32_t levels = 3;  // levels below the root; k^levels <= 65536 leaves
  int qbits = 12;       // grid bits per coordinate, 1..23
  // Enhancement layers per leaf, at most (the thesis's Rmax). The encoder's
  // simplification rounds are grouped into this many layers so that the
  // vertex count grows by about the same factor with each layer.
  uint32_t max_layers = 8;
  SimplifyOptions simplify;
  // Version 2: the input's normals, colours and texture coordinates, per
  // vertex (attribute_input.h). Version 1 codes positions only.
  AttributeOptions attributes;
  // Threads for the per-leaf and per-node work; 0: one per hardware thread.
  // The output is byte-identical for every thread count. Threads the system
  // cannot create are done without, never an exception.
  unsigned threads = 0;
  // Version 1 only: also fill LayerInfo::error_bound_q (codec/partition/error_bounds.h),
  // a bound per leaf and layer on the distance to the leaf's full-resolution
  // surface, which version 1 does not store (the bytes are the same either
  // way), to compare with its estimates. Version 2 always computes the
  // bounds: its errors are them.
  bool compute_error_bounds = false;
  // For writing invalid conformance vectors only: the first per-corner
  // attribute's layer streams break a rule of section 22 (attributes.h).
  CornerStreamFault corner_fault = CornerStreamFault::kNone;
};

struct EncodeReport {
  RepairReport repair;
  uint32_t empty_leaves = 0;
  uint64_t vertices = 0, faces = 0;  // after repair
  // Everything the user should hear about: repairs, empty leaves.
  std::vector<std::string> warnings;
  // The hierarchy as encoded, with what format v1 does not store (the
  // leaves' visibility data) and each layer's error_bound_q, for a caller that decides from it.
  Hierarchy hierarchy;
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
