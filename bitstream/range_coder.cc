#include "bitstream/range_coder.h"


namespace vdpm {

// ----- encoder -----

void RangeEncoder::ShiftLow() {
  // The top byte of low is final unless a carry may still reach it; bytes
  // of 0xFF wait in pending_ until it is known whether one does.
  if (static_cast<uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const uint8_t carry = static_cast<uint8_t>(low_ >> 32);
    uint8_t byte = cache_;
    do {
      if (!first_) out_.push_back(static_cast<uint8_t>(byte + carry));
      first_ = false;
      byte = 0xFF;
    } while (--pending_ != 0);
    cache_ = static_cast<uint8_t>(low_ >> 24);
  }
  ++pending_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void RangeEncoder::Bit(BitModel& m, uint32_t bit) {
  const uint32_t bound = (range_ >> kRangeProbabilityBits) * m.p0;
  const int shift = AdaptShift(m);
  if (bit == 0) {
    range_ = bound;
    m.p0 = static_cast<uint16_t>(m.p0 + ((kRangeProbabilityOne - m.p0) >> shift));
  } else {
    low_ += bound;
    range_ -= bound;
    m.p0 = static_cast<uint16_t>(m.p0 - (m.p0 >> shift));
  }
  while (range_ < kRangeTop) {
    range_ <<= 8;
    ShiftLow();
  }
}

void RangeEncoder::Direct(uint32_t value, int count) {
  for (int i = count - 1; i >= 0; --i) {
    range_ >>= 1;
    if ((value >> i) & 1) low_ += range_;
    while (range_ < kRangeTop) {
      range_ <<= 8;
      ShiftLow();
    }
  }
}

void RangeEncoder::UInt(UIntModel& m, uint32_t u) {
  const uint32_t w = u + 1;
  int k = 0;
  while ((w >> (k + 1)) != 0) ++k;
  for (int i = 0; i < k; ++i) Bit(m.prefix[i], 1);
  Bit(m.prefix[k], 0);
  if (k >= 1) {
    Bit(m.first[k], (w >> (k - 1)) & 1);
    Direct(w, k - 1);  // Direct writes only the low k - 1 bits
  }
}

void RangeEncoder::SInt(SIntModel& m, int32_t v) {
  Bit(m.zero, v != 0);
  if (v == 0) return;
  Bit(m.sign, v < 0);
  UInt(m.magnitude, static_cast<uint32_t>(v < 0 ? -int64_t(v) : int64_t(v)) - 1);
}

void RangeEncoder::Tree(TreeModel& m, int bits, uint32_t value) {
  uint32_t node = 1;
  for (int i = bits - 1; i >= 0; --i) {
    const uint32_t b = (value >> i) & 1;
    Bit(m.node[node], b);
    node = 2 * node + b;
  }
}

std::vector<uint8_t> RangeEncoder::Finish() {
  // Any value in [low, low + range) decodes the same, and a decoder reads
  // up to kRangeTailBytes zero bytes past the end (spec 5.2): flush the one
  // with the most trailing zero bytes and leave those out. range >= 2^24,
  // so a multiple of 2^24 is always in reach; the flush costs 1 or 2 bytes
  // instead of LZMA's 4.
  for (int zero_bits : {32, 24}) {
    const uint64_t mask = (uint64_t(1) << zero_bits) - 1;
    const uint64_t x = (low_ + mask) & ~mask;
    if (x - low_ < range_) {
      low_ = x;
      break;
    }
  }
  for (int i = 0; i < 5; ++i) ShiftLow();
  for (size_t i = 0; i < kRangeTailBytes && !out_.empty() && out_.back() == 0; ++i) out_.pop_back();
  return std::move(out_);
}

// ----- decoder -----

RangeDecoder::RangeDecoder(const uint8_t* data, size_t size) : data_(data), size_(size) {
  for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | NextByte();
}

void RangeDecoder::AddInformation(uint32_t bit, uint32_t p0) {
  *sink_ -= std::log2((bit ? kRangeProbabilityOne - p0 : p0) / double(kRangeProbabilityOne));
}

uint32_t RangeDecoder::Direct(int count) {
  uint32_t value = 0;
  for (int i = 0; i < count; ++i) {
    range_ >>= 1;
    const uint32_t bit = code_ >= range_;  // branch-free, as in Bit
    code_ -= range_ & (0u - bit);
    value = (value << 1) | bit;
    if (sink_) *sink_ += 1;
    Normalize();
  }
  return value;
}

uint32_t RangeDecoder::UInt(UIntModel& m) {
  int k = 0;
  while (Bit(m.prefix[k]) == 1) {
    if (++k == UIntModel::kMaxPrefix) {
      invalid_ = true;
      return 0;
    }
  }
  uint32_t w = 1;
  if (k >= 1) {
    w = (w << 1) | Bit(m.first[k]);
    w = (w << (k - 1)) | Direct(k - 1);
  }
  return w - 1;
}

int32_t RangeDecoder::SInt(SIntModel& m) {
  if (Bit(m.zero) == 0) return 0;
  const bool negative = Bit(m.sign) == 1;
  const int32_t magnitude = static_cast<int32_t>(UInt(m.magnitude)) + 1;
  return negative ? -magnitude : magnitude;
}

uint32_t RangeDecoder::Tree(TreeModel& m, int bits) {
  uint32_t node = 1;
  for (int i = 0; i < bits; ++i) node = 2 * node + Bit(m.node[node]);
  return node - (1u << bits);
}

}  // namespace vdpm
