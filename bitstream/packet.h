// Stream packets (spec/vdpm-format.md, "Streams"): self-delimiting,
// checksummed carriers of .vdpm chunks, so that a stream can be cut, sent
// over any transport and decoded as it arrives.
//
//   sync "VP" | type u8 | node varint | layer varint | length varint |
//   payload | CRC-32C u32 of everything before it in the packet
//
// PacketReader takes bytes in pieces of any size and yields whole packets.
// A packet whose checksum fails is reported and skipped, and reading goes on
// at the next sync that starts a valid packet, so one damaged packet never
// takes the rest of the stream with it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vdpm {

constexpr uint8_t kPacketSync[2] = {'V', 'P'};
constexpr uint64_t kMaxPacketPayload = uint64_t(1) << 32;

struct Packet {
  uint8_t type = 0;  // the chunk kind it carries: 1 stream header, 2 base, 3 layer
  uint32_t node = 0;
  uint32_t layer = 0;
  std::vector<uint8_t> payload;
};

void WritePacket(const Packet& packet, std::vector<uint8_t>* out);

class PacketReader {
 public:
  enum class Result { kPacket, kDamaged, kNeedMore };

  // Appends stream bytes.
  void Push(const uint8_t* data, size_t size);
  // The next packet, a report of damage (`*problem` says what and where; the
  // damaged bytes are skipped), or kNeedMore when the buffered bytes end
  // inside a packet.
  Result Next(Packet* packet, std::string* problem);
  // Call when the stream has ended: the bytes still buffered are a truncated
  // or damaged packet; skips them (recovering any valid packet inside) and
  // reports. Next() then yields those packets; returns false when nothing
  // was left over.
  bool Finish(std::string* problem);

  uint64_t bytes_consumed() const { return consumed_; }
  // Bytes read to compute checksums so far: at most about twice the bytes
  // pushed, however the stream is damaged (the tests hold it to that).
  uint64_t bytes_checksummed() const { return checksummed_; }

 private:
  enum class Parse { kOk, kIncomplete, kBad };
  // Parses the packet at unread offset `pos`. With `packet` null (a probe
  // during resynchronisation) nothing is copied.
  Parse TryParse(size_t pos, Packet* packet, size_t* end, std::string* problem);
  // The CRC-32C of unread bytes [a, b), from prefix CRCs extended as far as
  // needed: each byte is read once however many candidates cover it.
  uint32_t RangeCrc(size_t a, size_t b);
  void Drop(size_t n);
  size_t unread() const { return buffer_.size() - start_; }

  // Time: linear in the bytes pushed. Packets are read in place (start_
  // moves; the consumed front is discarded once it is half the buffer), and
  // resynchronisation checks each candidate sync's header first and its
  // checksum in O(log n) from prefix CRCs, so no byte is read again for
  // each candidate that covers it (issue 14, finding 4: every candidate
  // checksummed over the rest of the stream made resynchronisation
  // quadratic).
  std::vector<uint8_t> buffer_;
  size_t start_ = 0;         // buffer_[start_] is the first unread byte
  uint64_t consumed_ = 0;    // stream offset of buffer_[start_]
  // prefix_[i] = CRC-32C of buffer_[prefix_at_ .. prefix_at_ + i), computed
  // only while resynchronising.
  std::vector<uint32_t> prefix_;
  size_t prefix_at_ = 0;
  uint64_t checksummed_ = 0;
  bool finished_ = false;
};

}  // namespace vdpm
