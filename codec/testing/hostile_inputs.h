// Hostile inputs for issue 14, findings 1 to 6: files and streams built by
// program with every checksum valid (CRC-32C is public, so checksums are no
// defence against a crafted file), for the tests (codec/testing/hostile_test.cc),
// the per-command memory and time check (bench/hostile_check.sh, through
// the make_hostile tool) and the fuzz seeds. Nothing here is hand-made
// bytes: each input is a real encoding with one field changed the way the
// finding describes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace vdpm::hostile {

using Bytes = std::vector<uint8_t>;

// Finding 1: a one-leaf file of `format_version` whose base chunk holds
// `draco_bytes` bytes of Draco data declaring the most faces per byte spec
// section 10 allows (version 1: 256, version 2: 32), Draco's symbol count
// set to match, the rest zeros; the hierarchy agrees with the claim.
Bytes DracoFaceClaim(size_t draco_bytes, uint16_t format_version);

// Finding 2: a one-leaf file whose single layer chunk is `layer_bytes`
// bytes of junk and whose hierarchy record claims 151 vertex splits per
// byte of it (within the decoder's bound of 160).
Bytes LayerSplitClaim(size_t layer_bytes);

// Finding 3, the hostile form: a file of k^levels leaves (a tetrahedron:
// nearly all of them empty) and a stream of its header followed by
// `repeats` copies of its smallest chunk's packet.
struct FileAndStream {
  Bytes file, stream;
};
FileAndStream ManyLeavesRepeatedPacket(uint32_t k, uint32_t levels, uint32_t repeats);

// Finding 4: a stream of `size` bytes after a valid header packet: a
// would-be packet header every 8 bytes, each claiming a payload up to the
// end of the stream, none with a valid checksum.
Bytes ResyncBait(const Bytes& file, size_t size);

// Finding 5: a junk root-base packet (its own checksum valid, its bytes
// not the file's) followed by the intact full stream of `file`.
Bytes JunkBeforeHeader(const Bytes& file);

// Finding 6: a file (the BALL sphere, k = 2, levels = 2) whose root
// base_vertex_count
// is one more than the root's base chunk holds.
Bytes RootBaseCountOffByOne();
// Finding 6: the same file with leaf 0's own base chunk broken (a
// trailing byte, checksums fresh): decoding the full selection never reads
// it (it uses the root's merged base), so only a full check or a server
// about to send it finds it.
Bytes LeafBaseBroken();
// Finding 6: `stream` with the payload of its first base packet changed
// (its own checksum recomputed): a receiver rejects that packet against
// the directory.
Bytes WithForgedBasePacket(const Bytes& stream);

// Every base chunk of `file` with the number of leaves under its node.
std::vector<std::pair<uint32_t, Bytes>> BaseChunks(const Bytes& file);

// The stream of all of `file` at full resolution (Server::TransmitAll).
Bytes FullStream(const Bytes& file);

// A valid file: the BALL sphere (38 x 21), k = 2, `levels` levels.
Bytes Ball(uint32_t levels);

}  // namespace vdpm::hostile
