// StreamDecoder: decodes .vdps streams (spec/vdpm-format.md, "Streams") as
// their bytes arrive, from any transport, in pieces of any size.
//
//   vdpm::StreamDecoder dec;
//   while (n = read(fd, buf, sizeof buf)) dec.Feed(buf, n);  // applies packets as they complete
//   dec.Finish();
//   vdpm::DecodedMesh mesh = dec.Mesh();
//
// Every complete packet is checked (its own checksum, then the chunk's
// length and checksum from the file's directory) and applied at once: a
// leaf appears when its base (or an ancestor's merged base) arrives and
// refines with each further layer, through the same incremental Decoder as
// files use. A damaged or truncated packet is reported in problems() and
// skipped; the packets after it still apply unless they depend on what was
// lost (a layer waits for the layers before it; a leaf without a base
// waits). Several streams of one file can be fed one after another.
//
// Packets before the stream header are held and judged against the
// directory when it arrives; a packet that fails its chunk's length or
// checksum is rejected (reported as such) and a later good copy of that
// chunk is accepted; a repeat of a chunk held changes nothing. A stream set
// that ends with no header received is rejected as a whole (has_header()
// false, Mesh() empty). A header packet that is refused (node or layer not
// 0, a payload that breaks the spec's rules) is reported and ignored
// wherever it comes; one that would be accepted and differs from the first
// names another file and stops decoding (status()).
//
// Time: linear in the bytes fed (resynchronisation included: see
// PacketReader), plus the chunks' decoding; each accepted packet refreshes
// only the leaves it serves (a base chunk: the leaves under its node; a
// layer chunk: its leaf), never every leaf. Memory: the Decoder's bound
// (decoder.h) for the chunks received, plus the packets held, plus five
// bytes per byte of a stretch being resynchronised (buffer and prefix
// checksums).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bitstream/packet.h"
#include "codec/decoding/decoder.h"

namespace vdpm {

class StreamDecoder {
 public:
  StreamDecoder();
  ~StreamDecoder();

  void Feed(const uint8_t* data, size_t size);
  // The stream (or the last of several) has ended.
  void Finish();

  // A problem that stops decoding altogether (a header packet from another
  // file), or ok.
  const Status& status() const { return fatal_; }
  // One line per rejected packet, and one per round of leaves that could not
  // be decoded.
  const std::vector<std::string>& problems() const { return problems_; }
  // Packets rejected, and leaves whose received chunks did not decode (they
  // keep what did, e.g. fewer layers), so far.
  size_t packets_rejected() const { return problems_.size() - leaf_problem_lines_; }
  size_t leaves_failed() const { return leaves_failed_; }
  bool has_header() const { return decoder_ != nullptr; }
  // The leaves received so far, each at the layers received.
  DecodedMesh Mesh() const;
  // Valid once has_header().
  const Decoder& decoder() const { return *decoder_; }

 private:
  class Received;
  static std::string Describe(const Packet& packet);
  static StatusOr<std::unique_ptr<Decoder>> JudgeHeader(const Packet& packet, Received** received);
  void Apply(Packet packet);
  // Judges a packet against the directory and keeps it; false when it is
  // rejected or a repeat.
  bool Accept(Packet packet);
  // The layers `leaf` can have from what is held: 1 .. l all usable.
  uint32_t WantedLayers(uint32_t leaf) const;
  void Refresh(const std::vector<uint32_t>& leaves);

  PacketReader reader_;
  std::unique_ptr<Decoder> decoder_;
  Received* received_ = nullptr;  // owned by decoder_ once it exists
  std::vector<Packet> held_;      // packets that came before the header
  std::vector<uint8_t> header_payload_;
  std::vector<std::string> problems_;
  size_t leaf_problem_lines_ = 0, leaves_failed_ = 0;
  std::vector<bool> failed_;  // per leaf: counted in leaves_failed_
  Status fatal_;
};

}  // namespace vdpm
