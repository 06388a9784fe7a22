// Entropy coding of integer symbol sequences with Draco's rANS symbol coder
// (draco/compression/entropy/symbol_encoding.h, bitstream 2.2). The coded
// form is the "symbol stream" of spec/vdpm-format.md: varint stream_length,
// then varint coded_length, Draco's coded bytes, and one varint per escaped
// symbol. An empty sequence is coded as stream_length 0.
#pragma once

#include <cstdint>
#include <vector>

#include "bitstream/byte_io.h"

namespace vdpm {

// Symbols at or above this value are coded as it, and their excess follows
// the rANS bytes as a varint.
constexpr uint32_t kSymbolEscape = 0xFFFF;

// Appends the symbol stream for `symbols` to `out`. Any uint32 symbol.
void WriteSymbolStream(const std::vector<uint32_t>& symbols, ByteWriter& out);

// The most symbols a stream may hold per byte of coded data. Draco's rANS
// codes with 12-bit probabilities, so a symbol costs at least
// log2(4096/4095) bits: about 22700 symbols a byte at the very most. A
// decoder refuses larger counts before allocating, which bounds its memory
// by a multiple of the input.
constexpr uint64_t kMaxSymbolsPerByte = 32768;

// Reads a symbol stream that holds exactly `count` symbols. Fails the reader
// (and returns an empty vector) when the stream is truncated, malformed, or
// decodes to a different count. Never allocates more than `count` symbols, so
// callers must bound `count` by what the enclosing structure can hold.
std::vector<uint32_t> ReadSymbolStream(ByteReader& in, size_t count);

// Zigzag maps for signed residuals.
inline uint32_t ZigZag(int32_t v) {
  return (static_cast<uint32_t>(v) << 1) ^ static_cast<uint32_t>(v >> 31);
}
inline int32_t UnZigZag(uint32_t u) { return static_cast<int32_t>((u >> 1) ^ (~(u & 1) + 1)); }

}  // namespace vdpm
