// zstd at level 19 for the peers that bench/ sends through it (meshoptimizer's
// codecs, OpenMesh's .pm), and back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

std::vector<uint8_t> Zstd19(const uint8_t* data, size_t size);
inline std::vector<uint8_t> Zstd19(const std::vector<uint8_t>& in) { return Zstd19(in.data(), in.size()); }

// False when `in` is not one zstd frame that records its size.
bool Unzstd(const std::vector<uint8_t>& in, std::vector<uint8_t>* out);
