#include "codec/view/selection.h"

#include <algorithm>
#include <cstdlib>

namespace vdpm {
namespace {

bool ParseUint(const std::string& s, uint64_t* out) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  *out = std::strtoull(s.c_str(), nullptr, 10);
  return true;
}

}  // namespace

StatusOr<std::vector<int>> ParseSelection(const std::string& spec, const Hierarchy& h) {
  const uint32_t leaves = h.tree.leaf_count();
  std::vector<int> layers(leaves, -1);
  if (spec == "all" || spec == "base") {
    for (uint32_t leaf = 0; leaf < leaves; ++leaf) layers[leaf] = spec == "all" ? int(h.layer_count(leaf)) : 0;
    return layers;
  }
  if (spec.empty()) return Status::Error("--select is empty (give all, base or LEAF:LAYERS,...)");
  // Every comma separates two items: an empty one (",0:1", "0:1,") is an error.
  for (size_t start = 0, end; start <= spec.size(); start = end + 1) {
    end = std::min(spec.find(',', start), spec.size());
    const std::string item = spec.substr(start, end - start);
    size_t colon = item.find(':');
    uint64_t leaf, count = 0;
    if (colon == std::string::npos || !ParseUint(item.substr(0, colon), &leaf))
      return Status::Error("--select: '" + item + "' is not LEAF:LAYERS");
    if (leaf >= leaves) return Status::Error("--select: no leaf " + std::to_string(leaf) + " (the file has " + std::to_string(leaves) + ")");
    std::string l = item.substr(colon + 1);
    if (l == "full") count = h.layer_count(leaf);
    else if (!ParseUint(l, &count)) return Status::Error("--select: '" + l + "' is not a layer count or 'full'");
    if (count > h.layer_count(leaf))
      return Status::Error("--select: leaf " + std::to_string(leaf) + " has " + std::to_string(h.layer_count(leaf)) +
                           " layers, " + std::to_string(count) + " requested");
    if (layers[leaf] != -1) return Status::Error("--select: leaf " + std::to_string(leaf) + " listed twice");
    layers[leaf] = static_cast<int>(count);
  }
  return layers;
}

}  // namespace vdpm
