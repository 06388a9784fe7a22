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
  start_ += n;
  consumed_ += n;
  // Discard the consumed front once it is half the buffer: each byte moves
  // at most once on average.
  if (start_ < 4096 || start_ < buffer_.size() / 2) return;
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
  if (prefix_at_ >= start_) {
    prefix_at_ -= start_;
  } else if (prefix_at_ + prefix_.size() > start_ + 1) {
    prefix_.erase(prefix_.begin(), prefix_.begin() + static_cast<std::ptrdiff_t>(start_ - prefix_at_));
    prefix_at_ = 0;
  } else {
    prefix_.clear();
  }
  start_ = 0;
}

uint32_t PacketReader::RangeCrc(size_t a, size_t b) {
  const size_t from = start_ + a, to = start_ + b;
  if (prefix_.empty() || from < prefix_at_) {
    prefix_.assign(1, 0);  // the CRC of no bytes
    prefix_at_ = from;
  }
  while (prefix_at_ + prefix_.size() <= to) {
    const size_t at = prefix_at_ + prefix_.size() - 1;
    prefix_.push_back(Crc32cExtend(prefix_.back(), &buffer_[at], 1));
    ++checksummed_;
  }
  return Crc32cOfSuffix(prefix_[to - prefix_at_], prefix_[from - prefix_at_], to - from);
}

PacketReader::Parse PacketReader::TryParse(size_t pos, Packet* packet, size_t* end, std::string* problem) {
  const size_t avail = unread() - pos;
  const uint8_t* at = buffer_.data() + start_ + pos;
  ByteReader r(at, avail);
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
  if (r.remaining() < length + 4) return Parse::kIncomplete;
  const size_t header_size = r.position();
  r.Bytes(static_cast<size_t>(length));
  const size_t crc_at = r.position();
  uint32_t crc = r.U32();
  // Prefix CRCs once resynchronisation has started them (a packet found by
  // a probe, or one still arriving when the probe ran, is not read again),
  // else the packet's own bytes: each packet of an intact stream once.
  bool matches;
  if (!packet || (!prefix_.empty() && prefix_at_ <= start_ + pos)) {
    matches = RangeCrc(pos, pos + crc_at) == crc || !kChecksumsEnforced;
  } else {
    matches = ChecksumMatches(at, crc_at, crc);
    checksummed_ += crc_at;
  }
  if (!matches) {
    *problem = "packet checksum mismatch (type " + std::to_string(type) + ", node " + std::to_string(node) +
               ", layer " + std::to_string(layer) + ")";
    return Parse::kBad;
  }
  *end = pos + crc_at + 4;
  if (!packet) return Parse::kOk;
  packet->type = type;
  packet->node = static_cast<uint32_t>(node);
  packet->layer = static_cast<uint32_t>(layer);
  packet->payload.assign(at + header_size, at + crc_at);
  return Parse::kOk;
}

PacketReader::Result PacketReader::Next(Packet* packet, std::string* problem) {
  if (unread() == 0) return Result::kNeedMore;
  size_t end = 0;
  std::string why;
  Parse p = TryParse(0, packet, &end, &why);
  if (p == Parse::kOk) {
    Drop(end);
    return Result::kPacket;
  }
  if (p == Parse::kIncomplete && !finished_) return Result::kNeedMore;
  // Damaged (or, after Finish, truncated): skip to the next sync that starts
  // a packet that checks out, or that could still be completing. Each
  // candidate costs its header and O(log n) for its checksum (RangeCrc);
  // the bytes skipped are never looked at again.
  const uint64_t at = consumed_;
  const uint8_t* data = buffer_.data() + start_;
  const size_t size = unread();
  size_t next = 1;
  while (next + 1 < size) {
    const void* v = std::memchr(data + next, kPacketSync[0], size - 1 - next);
    if (!v) {
      next = size - 1;
      break;
    }
    next = static_cast<size_t>(static_cast<const uint8_t*>(v) - data);
    if (data[next + 1] == kPacketSync[1]) {
      size_t probe_end;
      std::string ignored;
      Parse q = TryParse(next, nullptr, &probe_end, &ignored);
      if (q == Parse::kOk || (q == Parse::kIncomplete && !finished_)) break;
    }
    ++next;
  }
  if (next + 1 >= size) {
    // No sync found; keep a last byte that may begin one still arriving.
    next = size;
    if (!finished_ && next > 1 && data[size - 1] == kPacketSync[0]) --next;
  }
  *problem = (p == Parse::kIncomplete ? std::string("truncated packet") : why) + " at stream byte " + std::to_string(at) +
             "; skipped " + std::to_string(next) + " bytes";
  Drop(next);
  return Result::kDamaged;
}

bool PacketReader::Finish(std::string* problem) {
  finished_ = true;
  (void)problem;
  return unread() != 0;
}

}  // namespace vdpm
