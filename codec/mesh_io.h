// Reading OBJ, OFF, PLY (ASCII and binary) and STL (ASCII and binary) into a
// triangle mesh, and writing PLY and OBJ.
//
// Readers triangulate polygons as fans and check indices and coordinates;
// they never weld, repair or drop anything (mesh_repair.h does that, with
// warnings). Any malformed input gives an error naming the file's problem and
// where it is, never a crash; declared counts are checked against the file's
// size before anything is allocated.
#pragma once

#include <string>
#include <vector>

#include "bitstream/status.h"
#include "codec/file_io.h"
#include "codec/mesh.h"

namespace vdpm {

// Picks the format from the extension (.obj .off .ply .stl, any case).
StatusOr<Mesh> ReadMeshFile(const std::string& path);

// Parsers on in-memory file contents, one per format.
StatusOr<Mesh> ParseObj(const std::string& text);
StatusOr<Mesh> ParseOff(const std::string& text);
StatusOr<Mesh> ParsePly(const std::string& bytes);
StatusOr<Mesh> ParseStl(const std::string& bytes);

// Writes positions, triangles and a per-face leaf id. PLY: binary little
// endian, a face property `int leaf`. OBJ: faces of each leaf under
// `g leaf_<id>`. Written by WriteOutputFile (file_io.h): all or nothing to
// a new or regular file, directly to a device or FIFO, never replacing
// anything else.
Status WriteMeshFile(const std::string& path, const std::vector<float>& positions,
                     const std::vector<uint32_t>& indices, const std::vector<uint32_t>& face_leaf);

}  // namespace vdpm
