#include "bitstream/crc32c.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace vdpm {
namespace {

TEST(Crc32c, MatchesStandardCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(Crc32c(reinterpret_cast<const uint8_t*>(check), std::strlen(check)), 0xE3069283u);
  EXPECT_EQ(Crc32c(nullptr, 0), 0u);
}

TEST(Crc32c, DetectsSingleBitFlip) {
  uint8_t data[64];
  for (int i = 0; i < 64; ++i) data[i] = static_cast<uint8_t>(i * 7);
  uint32_t good = Crc32c(data, sizeof data);
  data[31] ^= 0x10;
  EXPECT_NE(Crc32c(data, sizeof data), good);
}

}  // namespace
}  // namespace vdpm

// PacketReader's resynchronisation takes a range's CRC from prefix CRCs.
TEST(Crc32c, ExtendAndSuffixAgreeWithWholeRange) {
  std::vector<uint8_t> bytes(1000);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(i * 37 + 11);
  for (size_t a : {size_t(0), size_t(1), size_t(17), size_t(500)})
    for (size_t b : {a, a + 1, a + 9, size_t(1000)}) {
      const uint32_t whole = vdpm::Crc32c(bytes.data(), b), prefix = vdpm::Crc32c(bytes.data(), a);
      EXPECT_EQ(vdpm::Crc32cExtend(prefix, bytes.data() + a, b - a), whole);
      EXPECT_EQ(vdpm::Crc32cOfSuffix(whole, prefix, b - a), vdpm::Crc32c(bytes.data() + a, b - a)) << a << " " << b;
    }
}
