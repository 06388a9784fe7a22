// mesh_convert IN OUT: reads a mesh with its attributes (any format
// ReadMeshFile reads) and writes it with WriteMesh (.ply, .obj, .glb), so
// that attribute I/O can be checked without the codec (examples/gltf_test.sh).
// Prints the reader's notes and warnings and the attributes kept on stderr.
#include <cstdio>
#include <string>

#include "codec/io/mesh_io.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: mesh_convert IN OUT.ply|OUT.obj|OUT.glb\n");
    return 1;
  }
  vdpm::ReadReport report;
  auto mesh = vdpm::ReadMeshFile(argv[1], &report);
  if (!mesh.ok()) {
    std::fprintf(stderr, "mesh_convert: %s\n", mesh.status().message().c_str());
    return 1;
  }
  for (const std::string& n : report.notes) std::fprintf(stderr, "mesh_convert: note: %s\n", n.c_str());
  for (const std::string& w : report.warnings) std::fprintf(stderr, "mesh_convert: warning: %s\n", w.c_str());
  std::string kept;
  for (const std::string& a : vdpm::AttributeNames(mesh.value())) kept += (kept.empty() ? "" : ", ") + a;
  vdpm::Status st = vdpm::CheckOutputPath(argv[2], {argv[1]});
  if (st.ok()) st = vdpm::WriteMesh(argv[2], mesh.value());
  if (!st.ok()) {
    std::fprintf(stderr, "mesh_convert: %s\n", st.message().c_str());
    return 1;
  }
  std::printf("%s: %zu vertices, %zu triangles, %s -> %s\n", argv[1], mesh->positions.size(), mesh->triangles.size(),
              kept.empty() ? "no attributes" : kept.c_str(), argv[2]);
  return 0;
}
