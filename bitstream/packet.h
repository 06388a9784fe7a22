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

 private:
  enum class Parse { kOk, kIncomplete, kBad };
  Parse TryParse(size_t pos, Packet* packet, size_t* end, std::string* problem) const;
  void Drop(size_t n);

  std::vector<uint8_t> buffer_;
  uint64_t consumed_ = 0;  // stream offset of buffer_[0]
  bool finished_ = false;
};

}  // namespace vdpm
