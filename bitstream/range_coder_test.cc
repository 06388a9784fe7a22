#include "bitstream/range_coder.h"

#include <gtest/gtest.h>

#include <random>

namespace vdpm {
namespace {

// A mixed sequence of every kind of call, replayed by the decoder.
struct Script {
  std::vector<int> kind;
  std::vector<int64_t> value;
};

Script RandomScript(uint32_t seed, size_t n) {
  std::mt19937 rng(seed);
  std::geometric_distribution<int32_t> geo(0.05);
  Script s;
  for (size_t i = 0; i < n; ++i) {
    const int kind = static_cast<int>(rng() % 5);
    int64_t v = 0;
    switch (kind) {
      case 0: v = rng() % 10 == 0; break;                     // skewed bit
      case 1: v = rng() & 0xFFFFF; break;                     // 20 direct bits
      case 2: v = geo(rng); break;                            // UInt
      case 3: v = (rng() & 1 ? 1 : -1) * int64_t(geo(rng)); break;  // SInt
      case 4: v = rng() % 11; break;                          // 4-bit tree
    }
    s.kind.push_back(kind);
    s.value.push_back(v);
  }
  // The extremes of each code.
  s.kind.insert(s.kind.end(), {2, 3, 3, 1});
  s.value.insert(s.value.end(), {(int64_t(1) << 31) - 2, (int64_t(1) << 31) - 2, -((int64_t(1) << 31) - 2), 0xFFFFF});
  return s;
}

struct Models {
  BitModel bit;
  UIntModel u;
  SIntModel s;
  TreeModel t;
};

std::vector<uint8_t> Encode(const Script& s) {
  RangeEncoder e;
  Models m;
  for (size_t i = 0; i < s.kind.size(); ++i) switch (s.kind[i]) {
      case 0: e.Bit(m.bit, static_cast<uint32_t>(s.value[i])); break;
      case 1: e.Direct(static_cast<uint32_t>(s.value[i]), 20); break;
      case 2: e.UInt(m.u, static_cast<uint32_t>(s.value[i])); break;
      case 3: e.SInt(m.s, static_cast<int32_t>(s.value[i])); break;
      case 4: e.Tree(m.t, 4, static_cast<uint32_t>(s.value[i])); break;
    }
  return e.Finish();
}

int64_t DecodeOne(RangeDecoder& d, Models& m, int kind) {
  switch (kind) {
    case 0: return d.Bit(m.bit);
    case 1: return d.Direct(20);
    case 2: return d.UInt(m.u);
    case 3: return d.SInt(m.s);
    default: return d.Tree(m.t, 4);
  }
}

TEST(RangeCoder, RoundTripsEveryCodeAndEndsExactlyAtTheLastByte) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    const Script s = RandomScript(seed, 200 * seed);
    const std::vector<uint8_t> bytes = Encode(s);
    RangeDecoder d(bytes.data(), bytes.size());
    Models m;
    for (size_t i = 0; i < s.kind.size(); ++i) ASSERT_EQ(DecodeOne(d, m, s.kind[i]), s.value[i]) << seed << " " << i;
    EXPECT_TRUE(d.at_end()) << seed;
    EXPECT_FALSE(d.invalid());
  }
}

TEST(RangeCoder, SkewedBitsCostFarLessThanABit) {
  RangeEncoder e;
  BitModel m;
  std::mt19937 rng(3);
  for (int i = 0; i < 10000; ++i) e.Bit(m, rng() % 50 == 0);
  // H(0.02) is 0.14 bits; adaptation costs a little more.
  EXPECT_LT(e.Finish().size() * 8, 10000u * 0.2);
}

