// Draco single-rate encoding of a whole mesh, the peer vdpm is measured
// against: Edgebreaker at `level` (draco_encoder's -cl, speed 10 - level),
// positions quantized to `qbits` over the bounding box (draco_encoder -qp).
#pragma once

#include <vector>

#include "codec/io/mesh.h"

std::vector<char> DracoEncodeMesh(const vdpm::Mesh& mesh, int level, int qbits);
