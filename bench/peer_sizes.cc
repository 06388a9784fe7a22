// The peers' sizes for bench/sizes.sh, on the same repaired input vdpm codes:
//  * Draco single-rate at -cl 10 and -cl 7, positions at QBITS;
//  * OpenMesh's progressive mesh: the Decimater (quadric error) records every
//    collapse with ModProgMeshT and writes a .pm file (float positions, 24
//    bytes a vertex split), raw and after zstd -19;
//  * meshoptimizer's vertex and index codecs with zstd -19, positions at QBITS.
// Prints "draco_cl10 draco_cl7 pm pm_zstd vertex_splits meshopt_zstd" in bytes.
// usage: peer_sizes INPUT QBITS SCRATCH.pm
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModProgMeshT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <zstd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "draco_peer.h"
#include "repaired_input.h"
#include "meshopt_peer.h"

struct Traits : OpenMesh::DefaultTraits {
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

int main(int argc, char** argv) {
  if (argc != 4) return std::fprintf(stderr, "usage: peer_sizes INPUT QBITS SCRATCH.pm\n"), 1;
  const int qbits = std::atoi(argv[2]);
  const char* pm_path = argv[3];
  auto mesh = ReadRepairedMesh(argv[1]);
  if (!mesh.ok()) return std::fprintf(stderr, "%s\n", mesh.status().message().c_str()), 1;
  TriMesh tm;
  std::vector<TriMesh::VertexHandle> vh;
  for (const vdpm::Vec3& p : mesh->positions) vh.push_back(tm.add_vertex(TriMesh::Point(p[0], p[1], p[2])));
  for (const vdpm::Triangle& t : mesh->triangles) tm.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
  OpenMesh::Decimater::DecimaterT<TriMesh> decimater(tm);
  OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
  OpenMesh::Decimater::ModProgMeshT<TriMesh>::Handle progressive;
  decimater.add(quadric);
  decimater.add(progressive);
  decimater.initialize();
  size_t splits = decimater.decimate_to(1);
  if (!decimater.module(progressive).write(pm_path)) return std::fprintf(stderr, "cannot write %s\n", pm_path), 1;
  std::ifstream in(pm_path, std::ios::binary);
  std::string pm((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string z(ZSTD_compressBound(pm.size()), '\0');
  size_t zsize = ZSTD_compress(&z[0], z.size(), pm.data(), pm.size(), 19);
  std::printf("%zu %zu %zu %zu %zu %zu\n", DracoEncodeMesh(mesh.value(), 10, qbits).size(),
              DracoEncodeMesh(mesh.value(), 7, qbits).size(), pm.size(), zsize, splits,
              MeshoptEncodeMesh(mesh.value(), qbits).bytes());
  return 0;
}
