// glTF 2.0 in and out, through Debian's tinygltf (libtinygltf-dev) for the
// JSON and container, Draco for KHR_draco_mesh_compression and meshoptimizer
// for EXT_meshopt_compression.
//
// Reading (.gltf with its buffers and images beside it or embedded as data
// URIs, .glb): every triangle primitive of every mesh instance of the
// default scene (or of scene 0; without scenes, every mesh once), merged
// into one Mesh with the node transforms applied (normals by the inverse
// transpose, renormalized; winding flipped under a mirroring transform).
// ReadReport::notes says how many instances and primitives were merged.
// Kept: POSITION, NORMAL, COLOR_0 (RGB or RGBA), TEXCOORD_0 (v flipped to
// point up, codec/io/mesh.h), any accessor type (float, or normalized or plain
// integers, as KHR_mesh_quantization allows), indices of any integer type,
// triangle strips and fans (as triangles), the material of each primitive
// (metallic-roughness factors, emission, alpha mode, double-sidedness, the
// base colour texture's encoded image). Warned about and left out: point and
// line primitives, further texture coordinate and colour sets, primitives
// lacking an attribute the others have (that attribute is dropped), a
// texture on another texture coordinate set, required extensions not
// applied (KHR_texture_transform, ...).
// Untrusted input: every accessor, buffer view and buffer range is checked
// before it is read; a meshopt-compressed view may decode to at most 256
// times its compressed size (the codec's own ratio is below that), checked
// before allocating; sparse accessors and accessors without a buffer view
// are an error; so are out-of-range indices and NaN values. Errors are one
// line, starting "glTF: ".
#pragma once

#include <string>
#include <vector>

#include "bitstream/status.h"
#include "codec/io/mesh.h"
#include "codec/io/mesh_io.h"

namespace vdpm {

// Parses a .gltf (JSON) or .glb (binary, told by its magic) file's bytes;
// `base_dir` is where its external buffers and images are found.
StatusOr<Mesh> ParseGltf(const std::string& bytes, const std::string& base_dir, ReadReport* report = nullptr);

// A glTF 2.0 binary (.glb) of `mesh`: one node, one mesh, one primitive per
// (leaf, material) pair in leaf order (every face in one primitive without
// `face_leaf`), each primitive's leaf in its `extras` ({"leaf": id}).
// Attributes: POSITION (float, with bounds), NORMAL
// (renormalized, as glTF requires unit normals; a zero or non-finite normal
// becomes +z), COLOR_0 (float RGB or RGBA, clamped to 0..1), TEXCOORD_0 (v
// flipped back), vertices split at per-corner values (mesh_io.h's
// SplitWedges); uint32 indices. Materials are written with their factors
// and, where the mesh has texture coordinates, their base colour textures
// (images embedded as the input had them). Requires ValidateMesh(mesh).
StatusOr<std::string> FormatGlb(const Mesh& mesh, const std::vector<uint32_t>& face_leaf);

}  // namespace vdpm
