// The canonical form of a decoded mesh and its hash (spec/vdpm-format.md,
// section 13, "Canonical form"): what conformance vectors record, so that
// two decoders that agree on the mesh agree on the hash whatever their
// vertex and face order.
#pragma once

#include <cstdint>
#include <string>

#include "codec/decoding/decoder.h"

namespace vdpm {

// FNV-1a 64 of the canonical byte string, as 16 lowercase hex digits.
std::string CanonicalHash(const DecodedMesh& mesh);

}  // namespace vdpm
