#include "bitstream/container.h"

#include <cstring>
#include <string>
#include <tuple>

#include "bitstream/byte_io.h"
#include "bitstream/crc32c.h"

namespace vdpm {
namespace {

// Smallest possible directory entry: kind, node, layer, length (1 byte each)
// and the 4-byte checksum. Bounds chunk_count before anything is allocated.
constexpr uint64_t kMinEntrySize = 8;
constexpr uint64_t kMaxNodeId = (1u << 24);

auto OrderKey(const ChunkEntry& e) { return std::make_tuple(static_cast<int>(e.kind), e.layer, e.node); }

}  // namespace

const char* ChunkKindName(ChunkKind kind) {
  switch (kind) {
    case ChunkKind::kHierarchy: return "hierarchy";
    case ChunkKind::kBase: return "base";
    case ChunkKind::kLayer: return "layer";
  }
  return "unknown";
}

uint64_t ContainerIndex::file_size() const {
  uint64_t size = kFileHeaderSize + directory_size;
  for (const ChunkEntry& c : chunks) size += c.length;
  return size;
}

void ContainerWriter::AddChunk(ChunkKind kind, uint32_t node, uint32_t layer, std::vector<uint8_t> payload) {
  Pending p;
  p.entry.kind = kind;
  p.entry.node = node;
  p.entry.layer = layer;
  p.entry.length = payload.size();
  p.entry.checksum = Crc32c(payload.data(), payload.size());
  p.payload = std::move(payload);
  chunks_.push_back(std::move(p));
}

std::vector<uint8_t> ContainerWriter::Finish() const {
  ByteWriter dir;
  dir.Varint(chunks_.size());
  for (const Pending& p : chunks_) {
    dir.U8(static_cast<uint8_t>(p.entry.kind));
    dir.Varint(p.entry.node);
    dir.Varint(p.entry.layer);
    dir.Varint(p.entry.length);
    dir.U32(p.entry.checksum);
  }
  ByteWriter out;
  out.Bytes(kMagic, 4);
  out.U16(kFormatVersion);
  out.U16(0);  // header_flags
  out.U32(static_cast<uint32_t>(dir.size()));
  out.U32(Crc32c(dir.bytes().data(), dir.size()));
  out.Bytes(dir.bytes());
  for (const Pending& p : chunks_) out.Bytes(p.payload);
  return out.Take();
}

Status ParseFileHeader(const uint8_t* data, size_t size, uint64_t* directory_size,
                       uint32_t* directory_checksum, uint16_t* version) {
  if (size < kFileHeaderSize) return Status::Error("file too short for a .vdpm header (" + std::to_string(size) + " bytes)");
  if (std::memcmp(data, kMagic, 4) != 0) return Status::Error("not a .vdpm file (bad magic)");
  ByteReader r(data + 4, kFileHeaderSize - 4);
  *version = r.U16();
  uint16_t flags = r.U16();
  *directory_size = r.U32();
  *directory_checksum = r.U32();
  if (*version != kFormatVersion)
    return Status::Error("unsupported .vdpm version " + std::to_string(*version) + " (this decoder reads version " +
                         std::to_string(kFormatVersion) + ")");
  if (flags != 0) return Status::Error("reserved header_flags are not zero");
  return Status();
}

StatusOr<ContainerIndex> ParseContainerIndex(const uint8_t* data, size_t size, uint64_t file_size) {
  ContainerIndex index;
  uint32_t directory_checksum = 0;
  VDPM_RETURN_IF_ERROR(ParseFileHeader(data, size, &index.directory_size, &directory_checksum, &index.version));
  if (file_size != 0 && kFileHeaderSize + index.directory_size > file_size)
    return Status::Error("directory reaches past the end of the file");
  if (size - kFileHeaderSize < index.directory_size) return Status::Error("file truncated inside the directory");
  const uint8_t* dir = data + kFileHeaderSize;
  if (!ChecksumMatches(dir, index.directory_size, directory_checksum)) return Status::Error("directory checksum mismatch");

  ByteReader r(dir, index.directory_size);
  uint64_t count = r.VarintAtMost(index.directory_size / kMinEntrySize, "directory chunk_count");
  if (!r.ok()) return Status::Error("directory: " + r.error());
  index.chunks.reserve(count);
  uint64_t offset = kFileHeaderSize + index.directory_size;
  for (uint64_t i = 0; i < count && r.ok(); ++i) {
    ChunkEntry e;
    uint8_t kind = r.U8();
    if (kind < 1 || kind > 3) {
      r.Fail("unknown chunk kind " + std::to_string(kind));
      break;
    }
    e.kind = static_cast<ChunkKind>(kind);
    e.node = static_cast<uint32_t>(r.VarintAtMost(kMaxNodeId, "chunk node"));
    e.layer = static_cast<uint32_t>(r.VarintAtMost(kMaxChunkLayer, "chunk layer"));
    e.length = r.VarintAtMost(uint64_t(1) << 48, "chunk length");
    e.checksum = r.U32();
    e.offset = offset;
    offset += e.length;
    if (!r.ok()) break;
    if (i == 0 && e.kind != ChunkKind::kHierarchy) r.Fail("first chunk is not the hierarchy chunk");
    if (i > 0 && !(OrderKey(index.chunks.back()) < OrderKey(e)))
      r.Fail("directory entries out of order or repeated at entry " + std::to_string(i));
    if (e.kind != ChunkKind::kLayer && e.layer != 0) r.Fail("non-layer chunk with nonzero layer");
    if (e.kind == ChunkKind::kLayer && e.layer == 0) r.Fail("layer chunk with layer 0");
    if (e.kind == ChunkKind::kHierarchy && e.node != 0) r.Fail("hierarchy chunk with nonzero node");
    if (file_size != 0 && offset > file_size) r.Fail("chunk " + std::to_string(i) + " reaches past the end of the file");
    index.chunks.push_back(e);
  }
  if (r.ok() && count == 0) r.Fail("directory holds no chunks");
  if (r.ok() && !r.at_end()) r.Fail("trailing bytes after the last directory entry");
  if (!r.ok()) return Status::Error("directory: " + r.error());
  if (file_size != 0 && index.file_size() != file_size)
    return Status::Error("file has " + std::to_string(file_size - index.file_size()) + " bytes after the last chunk");
  return index;
}

Status VerifyChunk(const ChunkEntry& entry, const uint8_t* data, size_t size) {
  if (size != entry.length) return Status::Error("chunk length mismatch");
  if (!ChecksumMatches(data, size, entry.checksum)) return Status::Error("checksum mismatch");
  return Status();
}

}  // namespace vdpm
