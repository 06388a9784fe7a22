// The input every bench tool gives every codec: the file read and repaired
// exactly as `vdpm encode` repairs it (welded, pinches split, degenerate and
// duplicate faces dropped), so that the peers code the mesh vdpm codes.
#pragma once

#include <string>

#include "bitstream/status.h"
#include "codec/io/mesh.h"

vdpm::StatusOr<vdpm::Mesh> ReadRepairedMesh(const std::string& path);
