// Writes the hostile inputs of issue 14 (codec/hostile_inputs.h) to a
// directory, for bench/hostile_check.sh.
//
// usage: make_hostile OUT_DIR
#include <cstdio>
#include <fstream>
#include <string>

#include "codec/hostile_inputs.h"

namespace {

bool Write(const std::string& path, const vdpm::hostile::Bytes& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_hostile OUT_DIR\n");
    return 1;
  }
  namespace h = vdpm::hostile;
  const std::string dir = argv[1];
  const h::Bytes ball = h::Ball(2);
  const h::FileAndStream many = h::ManyLeavesRepeatedPacket(35, 3, 1000);  // 42875 leaves
  const bool ok = Write(dir + "/draco_faces_256.vdpm", h::DracoFaceClaim(200000)) &&
                  Write(dir + "/layer_claim_151.vdpm", h::LayerSplitClaim(300000)) &&
                  Write(dir + "/many_leaves.vdpm", many.file) && Write(dir + "/many_leaves_repeats.vdps", many.stream) &&
                  Write(dir + "/resync_bait_1m.vdps", h::ResyncBait(ball, 1 << 20)) &&
                  Write(dir + "/junk_before_header.vdps", h::JunkBeforeHeader(ball)) &&
                  Write(dir + "/root_base_count.vdpm", h::RootBaseCountOffByOne()) &&
                  Write(dir + "/leaf_base_broken.vdpm", h::LeafBaseBroken()) && Write(dir + "/ball.vdpm", ball);
  if (!ok) {
    std::fprintf(stderr, "make_hostile: cannot write to %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
