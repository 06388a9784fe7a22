// Writes the hostile inputs of issue 14 (codec/testing/hostile_inputs.h) to a
// directory, for bench/hostile_check.sh; with --base-seeds, base chunks for
// the fuzz_base target (scripts/fuzz.sh) instead.
//
// usage: make_hostile OUT_DIR | make_hostile --base-seeds OUT_DIR
#include <cstdio>
#include <fstream>
#include <string>

#include "codec/testing/hostile_inputs.h"

namespace {

bool Write(const std::string& path, const vdpm::hostile::Bytes& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  namespace h = vdpm::hostile;
  if (argc == 3 && std::string(argv[1]) == "--base-seeds") {
    // fuzz_base's input: a byte for the leaf count and grid bits, then the
    // chunk. 12-bit grid: (12 - 1) << 3, plus leaves - 1.
    const std::string dir = argv[2];
    bool ok = true;
    int i = 0;
    for (const auto& [leaves, chunk] : h::BaseChunks(h::Ball(2))) {
      h::Bytes seed = {static_cast<uint8_t>((11 << 3) + leaves - 1)};
      seed.insert(seed.end(), chunk.begin(), chunk.end());
      ok = ok && Write(dir + "/base_" + std::to_string(i++), seed);
    }
    h::Bytes claim = {11 << 3};
    const h::Bytes file = h::DracoFaceClaim(512, 1);
    const auto chunks = h::BaseChunks(file);
    claim.insert(claim.end(), chunks[0].second.begin(), chunks[0].second.end());
    ok = ok && Write(dir + "/base_claim", claim);
    return ok ? 0 : 1;
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_hostile OUT_DIR | make_hostile --base-seeds OUT_DIR\n");
    return 1;
  }
  const std::string dir = argv[1];
  const h::Bytes ball = h::Ball(2);
  const h::FileAndStream many = h::ManyLeavesRepeatedPacket(35, 3, 1000);  // 42875 leaves
  const h::Bytes ball_stream = h::FullStream(ball);
  const bool ok = Write(dir + "/draco_faces_256.vdpm", h::DracoFaceClaim(200000, 1)) &&
                  Write(dir + "/draco_faces_32.vdpm", h::DracoFaceClaim(200000, 2)) &&
                  Write(dir + "/layer_claim_151.vdpm", h::LayerSplitClaim(300000)) &&
                  Write(dir + "/many_leaves.vdpm", many.file) && Write(dir + "/many_leaves_repeats.vdps", many.stream) &&
                  Write(dir + "/resync_bait_1m.vdps", h::ResyncBait(ball, 1 << 20)) &&
                  Write(dir + "/junk_before_header.vdps", h::JunkBeforeHeader(ball)) &&
                  Write(dir + "/root_base_count.vdpm", h::RootBaseCountOffByOne()) &&
                  Write(dir + "/leaf_base_broken.vdpm", h::LeafBaseBroken()) && Write(dir + "/ball.vdpm", ball) &&
                  Write(dir + "/ball_forged.vdps", h::WithForgedBasePacket(ball_stream));
  if (!ok) {
    std::fprintf(stderr, "make_hostile: cannot write to %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
