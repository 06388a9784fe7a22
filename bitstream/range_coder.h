// Adaptive binary range coding (spec/vdpm-format.md section 5, "Range-coded
// data"): the carry-propagating range coder of LZMA with 11-bit adaptive bit
// probabilities (adapting on a schedule), plus the three integer codes built
// on it that the format uses. The models live with the caller, which says
// where they start (a layer chunk's carry on from the leaf's previous layer,
// codec/coding/layer_coding.h).
//
// RangeDecoder never reads outside its buffer: past the end it reads zero
// bytes (the encoder leaves trailing zeros out), and beyond the first
// kRangeTailBytes of them sets a sticky overrun flag, which callers check
// once after a structure (as with ByteReader). Every decode call terminates
// in a bounded number of steps whatever the bytes.
#pragma once

#include <cstddef>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vdpm {

// Section 5.2's constants: 11-bit probabilities, renormalising below 2^24.
constexpr int kRangeProbabilityBits = 11;
constexpr uint32_t kRangeProbabilityOne = 1u << kRangeProbabilityBits;
constexpr uint32_t kRangeTop = 1u << 24;
// A decoder reads up to this many zero bytes past the end of the data: the
// encoder leaves the zeros its flush ends with out.
constexpr size_t kRangeTailBytes = 4;

// The probability, in 1/2048ths, that the next bit is 0, and how often the
// model has adapted (counted up to kSettledUses).
struct BitModel {
  uint16_t p0 = 1024;
  uint8_t uses = 0;
};

// Section 5.2's adaptation schedule: a model adapts fast while it knows
// little and ever more finely as it learns (shift 2 for its first 2
// updates, 3 for the next 4, 4 for the next 24, 5 for the next 96, then 6).
// Measured against a fixed shift of 4 (12-bit, K=2, L=3): full
// transmission cow -2.3%, bunny -1.4%, dragon -2.0%.
constexpr uint8_t kSettledUses = 126;
struct AdaptSchedule {
  uint8_t shift[kSettledUses + 1];
  uint8_t next[kSettledUses + 1];  // uses + 1, saturating
  constexpr AdaptSchedule() : shift(), next() {
    for (int n = 0; n <= kSettledUses; ++n) {
      shift[n] = n < 2 ? 2 : n < 6 ? 3 : n < 30 ? 4 : n < kSettledUses ? 5 : 6;
      next[n] = static_cast<uint8_t>(n < kSettledUses ? n + 1 : n);
    }
  }
};
inline constexpr AdaptSchedule kAdaptSchedule{};
// The shift of m's next update; counts the update.
inline int AdaptShift(BitModel& m) {
  const uint8_t n = m.uses;
  m.uses = kAdaptSchedule.next[n];
  return kAdaptSchedule.shift[n];
}

// Models for an unsigned adaptive Exp-Golomb code (spec 5.3): u + 1 written
// as k leading bits in unary, an adaptive first bit below the leading one,
// and the remaining k - 1 bits uncoded.
struct UIntModel {
  static constexpr int kMaxPrefix = 31;  // so u + 1 < 2^31
  BitModel prefix[kMaxPrefix];
  BitModel first[kMaxPrefix];
};

// Models for a signed value: zero or not, sign, then |v| - 1 as a UInt.
struct SIntModel {
  BitModel zero, sign;
  UIntModel magnitude;
};

// Models for a value of `bits` bits (at most kMaxTreeBits) coded MSB first,
// each bit's model picked by the bits above it.
struct TreeModel {
  static constexpr int kMaxTreeBits = 4;
  BitModel node[1 << kMaxTreeBits];
};

class RangeEncoder {
 public:
  void Bit(BitModel& m, uint32_t bit);
  // `count` (at most 32) bits of `value`, MSB first, each with probability 1/2.
  void Direct(uint32_t value, int count);
  // u must be below 2^31 - 1.
  void UInt(UIntModel& m, uint32_t u);
  // |v| must be below 2^31 - 1.
  void SInt(SIntModel& m, int32_t v);
  // value must be below 2^bits, bits at most TreeModel::kMaxTreeBits.
  void Tree(TreeModel& m, int bits, uint32_t value);
  // Flushes and returns the coded bytes; the encoder is spent afterwards.
  std::vector<uint8_t> Finish();

 private:
  void ShiftLow();
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t pending_ = 1;  // bytes waiting for a possible carry, cache included
  bool first_ = true;     // LZMA's always-zero first byte is not written
  std::vector<uint8_t> out_;
};

class RangeDecoder {
 public:
  RangeDecoder(const uint8_t* data, size_t size);

  uint32_t Bit(BitModel& m);
  uint32_t Direct(int count);
  // Sets invalid() and returns 0 when the unary prefix reaches
  // UIntModel::kMaxPrefix ones.
  uint32_t UInt(UIntModel& m);
  int32_t SInt(SIntModel& m);
  uint32_t Tree(TreeModel& m, int bits);

  // From now on, adds the information content of each decoded bit,
  // -log2(its probability), to *sink (nullptr: stop). For cost reports.
  void set_information_sink(double* sink) { sink_ = sink; }

  // True once a read went more than kRangeTailBytes past the end of the data.
  bool overrun() const { return overrun_; }
  // True once an integer code was longer than any encoder writes.
  bool invalid() const { return invalid_; }
  // Whether every byte was consumed, with at most kRangeTailBytes zeros
  // read past the end: a well-formed piece of range-coded data is read to
  // its end.
  bool at_end() const { return !overrun_ && pos_ >= size_; }

 private:
  uint8_t NextByte();
  void Normalize();
  // Out of line, so the per-bit path stays free of branches on the bit.
  [[gnu::noinline]] void AddInformation(uint32_t bit, uint32_t p0);
  const uint8_t* data_;
  size_t size_, pos_ = 0;
  uint32_t range_ = 0xFFFFFFFFu, code_ = 0;
  bool overrun_ = false, invalid_ = false;
  double* sink_ = nullptr;
};

// The decoder's per-bit steps, inline: they run for every coded bit.
inline uint8_t RangeDecoder::NextByte() {
  if (pos_ < size_) return data_[pos_++];
  if (++pos_ - size_ > kRangeTailBytes) overrun_ = true;
  return 0;
}

inline void RangeDecoder::Normalize() {
  // One step is enough after any bit: range >= 2^24 before it, and each
  // outcome keeps at least (range >> 11) * 15 of it (probabilities stay in
  // 15 .. 2033), which one shift of 8 bits lifts back above 2^24.
  if (range_ < kRangeTop) {
    range_ <<= 8;
    code_ = (code_ << 8) | NextByte();
  }
}

inline uint32_t RangeDecoder::Bit(BitModel& m) {
  // Branch-free: the outcome of a well-modelled bit is unpredictable, and a
  // mispredicted branch costs more than computing both sides.
  const uint32_t p0 = m.p0, bound = (range_ >> kRangeProbabilityBits) * p0;
  const uint32_t bit = code_ >= bound;
  const uint32_t mask = 0u - bit;
  code_ -= bound & mask;
  // range - bound for a 1, bound for a 0; masks, not `bit ?`, which the
  // compiler turns into a branch (cachegrind: the decoder's most
  // mispredicted line).
  range_ = bound + ((range_ - 2 * bound) & mask);
  const int shift = AdaptShift(m);
  const uint32_t up = p0 + ((kRangeProbabilityOne - p0) >> shift);
  const uint32_t down = p0 - (p0 >> shift);
  m.p0 = static_cast<uint16_t>(up + ((down - up) & mask));
  if (sink_) AddInformation(bit, p0);
  Normalize();
  return bit;
}

}  // namespace vdpm
