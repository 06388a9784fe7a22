#include "repaired_input.h"

#include "codec/io/mesh_io.h"
#include "codec/io/mesh_repair.h"

vdpm::StatusOr<vdpm::Mesh> ReadRepairedMesh(const std::string& path) {
  auto input = vdpm::ReadMeshFile(path);
  if (!input.ok()) return input.status();
  vdpm::RepairReport report;
  return vdpm::RepairMesh(input.value(), &report);
}
