// Test tool for cli_test.sh: a copy of a .vdpm file with fields of its
// hierarchy changed and every checksum recomputed, so that only the
// decoder's checks of those fields stand between the file and its output.
//
//   craft_hierarchy IN.vdpm OUT.vdpm [origin=X,Y,Z] [step=S] [vertex_count=N] [extra_split=LEAF]
//
// extra_split: the leaf's first layer claims one vertex split more than its
// chunk codes (the counts after it move along), so the chunk fails to decode.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "codec/io/file_io.h"
#include "codec/testing/test_support.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fputs("usage: craft_hierarchy IN.vdpm OUT.vdpm [origin=X,Y,Z] [step=S] [vertex_count=N] [extra_split=LEAF]\n",
               stderr);
    return 1;
  }
  auto file = vdpm::ReadFileBytes(argv[1]);
  if (!file.ok()) {
    std::fprintf(stderr, "%s\n", file.status().message().c_str());
    return 1;
  }
  bool ok = true;
  auto crafted = vdpm::test::Recrafted(file.value(), [&](vdpm::Hierarchy& h) {
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      const std::string value = a.substr(a.find('=') + 1);
      if (a.rfind("origin=", 0) == 0)
        ok = ok && std::sscanf(value.c_str(), "%lf,%lf,%lf", &h.grid.origin[0], &h.grid.origin[1], &h.grid.origin[2]) == 3;
      else if (a.rfind("step=", 0) == 0) h.grid.step = std::strtod(value.c_str(), nullptr);
      else if (a.rfind("vertex_count=", 0) == 0) h.vertex_count = std::strtoull(value.c_str(), nullptr, 10);
      else if (a.rfind("extra_split=", 0) == 0) {
        const unsigned long leaf = std::strtoul(value.c_str(), nullptr, 10);
        ok = ok && leaf < h.leaf_layers.size() && h.leaf_layers[leaf].size() > 1;
        if (!ok) continue;
        for (size_t l = 1; l < h.leaf_layers[leaf].size(); ++l) {
          h.leaf_layers[leaf][l].vertex_count += 1;
          h.leaf_layers[leaf][l].face_count += 2;
        }
        h.vertex_count += 1;
        h.face_count += 2;
      } else {
        ok = false;
      }
    }
  });
  if (!ok || crafted.empty()) {
    std::fputs("craft_hierarchy: bad field or input\n", stderr);
    return 1;
  }
  vdpm::Status st = vdpm::WriteOutputFile(argv[2], crafted);
  if (!st.ok()) std::fprintf(stderr, "%s\n", st.message().c_str());
  return st.ok() ? 0 : 1;
}
