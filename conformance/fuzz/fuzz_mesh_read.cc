// libFuzzer target: any bytes as an input mesh (the encoder's untrusted
// input). The first byte picks the reader (OBJ, OFF, PLY, STL, glTF); the
// rest is the file. A mesh a reader accepts must pass ValidateMesh, and
// formatting it as PLY, OBJ and .glb must succeed (what `vdpm encode` and
// `vdpm decode -o` rely on). glTF external URIs resolve in a directory that
// does not exist, so the target never reads the machine's files.
#include <cstddef>
#include <cstdint>
#include <string>

#include "codec/io/gltf_io.h"
#include "codec/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  vdpm::ReadReport report;
  vdpm::StatusOr<vdpm::Mesh> mesh = vdpm::Status::Error("unread");
  switch (data[0] % 5) {
    case 0: mesh = vdpm::ParseObj(bytes, &report); break;
    case 1: mesh = vdpm::ParseOff(bytes); break;
    case 2: mesh = vdpm::ParsePly(bytes, &report); break;
    case 3: mesh = vdpm::ParseStl(bytes); break;
    case 4: mesh = vdpm::ParseGltf(bytes, "/nonexistent-vdpm-fuzz-dir", &report); break;
  }
  if (!mesh.ok()) return 0;
  if (!vdpm::ValidateMesh(mesh.value()).ok()) __builtin_trap();
  if (mesh->triangles.size() > 100000) return 0;  // formatting is linear; keep runs fast
  for (const char* ext : {".ply", ".obj", ".glb"})
    if (!vdpm::FormatMesh(ext, mesh.value(), {}).ok()) __builtin_trap();
  return 0;
}
