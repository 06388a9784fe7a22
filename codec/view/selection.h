// The `--select` language of `vdpm decode`: `all` (every leaf at full
// resolution), `base` (every leaf at its base), or a comma list of
// LEAF:LAYERS with LAYERS a number or `full`; leaves not listed are left out.
// An empty selection, or an empty item in the list, is an error.
#pragma once

#include <string>
#include <vector>

#include "bitstream/status.h"
#include "codec/coding/hierarchy.h"

namespace vdpm {

// Returns one entry per leaf: -1 (absent) or a layer count.
StatusOr<std::vector<int>> ParseSelection(const std::string& spec, const Hierarchy& hierarchy);

}  // namespace vdpm
