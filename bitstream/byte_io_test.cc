#include "bitstream/byte_io.h"

#include <gtest/gtest.h>

namespace vdpm {
namespace {

TEST(ByteIo, RoundTripsFixedWidthAndVarints) {
  ByteWriter w;
  w.U8(0xAB);
  w.U16(0xBEEF);
  w.U32(0xDEADBEEF);
  w.U64(0x0123456789ABCDEFull);
  w.F32(-1.5f);
  const uint64_t values[] = {0, 1, 127, 128, 300, 16383, 16384, UINT32_MAX, UINT64_MAX};
  for (uint64_t v : values) w.Varint(v);
  const int64_t signed_values[] = {0, -1, 1, -64, 64, INT64_MIN, INT64_MAX};
  for (int64_t v : signed_values) w.SignedVarint(v);

  ByteReader r(w.bytes());
  EXPECT_EQ(r.U8(), 0xAB);
  EXPECT_EQ(r.U16(), 0xBEEF);
  EXPECT_EQ(r.U32(), 0xDEADBEEFu);
  EXPECT_EQ(r.U64(), 0x0123456789ABCDEFull);
  EXPECT_EQ(r.F32(), -1.5f);
  for (uint64_t v : values) EXPECT_EQ(r.Varint(), v);
  for (int64_t v : signed_values) EXPECT_EQ(r.SignedVarint(), v);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.at_end());
}

TEST(ByteIo, LittleEndianLayout) {
  ByteWriter w;
  w.U32(0x04030201);
  w.Varint(300);
  EXPECT_EQ(w.bytes(), (std::vector<uint8_t>{1, 2, 3, 4, 0xAC, 0x02}));
}

TEST(ByteIo, ReadPastEndIsStickyError) {
  std::vector<uint8_t> two = {1, 2};
  ByteReader r(two);
  EXPECT_EQ(r.U32(), 0u);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.U8(), 0u);  // stays failed, does not read byte 1
  EXPECT_EQ(r.error(), "unexpected end of data");
}

TEST(ByteIo, RejectsMalformedVarints) {
  std::vector<uint8_t> non_minimal = {0x80, 0x00};
  ByteReader a(non_minimal);
  a.Varint();
  EXPECT_EQ(a.error(), "non-minimal varint");

  std::vector<uint8_t> overflow(9, 0xFF);
  overflow.push_back(0x02);
  ByteReader b(overflow);
  b.Varint();
  EXPECT_EQ(b.error(), "varint overflows 64 bits");

  std::vector<uint8_t> unterminated = {0x80, 0x80};
  ByteReader c(unterminated);
  c.Varint();
  EXPECT_FALSE(c.ok());

  ByteWriter w;
  w.Varint(10);
  ByteReader d(w.bytes());
  d.VarintAtMost(9, "count");
  EXPECT_EQ(d.error(), "count out of range (10 > 9)");
}

}  // namespace
}  // namespace vdpm
