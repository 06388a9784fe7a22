// vdpm::Decoder: rebuilds any subset of a .vdpm file's leaves, each at any
// number of enhancement layers, and changes that selection incrementally.
//
//   auto dec = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(p, n));
//   if (!dec.ok()) { report(dec.status().message()); }
//   std::vector<int> sel(dec.value()->leaf_count(), vdpm::Decoder::kAbsent);
//   sel[3] = 2;                          // leaf 3: base + 2 layers
//   dec.value()->Select(sel);            // fetches and decodes what is new
//   vdpm::DecodedMesh m = dec.value()->Mesh();
//
// Incremental: raising a leaf's layers applies only the new vertex splits;
// lowering undoes them; a leaf left out keeps its decoded state, so adding it
// back decodes nothing. Every chunk is fetched and decoded at most once.
// Bases are fetched merged: when every leaf under a node needs its base, the
// node's merged base chunk is fetched instead of one chunk per leaf.
//
// Untrusted input: every field is validated against the spec; a bad file or
// chunk gives an error Status naming it, never a crash or an out-of-bounds
// read. Memory grows with what the hierarchy declares, which is checked
// against the chunk sizes before anything large is allocated, plus 1.9 KB
// of layer models for each leaf with layers decoded and layers still to
// decode (at most 65536 leaves: 123 MB at worst; 15 KB for 8 leaves).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "bitstream/container.h"
#include "bitstream/status.h"
#include "codec/byte_source.h"
#include "codec/hierarchy.h"

namespace vdpm {

// Output arrays: xyz per vertex (finite: ReadHierarchy rejects a grid past
// the float range), three indices per triangle (counter-clockwise), and the
// leaf of each triangle.
struct DecodedMesh {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  std::vector<uint32_t> face_leaf;
  size_t vertex_count() const { return positions.size() / 3; }
  size_t face_count() const { return indices.size() / 3; }
};

// Where the decoder's chunk bytes come from: a file's byte ranges, or the
// packets of a stream received so far (stream_decoder.h). Fetch returns the
// bytes the directory entry describes; the decoder checks their checksum.
class ChunkFetcher {
 public:
  virtual ~ChunkFetcher() = default;
  virtual bool Available(const ChunkEntry& entry) const = 0;
  virtual Status Fetch(const ChunkEntry& entry, std::vector<uint8_t>* bytes) = 0;
};

class Decoder {
 public:
  static constexpr int kAbsent = -1;

  struct Stats {
    uint64_t chunks_fetched = 0;
    uint64_t bytes_fetched = 0;
    uint64_t vsplits_applied = 0;
    uint64_t vsplits_undone = 0;
  };

  // Reads and validates the header, directory and hierarchy.
  static StatusOr<std::unique_ptr<Decoder>> Open(std::unique_ptr<ByteSource> source);
  // The same from an already parsed directory and hierarchy chunk, with chunk
  // bytes from `fetcher`. A leaf whose base is not available (no chunk of its
  // own or of an ancestor) cannot be selected; Select reports it.
  static StatusOr<std::unique_ptr<Decoder>> OpenIndexed(ContainerIndex index, const std::vector<uint8_t>& hierarchy_chunk,
                                                        std::unique_ptr<ChunkFetcher> fetcher);
  ~Decoder();

  const Hierarchy& hierarchy() const;
  const ContainerIndex& index() const;
  uint32_t leaf_count() const;
  uint32_t layer_count(uint32_t leaf) const;

  // Sets every leaf's layer count: kAbsent (left out), or 0 (base) up to
  // layer_count(leaf). `layers.size()` must equal leaf_count(). On error the
  // leaves that failed are left out and reported in the message; the others
  // hold their new selection.
  Status Select(const std::vector<int>& layers);
  // Changes one leaf; the others are untouched.
  Status SetLeaf(uint32_t leaf, int layers);
  int selected(uint32_t leaf) const;

  // The selected leaves as one mesh. Vertices shared by leaves (joint
  // boundaries) appear once, so any selection is crack-free.
  DecodedMesh Mesh() const;

  const Stats& stats() const;

  // Threads for decoding leaves' layers (leaves are independent): 1 (the
  // default) decodes on the calling thread, 0 uses one per hardware thread.
  // The result never depends on it. Threads the system cannot create are
  // done without (the calling thread works too), never an exception. Chunks
  // are always fetched from the source on the calling thread.
  void set_threads(unsigned threads);

 private:
  struct Impl;
  explicit Decoder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdpm
