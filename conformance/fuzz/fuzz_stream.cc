// libFuzzer target: any bytes as a .vdps stream, fed in two pieces.
#include <cstddef>
#include <cstdint>

#include "codec/decoding/stream_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vdpm::StreamDecoder dec;
  size_t half = size / 2;
  dec.Feed(data, half);
  dec.Feed(data + half, size - half);
  dec.Finish();
  (void)dec.Mesh();
  return 0;
}
