// Draco single-rate encoding of a whole mesh, the peer vdpm is measured
// against: Edgebreaker at `level` (draco_encoder's -cl, speed 10 - level),
// positions quantized to `qbits` over the bounding box (draco_encoder -qp).
#pragma once

#include <vector>

#include "codec/io/mesh.h"

std::vector<char> DracoEncodeMesh(const vdpm::Mesh& mesh, int level, int qbits);

// The same with the mesh's attributes, as draco_encoder -qp qbits -qn 10 -qt
// 12 -qg 8 codes them: float NORMAL, COLOR and TEX_COORD attributes, one Draco
// point per distinct (vertex, values) of the corners, so seams stay seams.
std::vector<char> DracoEncodeMeshWithAttributes(const vdpm::Mesh& mesh, int level, int qbits);
