// Embedding the decoder: open a .vdpm file, bring every leaf in at its base,
// then refine one layer at a time, printing how much each step fetched.
// usage: decode_progressively IN.vdpm
#include <cstdio>

#include "codec/decoding/decoder.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: decode_progressively IN.vdpm\n");
    return 1;
  }
  auto source = vdpm::FileSource::Open(argv[1]);
  if (!source.ok()) return std::fprintf(stderr, "%s\n", source.status().message().c_str()), 1;
  auto opened = vdpm::Decoder::Open(std::move(source.value()));
  if (!opened.ok()) return std::fprintf(stderr, "%s\n", opened.status().message().c_str()), 1;
  vdpm::Decoder& decoder = *opened.value();
  std::vector<int> layers(decoder.leaf_count(), 0);
  uint32_t max_layers = 0;
  for (uint32_t leaf = 0; leaf < decoder.leaf_count(); ++leaf) max_layers = std::max(max_layers, decoder.layer_count(leaf));
  for (uint32_t step = 0; step <= max_layers; ++step) {
    for (uint32_t leaf = 0; leaf < decoder.leaf_count(); ++leaf) layers[leaf] = std::min<int>(step, decoder.layer_count(leaf));
    vdpm::Status st = decoder.Select(layers);
    if (!st.ok()) return std::fprintf(stderr, "%s\n", st.message().c_str()), 1;
    vdpm::DecodedMesh mesh = decoder.Mesh();
    std::printf("layers %2u: %7zu faces, %9llu bytes fetched so far\n", step, mesh.face_count(),
                (unsigned long long)decoder.stats().bytes_fetched);
  }
  return 0;
}
