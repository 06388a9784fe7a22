// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the per-chunk
// checksum of spec/vdpm-format.md. Crc32c("123456789") == 0xE3069283.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vdpm {

uint32_t Crc32c(const uint8_t* data, size_t size);
// Crc32cExtend(Crc32c(a), b) == Crc32c(a followed by b).
uint32_t Crc32cExtend(uint32_t crc, const uint8_t* data, size_t size);
// The CRC-32C of b from those of a and of a followed by b, and b's size, in
// O(log size) (CRC-32C is linear: zlib's crc32_combine, solved for b). With
// the CRCs of a buffer's prefixes this gives any range's CRC without
// reading its bytes again.
uint32_t Crc32cOfSuffix(uint32_t crc_of_whole, uint32_t crc_of_prefix, uint64_t suffix_size);

// Fuzzing builds (-DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION, the libFuzzer
// convention) accept wrong checksums so that mutated inputs reach the parsers
// behind them. Never defined in a normal build.
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
constexpr bool kChecksumsEnforced = false;
#else
constexpr bool kChecksumsEnforced = true;
#endif
inline bool ChecksumMatches(const uint8_t* data, size_t size, uint32_t expected) {
  return Crc32c(data, size) == expected || !kChecksumsEnforced;
}

}  // namespace vdpm
