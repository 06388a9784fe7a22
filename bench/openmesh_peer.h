// OpenMesh's progressive mesh, the plain (not view-dependent) progressive
// mesh peer: the Decimater with quadric error collapses the mesh as far as
// it can, ModProgMeshT records every collapse, and the .pm file it writes
// holds the coarsest mesh then one record per vertex split (float
// position, three 32-bit indices: 24 bytes). `PmPlayer` plays such a file
// back split by split with OpenMesh's own vertex_split, as OpenMesh's
// ProgViewer does, so that bench/ can time it and measure its error as the
// splits arrive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "bitstream/status.h"
#include "codec/io/mesh.h"

// The .pm bytes of `mesh` (float positions, as the input has them).
vdpm::StatusOr<std::vector<uint8_t>> OpenMeshEncodePm(const vdpm::Mesh& mesh);

class PmPlayer {
 public:
  // Parses `pm` (a copy is not kept) and builds its coarsest mesh. Errors
  // name what is wrong: a bad magic, counts that disagree with the length, an
  // index that names a vertex not yet present. Only the bounds are checked: a
  // split that is in bounds but topologically wrong trips OpenMesh's own
  // assertions, so play back only files OpenMeshEncodePm wrote.
  static vdpm::StatusOr<std::unique_ptr<PmPlayer>> Open(const std::vector<uint8_t>& pm);
  ~PmPlayer();

  size_t split_count() const;     // vertex splits the file holds
  size_t splits_applied() const;  // so far
  // Bytes of the .pm a receiver needs for the coarsest mesh and the first
  // `splits` vertex splits (a prefix of the file).
  size_t PrefixBytes(size_t splits) const;
  // Applies vertex splits until `splits` are applied (never undoes any).
  void RefineTo(size_t splits);
  // The current mesh: xyz per vertex, three indices per face.
  void Arrays(std::vector<float>* positions, std::vector<uint32_t>* indices) const;

 private:
  struct Impl;
  explicit PmPlayer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};
