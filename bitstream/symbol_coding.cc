#include "bitstream/symbol_coding.h"

#include <algorithm>

#include "draco/compression/config/compression_shared.h"
#include "draco/compression/entropy/symbol_decoding.h"
#include "draco/compression/entropy/symbol_encoding.h"
#include "draco/core/decoder_buffer.h"
#include "draco/core/encoder_buffer.h"
#include "draco/core/options.h"

namespace vdpm {

void WriteSymbolStream(const std::vector<uint32_t>& symbols, ByteWriter& out) {
  if (symbols.empty()) {
    out.Varint(0);
    return;
  }
  // Draco's coder builds tables as large as the largest symbol: large values
  // are escaped and follow as varints.
  std::vector<uint32_t> clamped(symbols.size());
  ByteWriter escapes;
  for (size_t i = 0; i < symbols.size(); ++i) {
    clamped[i] = std::min(symbols[i], kSymbolEscape);
    if (symbols[i] >= kSymbolEscape) escapes.Varint(symbols[i] - kSymbolEscape);
  }
  draco::EncoderBuffer buffer;
  draco::Options options;
  draco::SetSymbolEncodingCompressionLevel(&options, 10);
  draco::EncodeSymbols(clamped.data(), static_cast<int>(clamped.size()), 1, &options, &buffer);
  ByteWriter body;
  body.Varint(buffer.size());
  body.Bytes(buffer.data(), buffer.size());
  body.Bytes(escapes.bytes());
  out.Varint(body.size());
  out.Bytes(body.bytes());
}

std::vector<uint32_t> ReadSymbolStream(ByteReader& in, size_t count) {
  uint64_t length = in.VarintAtMost(in.remaining(), "symbol stream length");
  const uint8_t* bytes = in.Bytes(static_cast<size_t>(length));
  if (!in.ok()) return {};
  if (count == 0) {
    if (length != 0) in.Fail("symbol stream holds bytes but no symbols");
    return {};
  }
  if (length == 0) {
    in.Fail("symbol stream is empty but symbols are expected");
    return {};
  }
  ByteReader body(bytes, static_cast<size_t>(length));
  uint64_t coded_length = body.VarintAtMost(body.remaining(), "symbol stream coded length");
  const uint8_t* coded = body.Bytes(static_cast<size_t>(coded_length));
  if (!body.ok() || coded_length == 0) {
    in.Fail("malformed symbol stream");
    return {};
  }
  // Spec section 13, Limits: per byte of the coded part (escape bytes carry
  // no symbols), checked before allocating for them.
  if (count > kMaxSymbolsPerByte * coded_length) {
    in.Fail("symbol stream too short for " + std::to_string(count) + " symbols");
    return {};
  }
  std::vector<uint32_t> symbols(count);
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(coded), static_cast<size_t>(coded_length));
  // The symbol coding of Draco bitstream 2.2 (older versions code the
  // headers differently).
  buffer.set_bitstream_version(DRACO_BITSTREAM_VERSION(2, 2));
  if (!draco::DecodeSymbols(static_cast<uint32_t>(count), 1, &buffer, symbols.data())) {
    in.Fail("malformed symbol stream");
    return {};
  }
  for (uint32_t& v : symbols) {
    if (v > kSymbolEscape) {
      in.Fail("symbol above the escape value");
      return {};
    }
    if (v == kSymbolEscape) v = static_cast<uint32_t>(body.VarintAtMost(UINT32_MAX - kSymbolEscape, "escaped symbol") + kSymbolEscape);
  }
  if (!body.ok() || !body.at_end()) {
    in.Fail(body.ok() ? "symbol stream has trailing bytes" : "symbol stream: " + body.error());
    return {};
  }
  return symbols;
}

}  // namespace vdpm
