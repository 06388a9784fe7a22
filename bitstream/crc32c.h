// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the per-chunk
// checksum of spec/vdpm-format.md. Crc32c("123456789") == 0xE3069283.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vdpm {

uint32_t Crc32c(const uint8_t* data, size_t size);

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
