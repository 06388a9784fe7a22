// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the per-chunk
// checksum of spec/vdpm-format.md. Crc32c("123456789") == 0xE3069283.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vdpm {

uint32_t Crc32c(const uint8_t* data, size_t size);

}  // namespace vdpm
