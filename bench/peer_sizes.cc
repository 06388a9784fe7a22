// The peers' sizes for bench/sizes.sh, on the same repaired input vdpm codes:
//  * Draco single-rate at -cl 10 and -cl 7, positions at QBITS;
//  * OpenMesh's progressive mesh: the Decimater (quadric error) records every
//    collapse with ModProgMeshT and writes a .pm file (float positions, 24
//    bytes a vertex split), raw and after zstd -19;
//  * meshoptimizer's vertex and index codecs with zstd -19, positions at QBITS.
// Prints "draco_cl10 draco_cl7 pm pm_zstd vertex_splits meshopt_zstd" in bytes.
// usage: peer_sizes INPUT QBITS
#include <cstdio>
#include <cstdlib>

#include "draco_peer.h"
#include "meshopt_peer.h"
#include "openmesh_peer.h"
#include "repaired_input.h"
#include "zstd_bytes.h"

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: peer_sizes INPUT QBITS\n"), 1;
  const int qbits = std::atoi(argv[2]);
  auto mesh = ReadRepairedMesh(argv[1]);
  if (!mesh.ok()) return std::fprintf(stderr, "%s\n", mesh.status().message().c_str()), 1;
  auto pm = OpenMeshEncodePm(mesh.value());
  if (!pm.ok()) return std::fprintf(stderr, "%s\n", pm.status().message().c_str()), 1;
  auto player = PmPlayer::Open(pm.value());
  if (!player.ok()) return std::fprintf(stderr, "%s\n", player.status().message().c_str()), 1;
  const size_t splits = player.value()->split_count();
  const size_t zsize = Zstd19(pm.value()).size();
  std::printf("%zu %zu %zu %zu %zu %zu\n", DracoEncodeMesh(mesh.value(), 10, qbits).size(),
              DracoEncodeMesh(mesh.value(), 7, qbits).size(), pm->size(), zsize, splits,
              MeshoptEncodeMesh(mesh.value(), qbits).bytes());
  return 0;
}
