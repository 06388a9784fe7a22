// libFuzzer target: any bytes as a .vdpm file. Opens it, inspects every
// chunk, and decodes a few selections; must never crash, hang or read out of
// bounds, whatever the input.
#include <cstddef>
#include <cstdint>

#include "codec/decoding/decoder.h"
#include "codec/decoding/inspect.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)vdpm::InspectFile(data, size);
  auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(data, size));
  if (!d.ok()) return 0;
  vdpm::Decoder& dec = *d.value();
  std::vector<int> sel(dec.leaf_count(), 0);
  (void)dec.Select(sel);
  for (uint32_t leaf = 0; leaf < sel.size(); ++leaf) sel[leaf] = dec.layer_count(leaf);
  (void)dec.Select(sel);
  (void)dec.Mesh();
  for (uint32_t leaf = 0; leaf < sel.size(); leaf += 2) sel[leaf] = vdpm::Decoder::kAbsent;
  (void)dec.Select(sel);
  (void)dec.Mesh();
  return 0;
}
