#include "bitstream/packet.h"

#include <algorithm>
#include <cstring>

#include "bitstream/byte_io.h"
#include "bitstream/crc32c.h"

namespace vdpm {

void WritePacket(const Packet& packet, std::vector<uint8_t>* out) {
  ByteWriter w;
  w.Bytes(kPacketSync, 2);
  w.U8(packet.type);
  w.Varint(packet.node);
  w.Varint(packet.layer);
  w.Varint(packet.payload.size());
  w.Bytes(packet.payload);
  w.U32(Crc32c(w.bytes().data(), w.size()));
  out->insert(out->end(), w.bytes().begin(), w.bytes().end());
}

void PacketReader::Push(const uint8_t* data, size_t size) { buffer_.insert(buffer_.end(), data, data + size); }

void PacketReader::Drop(size_t n) {
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(n));
  consumed_ += n;
}

PacketReader::Parse PacketReader::TryParse(size_t pos, Packet* packet, size_t* end, std::string* problem) const {
  const size_t avail = buffer_.size() - pos;
  ByteReader r(buffer_.data() + pos, avail);
  const uint8_t* sync = r.Bytes(2);
  if (!sync) return Parse::kIncomplete;
  if (std::memcmp(sync, kPacketSync, 2) != 0) {
    *problem = "no packet sync";
    return Parse::kBad;
  }
  uint8_t type = r.U8();
  uint64_t node = r.Varint();
  uint64_t layer = r.Varint();
  uint64_t length = r.Varint();
  if (!r.ok()) {
    // A varint cut by the end of the buffered bytes may still complete.
    bool cut = r.error() == "unexpected end of data";
    if (!cut) *problem = "malformed packet header";
    return cut ? Parse::kIncomplete : Parse::kBad;
  }
  if (type < 1 || type > 3 || node > UINT32_MAX || layer > UINT32_MAX || length > kMaxPacketPayload) {
    *problem = "malformed packet header";
    return Parse::kBad;
  }
  // A stream header carries node 0 and layer 0, a base chunk layer 0.
  if ((type == 1 && node != 0) || (type <= 2 && layer != 0)) {
    *problem = "malformed packet header (type " + std::to_string(type) + " with node " + std::to_string(node) +
               ", layer " + std::to_string(layer) + ")";
    return Parse::kBad;
  }
  if (r.remaining() < length + 4) return Parse::kIncomplete;
  const size_t header_size = r.position();
  r.Bytes(static_cast<size_t>(length));
  const size_t crc_at = r.position();
  uint32_t crc = r.U32();
  if (!ChecksumMatches(buffer_.data() + pos, crc_at, crc)) {
    *problem = "packet checksum mismatch (type " + std::to_string(type) + ", node " + std::to_string(node) +
               ", layer " + std::to_string(layer) + ")";
    return Parse::kBad;
  }
  packet->type = type;
  packet->node = static_cast<uint32_t>(node);
  packet->layer = static_cast<uint32_t>(layer);
  packet->payload.assign(buffer_.begin() + static_cast<std::ptrdiff_t>(pos + header_size),
                         buffer_.begin() + static_cast<std::ptrdiff_t>(pos + crc_at));
  *end = pos + crc_at + 4;
  return Parse::kOk;
}

PacketReader::Result PacketReader::Next(Packet* packet, std::string* problem) {
  if (buffer_.empty()) return Result::kNeedMore;
  size_t end = 0;
  std::string why;
  Parse p = TryParse(0, packet, &end, &why);
  if (p == Parse::kOk) {
    Drop(end);
    return Result::kPacket;
  }
  if (p == Parse::kIncomplete && !finished_) return Result::kNeedMore;
  // Damaged (or, after Finish, truncated): skip to the next sync that starts
  // a packet that checks out, or that could still be completing.
  const uint64_t at = consumed_;
  size_t next = 1;
  for (; next + 1 < buffer_.size(); ++next) {
    if (buffer_[next] != kPacketSync[0] || buffer_[next + 1] != kPacketSync[1]) continue;
    Packet probe;
    size_t probe_end;
    std::string ignored;
    Parse q = TryParse(next, &probe, &probe_end, &ignored);
    if (q == Parse::kOk || (q == Parse::kIncomplete && !finished_)) break;
  }
  if (next + 1 >= buffer_.size()) {
    // No sync found; keep a last byte that may begin one still arriving.
    next = buffer_.size();
    if (!finished_ && next > 1 && buffer_.back() == kPacketSync[0]) --next;
  }
  *problem = (p == Parse::kIncomplete ? std::string("truncated packet") : why) + " at stream byte " + std::to_string(at) +
             "; skipped " + std::to_string(next) + " bytes";
  Drop(next);
  return Result::kDamaged;
}

bool PacketReader::Finish(std::string* problem) {
  finished_ = true;
  (void)problem;
  return !buffer_.empty();
}

}  // namespace vdpm
