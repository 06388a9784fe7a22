// The .vdpm container (spec/vdpm-format.md, sections "File header",
// "Directory" and "Chunks"): a fixed 16-byte header, a directory of chunk
// lengths and checksums, then the chunks' bytes back to back in directory
// order. The first chunk is the hierarchy; which chunk each later entry is
// follows from the hierarchy (the codec lists them, NameChunks applies the
// list). The container knows chunk kinds, node ids and layer numbers only as
// numbers; what a chunk's payload means is the codec's business.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/status.h"

namespace vdpm {

constexpr uint8_t kMagic[4] = {'V', 'D', 'P', 'M'};
// Format versions this library reads (spec section 3). Both are released and
// frozen; the encoder writes version 2 by default.
constexpr uint16_t kOldestFormatVersion = 1;
constexpr uint16_t kLatestFormatVersion = 2;
inline bool IsKnownFormatVersion(uint16_t v) { return v >= kOldestFormatVersion && v <= kLatestFormatVersion; }
constexpr size_t kFileHeaderSize = 16;

enum class ChunkKind : uint8_t {
  kUnnamed = 0,    // a parsed entry the hierarchy has not named yet
  kHierarchy = 1,  // node 0, layer 0; exactly one, first
  kBase = 2,       // node = the node whose merged base layer it holds, layer 0
  kLayer = 3,      // node = a leaf node, layer = 1..layer_count
  kVertexMap = 4,  // node 0, layer 0; version 2, only when the hierarchy says so
  kImage = 5,      // node 0, layer = the image's index; version 2, one per image of the material table
  kVisibility = 6, // node 0, layer 0; version 2, right after the hierarchy when its flags say so
};
const char* ChunkKindName(ChunkKind kind);

// Which chunk an entry is. Stored for none: implied by the order.
struct ChunkId {
  ChunkKind kind = ChunkKind::kHierarchy;
  uint32_t node = 0;
  uint32_t layer = 0;
};

// The directory's order (spec section 4). Version 1: by (kind, layer,
// node), so a leaf's layers lie apart. Version 2: by (the kind's rank,
// node, layer), so each leaf's layers are one byte range and a client pulls
// a view in few requests; the rank follows the kind's value, except that
// the visibility chunk ranks right after the hierarchy (fetched with it).
int ChunkKindRank(ChunkKind kind);
bool ChunkOrderBefore(uint16_t version, const ChunkId& a, const ChunkId& b);

// A directory entry: which chunk it is (derived from its place, not stored),
// and where its bytes are.
struct ChunkEntry : ChunkId {
  uint64_t offset = 0;  // from the start of the file; derived, not stored
  uint64_t length = 0;
  uint32_t checksum = 0;  // CRC-32C of the chunk's bytes
};

struct ContainerIndex {
  uint16_t version = 0;
  uint64_t directory_size = 0;
  std::vector<ChunkEntry> chunks;
  // Size a file must have: header + directory + every chunk.
  uint64_t file_size() const;
  // Bytes of the directory spent on checksums (4 per entry).
  uint64_t checksum_bytes() const { return 4 * chunks.size(); }
};

// Builds a container. Chunks must be added in the spec's order, the order
// the hierarchy implies: sorted by (kind, layer, node), strictly increasing.
class ContainerWriter {
 public:
  // `version` goes into the file header; must be a known format version.
  explicit ContainerWriter(uint16_t version) : version_(version) {}
  void AddChunk(ChunkKind kind, uint32_t node, uint32_t layer, std::vector<uint8_t> payload);
  // The file; fails if a chunk was added out of order.
  StatusOr<std::vector<uint8_t>> Finish() const;

 private:
  struct Pending {
    ChunkEntry entry;
    std::vector<uint8_t> payload;
  };
  uint16_t version_;
  std::vector<Pending> chunks_;
  std::string order_error_;
};

// Reads the header's 16 bytes; on success sets the directory size the caller
// must fetch next.
Status ParseFileHeader(const uint8_t* data, size_t size, uint64_t* directory_size,
                       uint32_t* directory_checksum, uint16_t* version);

// Parses header and directory from the start of a file (at least
// kFileHeaderSize + directory size bytes). `file_size` is the whole file's size
// when known (it must then equal the size the directory implies), or 0.
// Validates: magic, version, flags, directory checksum, entry ranges, and that
// no chunk reaches past `file_size`. The first entry is named the hierarchy
// chunk, the others kUnnamed until NameChunks.
StatusOr<ContainerIndex> ParseContainerIndex(const uint8_t* data, size_t size, uint64_t file_size);

// Names the entries after the hierarchy chunk, in order, by `implied` (the
// chunks the hierarchy declares, in the spec's order: section 4). Fails,
// changing nothing, when the counts differ.
Status NameChunks(const std::vector<ChunkId>& implied, ContainerIndex* index);

// Checks a chunk's bytes against its directory entry's length and checksum.
Status VerifyChunk(const ChunkEntry& entry, const uint8_t* data, size_t size);

}  // namespace vdpm
