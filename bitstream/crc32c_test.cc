#include "bitstream/crc32c.h"

#include <gtest/gtest.h>

#include <cstring>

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