TEST(RangeCoder, ModelsAdaptOnTheSpecsScheduleAndStayInBounds) {
  // Spec 5.2: shift 2 for the first 2 updates, 3 for the next 4, 4 for the
  // next 24, 5 for the next 96, then 6. Zeros from 1024: 1280, 1472, then
  // +72 (shift 3).
  RangeEncoder enc;
  BitModel m;
  enc.Bit(m, 0);
  EXPECT_EQ(m.p0, 1280);
  enc.Bit(m, 0);
  EXPECT_EQ(m.p0, 1472);
  enc.Bit(m, 0);
  EXPECT_EQ(m.p0, 1544);
  for (int i = 3; i < 30; ++i) enc.Bit(m, 1);
  const uint16_t before = m.p0;
  enc.Bit(m, 1);  // the 31st update: shift 5
  EXPECT_EQ(m.p0, before - (before >> 5));
  // Any sequence keeps p0 within 15 .. 2033 (what section 11's bound on
  // splits per byte relies on).
  std::mt19937 rng(3);
  for (int run = 0; run < 50; ++run) {
    BitModel x;
    const uint32_t bias = rng() % 1001;
    for (int i = 0; i < 3000; ++i) {
      enc.Bit(x, rng() % 1000 < bias);
      ASSERT_GE(x.p0, 15);
      ASSERT_LE(x.p0, 2033);
    }
  }
}

TEST(RangeCoder, EmptyInputCodesToNoBytes) {
  RangeEncoder e;
  EXPECT_TRUE(e.Finish().empty());
  RangeDecoder d(nullptr, 0);
  EXPECT_TRUE(d.at_end());
}

TEST(RangeCoder, TheFlushIsShortAndItsTrailingZerosAreImplied) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    const Script s = RandomScript(100 + seed, 50 * seed);
    const std::vector<uint8_t> bytes = Encode(s);
    ASSERT_FALSE(bytes.empty());
    // The encoder leaves out the zeros a decoder reads past the end, so
    // the data never ends in one unless more than four were flushed.
    EXPECT_NE(bytes.back(), 0) << seed;
    // The flush ends on a multiple of 2^24, so at least three zeros were
    // left out: writing them out changes nothing. More than four zeros
    // after the data are bytes left over.
    for (size_t extra = 0; extra <= kRangeTailBytes + 1; ++extra) {
      std::vector<uint8_t> padded = bytes;
      padded.insert(padded.end(), extra, 0);
      RangeDecoder d(padded.data(), padded.size());
      Models m;
      bool same = true;
      for (size_t i = 0; i < s.kind.size(); ++i) same = same && DecodeOne(d, m, s.kind[i]) == s.value[i];
      EXPECT_TRUE(same) << seed << " " << extra;
      if (extra <= 3) {
        EXPECT_TRUE(d.at_end()) << seed << " " << extra;
      } else if (extra > kRangeTailBytes) {
        EXPECT_FALSE(d.at_end()) << seed << " " << extra;
      }
    }
  }
}

TEST(RangeCoder, TruncationIsAnOverrunNotARead) {
  const Script s = RandomScript(5, 500);
  std::vector<uint8_t> bytes = Encode(s);
  bytes.resize(bytes.size() / 2);
  RangeDecoder d(bytes.data(), bytes.size());
  Models m;
  for (size_t i = 0; i < s.kind.size(); ++i) DecodeOne(d, m, s.kind[i]);
  EXPECT_TRUE(d.overrun());
  EXPECT_FALSE(d.at_end());
}

TEST(RangeCoder, ReadingLessThanWasWrittenIsNotAtEnd) {
  const Script s = RandomScript(6, 500);
  const std::vector<uint8_t> bytes = Encode(s);
  RangeDecoder d(bytes.data(), bytes.size());
  Models m;
  for (size_t i = 0; i + 100 < s.kind.size(); ++i) DecodeOne(d, m, s.kind[i]);
  EXPECT_FALSE(d.at_end());
}

TEST(RangeCoder, AnOverlongIntegerPrefixIsInvalid) {
  // All-0xFF data decodes as 1 bits for as long as the models allow.
  const std::vector<uint8_t> bytes(64, 0xFF);
  RangeDecoder d(bytes.data(), bytes.size());
  UIntModel m;
  EXPECT_EQ(d.UInt(m), 0u);
  EXPECT_TRUE(d.invalid());
}

}  // namespace
}  // namespace vdpm
