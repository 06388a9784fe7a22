#include "zstd_bytes.h"

#include <zstd.h>

std::vector<uint8_t> Zstd19(const uint8_t* data, size_t size) {
  std::vector<uint8_t> out(ZSTD_compressBound(size));
  out.resize(ZSTD_compress(out.data(), out.size(), data, size, 19));
  return out;
}

bool Unzstd(const std::vector<uint8_t>& in, std::vector<uint8_t>* out) {
  const unsigned long long size = ZSTD_getFrameContentSize(in.data(), in.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN) return false;
  out->resize(size);
  return !ZSTD_isError(ZSTD_decompress(out->data(), out->size(), in.data(), in.size()));
}
