#include "bitstream/crc32c.h"

#include <array>

namespace vdpm {
namespace {

std::array<uint32_t, 256> MakeTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    table[i] = c;
  }
  return table;
}

constexpr uint32_t kPolynomial = 0x82F63B78u;

// a * b modulo the polynomial, bit-reflected (x^0 is the top bit). `a` must
// be nonzero.
uint32_t MultiplyModP(uint32_t a, uint32_t b) {
  uint32_t m = 1u << 31, p = 0;
  for (;;) {
    if (a & m) {
      p ^= b;
      if ((a & (m - 1)) == 0) break;
    }
    m >>= 1;
    b = b & 1 ? (b >> 1) ^ kPolynomial : b >> 1;
  }
  return p;
}

// x^(2^k) modulo the polynomial, k = 0 .. 63.
std::array<uint32_t, 64> MakePowers() {
  std::array<uint32_t, 64> powers{};
  powers[0] = 1u << 30;  // x^1
  for (int k = 1; k < 64; ++k) powers[k] = MultiplyModP(powers[k - 1], powers[k - 1]);
  return powers;
}

}  // namespace

uint32_t Crc32cExtend(uint32_t crc, const uint8_t* data, size_t size) {
  static const std::array<uint32_t, 256> table = MakeTable();
  crc ^= 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

uint32_t Crc32c(const uint8_t* data, size_t size) { return Crc32cExtend(0, data, size); }

uint32_t Crc32cOfSuffix(uint32_t crc_of_whole, uint32_t crc_of_prefix, uint64_t suffix_size) {
  static const std::array<uint32_t, 64> powers = MakePowers();
  // crc(a b) = crc(a) * x^(8 |b|) + crc(b): the pre- and post-conditioning
  // cancel. x^(8n) as a product of x^(2^k) over n's bits, from k = 3.
  uint32_t shift = 1u << 31;
  for (int k = 3; suffix_size != 0; suffix_size >>= 1, ++k)
    if (suffix_size & 1) shift = MultiplyModP(powers[k & 63], shift);
  return MultiplyModP(shift, crc_of_prefix) ^ crc_of_whole;
}

}  // namespace vdpm
