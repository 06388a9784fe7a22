// Issue 14, findings 1 to 6: hostile inputs (codec/testing/hostile_inputs.h, every
// checksum valid) against the decoder, the stream decoder, `info`'s check
// and the server. Memory is measured by this binary's own operator new
// (live and peak heap, and an allocation cap that throws std::bad_alloc as
// a limited allocator would); work by the decoders' counters, not by time.
#include "codec/testing/hostile_inputs.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <cstdlib>
#include <new>

#include "bitstream/byte_io.h"
#include "codec/coding/base_layer.h"
#include "codec/testing/test_support.h"
#include "codec/decoding/canonical.h"
#include "codec/decoding/decoder.h"
#include "codec/decoding/inspect.h"
#include "codec/view/server.h"
#include "codec/decoding/stream_decoder.h"

namespace {

std::atomic<size_t> g_live{0}, g_peak{0}, g_cap{SIZE_MAX};

void* Allocate(size_t size, size_t align) {
  if (size == 0) size = 1;
  if (g_live.load() + size > g_cap.load()) throw std::bad_alloc();
  void* p = align <= alignof(std::max_align_t) ? std::malloc(size) : std::aligned_alloc(align, (size + align - 1) / align * align);
  if (!p) throw std::bad_alloc();
  const size_t live = g_live += malloc_usable_size(p);
  for (size_t peak = g_peak.load(); live > peak && !g_peak.compare_exchange_weak(peak, live);) {
  }
  return p;
}

void Release(void* p) {
  if (!p) return;
  g_live -= malloc_usable_size(p);
  std::free(p);
}

}  // namespace

void* operator new(size_t size) { return Allocate(size, 0); }
void* operator new[](size_t size) { return Allocate(size, 0); }
void* operator new(size_t size, std::align_val_t align) { return Allocate(size, size_t(align)); }
void* operator new[](size_t size, std::align_val_t align) { return Allocate(size, size_t(align)); }
void* operator new(size_t size, const std::nothrow_t&) noexcept {
  try {
    return Allocate(size, 0);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](size_t size, const std::nothrow_t&) noexcept { return operator new(size, std::nothrow); }
void operator delete(void* p) noexcept { Release(p); }
void operator delete[](void* p) noexcept { Release(p); }
void operator delete(void* p, size_t) noexcept { Release(p); }
void operator delete[](void* p, size_t) noexcept { Release(p); }
void operator delete(void* p, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { Release(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { Release(p); }

namespace vdpm {
namespace {

using hostile::Bytes;

// Peak heap above what was live when it was made, while it lives; with a
// cap, allocations past `cap` bytes above that throw std::bad_alloc.
class HeapWatch {
 public:
  explicit HeapWatch(size_t cap = SIZE_MAX) : base_(g_live.load()) {
    g_peak = base_;
    if (cap != SIZE_MAX) g_cap = base_ + cap;
  }
  ~HeapWatch() { g_cap = SIZE_MAX; }
  size_t peak() const { return g_peak.load() - base_; }

 private:
  size_t base_;
};

std::unique_ptr<Decoder> Open(const Bytes& file) {
  auto d = Decoder::Open(std::make_unique<MemorySource>(file.data(), file.size()));
  EXPECT_TRUE(d.ok()) << d.status().message();
  return d.ok() ? std::move(d.value()) : nullptr;
}

std::vector<int> All(const Decoder& d) {
  std::vector<int> all(d.leaf_count());
  for (uint32_t leaf = 0; leaf < all.size(); ++leaf) all[leaf] = static_cast<int>(d.layer_count(leaf));
  return all;
}

std::string StreamHash(const std::vector<const Bytes*>& streams, StreamDecoder* dec) {
  for (const Bytes* s : streams) {
    dec->Feed(s->data(), s->size());
    dec->Finish();
  }
  return CanonicalHash(dec->Mesh());
}

// Finding 1: where the allocator refuses what a base chunk's Draco header
// declares, the chunk fails with an error; nothing escapes (it was
// std::bad_alloc out of Decoder::Select: SIGABRT under a memory limit).
TEST(HostileInput, DracoFaceClaimUnderAnAllocationCapIsAnError) {
  const Bytes file = hostile::DracoFaceClaim(200000, 1);  // Draco wants 1.2 GB
  auto d = Open(file);
  ASSERT_TRUE(d);
  Status st;
  {
    HeapWatch cap(64 << 20);
    st = d->Select(All(*d));
  }
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("out of memory"), std::string::npos) << st.message();
  // The same through `info`'s full check.
  HeapWatch cap(64 << 20);
  auto info = InspectFile(file.data(), file.size());
  EXPECT_FALSE(info.ok());
}

// Finding 1, the bound decoder.h states for a chunk Draco rejects: 9 KB
// per byte of the base chunk at version 1's 256 faces a byte (Draco's
// corner table and traversal arrays, 34 bytes per declared face, allocated
// before it reads the data), 1.1 KB at version 2's 32, and no more.
TEST(HostileInput, DracoFaceClaimStaysWithinTheStatedConstant) {
  for (uint16_t version : {1, 2}) {
    const Bytes file = hostile::DracoFaceClaim(20000, version);
    auto d = Open(file);
    ASSERT_TRUE(d);
    HeapWatch watch;
    EXPECT_FALSE(d->Select(All(*d)).ok());
    const size_t per_byte = version == 1 ? 9 * 1024 : 1152;
    EXPECT_LE(watch.peak(), per_byte * file.size() + (1 << 20)) << "version " << version << ": " << watch.peak();
  }
}

// Version 2's bound is 32 faces a Draco byte: version 1's claim of 256 a
// byte, rewritten as a version-2 file, is refused before Draco sees it.
TEST(HostileInput, Version2RefusesMoreThan32FacesPerDracoByte) {
  const Bytes v1 = hostile::DracoFaceClaim(1000, 1);
  const Bytes v2 = test::Recrafted(v1, [](Hierarchy& h) { h.format_version = 2; });
  ASSERT_FALSE(v2.empty());
  EXPECT_EQ(v2[4], 2);
  auto d = Open(v2);
  ASSERT_TRUE(d);
  Status st = d->Select(All(*d));
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("more than 32 faces per byte"), std::string::npos) << st.message();
  auto d1 = Open(v1);
  ASSERT_TRUE(d1);
  Status st1 = d1->Select(All(*d1));
  EXPECT_EQ(st1.message().find("faces per byte"), std::string::npos) << st1.message();
}

// Finding 2: a layer claiming 151 splits per byte of junk allocated for the
// claim (1.07 GB for 300 KB) before decoding a bit; now the mesh grows with
// what decodes, and the chunk fails at its first round.
TEST(HostileInput, LayerSplitClaimAllocatesOnlyWhatTheDataProves) {
  const Bytes file = hostile::LayerSplitClaim(300000);
  auto d = Open(file);
  ASSERT_TRUE(d);
  HeapWatch watch;
  Status st = d->Select(All(*d));
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("layer 1"), std::string::npos) << st.message();
  EXPECT_LE(watch.peak(), size_t(4) << 20) << watch.peak();
  // `info` decodes the layer the same way.
  HeapWatch info_watch;
  EXPECT_FALSE(InspectFile(file.data(), file.size()).ok());
  EXPECT_LE(info_watch.peak(), size_t(8) << 20) << info_watch.peak();
}

// Finding 3: every accepted packet re-selected every leaf (42875 leaves and
// 1000 repeats of one packet: 16-34 s). Now a repeat does nothing and a new
// chunk refreshes the leaves it serves: the decoder's work counter stays
// linear in the stream, not leaves x packets.
TEST(HostileInput, StreamRefreshesOnlyTheLeavesAPacketServes) {
  const hostile::FileAndStream many = hostile::ManyLeavesRepeatedPacket(35, 3, 1000);
  StreamDecoder dec;
  dec.Feed(many.stream.data(), many.stream.size());
  dec.Finish();
  ASSERT_TRUE(dec.has_header());
  const uint64_t leaves = dec.decoder().leaf_count();
  EXPECT_EQ(leaves, 42875u);
  // The header's refresh of every leaf, the first copy's of the leaves it
  // serves, and nothing for the 999 repeats.
  EXPECT_LE(dec.decoder().stats().leaves_updated, leaves + 64);

  // A real stream: each packet refreshes the leaves under its node.
  const Bytes file = hostile::Ball(6);
  auto server = Server::Open(file).value();
  const Bytes stream = server->TransmitAll().value().stream;
  StreamDecoder real;
  const std::string hash = StreamHash({&stream}, &real);
  const Tree& tree = real.decoder().hierarchy().tree;
  uint64_t layer_chunks = 0;
  for (uint32_t leaf = 0; leaf < tree.leaf_count(); ++leaf) layer_chunks += real.decoder().layer_count(leaf);
  // The header refreshes every leaf, the root base every leaf, each layer one.
  EXPECT_LE(real.decoder().stats().leaves_updated, 2 * tree.leaf_count() + layer_chunks);
  auto d = Open(file);
  ASSERT_TRUE(d->Select(All(*d)).ok());
  EXPECT_EQ(hash, CanonicalHash(d->Mesh()));
}

// Finding 4: resynchronisation checksummed every candidate sync over the
// rest of the stream (quadratic: minutes at 1 MB). Each byte is now read a
// bounded number of times, however many candidates cover it.
TEST(HostileInput, ResynchronisationReadsEachByteABoundedNumberOfTimes) {
  const Bytes file = hostile::Ball(2);
  for (size_t size : {size_t(16) << 10, size_t(256) << 10}) {
    const Bytes stream = hostile::ResyncBait(file, size);
    PacketReader reader;
    reader.Push(stream.data(), stream.size());
    reader.Finish(nullptr);
    Packet p;
    std::string problem;
    int packets = 0;
    for (PacketReader::Result r; (r = reader.Next(&p, &problem)) != PacketReader::Result::kNeedMore;)
      packets += r == PacketReader::Result::kPacket;
    EXPECT_EQ(packets, 1);  // the header; the bait is all rejected
    EXPECT_LE(reader.bytes_checksummed(), 2 * stream.size()) << size;
  }
  // Fed in small pieces, as a network delivers it.
  const Bytes stream = hostile::ResyncBait(file, 64 << 10);
  PacketReader reader;
  Packet p;
  std::string problem;
  for (size_t at = 0; at < stream.size(); at += 1000) {
    reader.Push(stream.data() + at, std::min<size_t>(1000, stream.size() - at));
    while (reader.Next(&p, &problem) != PacketReader::Result::kNeedMore) {
    }
  }
  reader.Finish(nullptr);
  while (reader.Next(&p, &problem) != PacketReader::Result::kNeedMore) {
  }
  EXPECT_LE(reader.bytes_checksummed(), 3 * stream.size());
}

// Finding 5: a junk root-base packet before the header (its own checksum
// valid) was kept unchecked and blocked the good copy that followed: an
// empty mesh and "base not received". Now it is judged when the header
// arrives, rejected as such, and the good copy decodes.
TEST(HostileInput, JunkPacketBeforeTheHeaderIsRejectedAndTheGoodCopyUsed) {
  const Bytes file = hostile::Ball(2);
  const Bytes stream = hostile::JunkBeforeHeader(file);
  StreamDecoder dec;
  const std::string hash = StreamHash({&stream}, &dec);
  auto d = Open(file);
  ASSERT_TRUE(d->Select(All(*d)).ok());
  EXPECT_EQ(hash, CanonicalHash(d->Mesh()));
  ASSERT_EQ(dec.problems().size(), 1u);
  EXPECT_NE(dec.problems()[0].find("rejected"), std::string::npos) << dec.problems()[0];
  EXPECT_EQ(dec.problems()[0].find("not received"), std::string::npos) << dec.problems()[0];

  // Packets with no header at all: the stream set is rejected as a whole.
  Bytes headless(stream.begin(), stream.begin() + 74);  // the junk packet alone
  StreamDecoder none;
  none.Feed(headless.data(), headless.size());
  none.Finish();
  EXPECT_FALSE(none.has_header());
  EXPECT_EQ(none.Mesh().face_count(), 0u);
}

// Spec section 16: a leaf takes its base from any ancestor's merged base it
// holds, also when a sibling has its own. (A leaf's own base arriving first
// made the root's merged base unusable for the others: they were given up
// as "base not received".)
TEST(HostileInput, StreamLeafTakesAnAncestorsBaseWhenASiblingHasItsOwn) {
  const Bytes file = hostile::Ball(2);
  auto d = Open(file);
  ASSERT_TRUE(d->Select(All(*d)).ok());
  const std::string want = CanonicalHash(d->Mesh());
  const ChunkEntry* own = d->FindChunk(ChunkKind::kBase, d->hierarchy().tree.LeafNode(0), 0);
  ASSERT_TRUE(own);
  const Bytes all = hostile::FullStream(file);
  PacketReader reader;
  reader.Push(all.data(), all.size());
  Packet p;
  std::string problem;
  ASSERT_EQ(reader.Next(&p, &problem), PacketReader::Result::kPacket);  // the header
  Bytes stream;
  WritePacket(p, &stream);
  Packet leaf0;
  leaf0.type = uint8_t(ChunkKind::kBase);
  leaf0.node = own->node;
  leaf0.payload.assign(file.begin() + static_cast<std::ptrdiff_t>(own->offset),
                       file.begin() + static_cast<std::ptrdiff_t>(own->offset + own->length));
  WritePacket(leaf0, &stream);
  stream.insert(stream.end(), all.begin() + static_cast<std::ptrdiff_t>(reader.bytes_consumed()), all.end());
  StreamDecoder dec;
  EXPECT_EQ(StreamHash({&stream}, &dec), want);
  EXPECT_TRUE(dec.problems().empty()) << dec.problems()[0];
}

// Finding 6: a root base_vertex_count off by one passed `info` and was
// skipped silently by a full decode (the leaves fell back to their own
// bases); a broken leaf base chunk, which no full decode reads, was served.
TEST(HostileInput, EveryBaseIsCheckedWhereverItIsUsedServedOrCounted) {
  const Bytes off_by_one = hostile::RootBaseCountOffByOne();
  auto info = InspectFile(off_by_one.data(), off_by_one.size());
  ASSERT_FALSE(info.ok());
  EXPECT_NE(info.status().message().find("disagrees with the hierarchy"), std::string::npos) << info.status().message();
  auto d = Open(off_by_one);
  ASSERT_TRUE(d);
  // The leaves' own bases stand in (spec errata E5): the selection holds,
  // and the root's rejected base is reported as a warning.
  ASSERT_TRUE(d->Select(All(*d)).ok());
  ASSERT_EQ(d->warnings().size(), 1u);
  EXPECT_NE(d->warnings()[0].find("base chunk of node 0"), std::string::npos) << d->warnings()[0];
  auto off_server = Server::Open(off_by_one).value();
  auto all = off_server->TransmitAll();  // would send the root's base
  ASSERT_FALSE(all.ok());
  EXPECT_NE(all.status().message().find("disagrees with the hierarchy"), std::string::npos) << all.status().message();

  const Bytes leaf_broken = hostile::LeafBaseBroken();
  EXPECT_FALSE(InspectFile(leaf_broken.data(), leaf_broken.size()).ok());
  auto server = Server::Open(leaf_broken).value();
  EXPECT_TRUE(server->TransmitAll().ok());  // the root's merged base: leaf 0's own chunk is not sent
  std::vector<LeafDecision> every(server->hierarchy().tree.leaf_count(), LeafDecision{1, true, 0});
  auto flat = server->TransmitDecisions(every, ReceiverState::Empty(server->hierarchy()), /*merge=*/false);
  ASSERT_FALSE(flat.ok());
  EXPECT_NE(flat.status().message().find("trailing bytes"), std::string::npos) << flat.status().message();
}

// Finding 6: `--have` counted a packet whose own checksum held as held, even
// one the receiver rejected, and then withheld the chunk.
TEST(HostileInput, HaveCountsOnlyWhatTheReceiverAccepted) {
  const Bytes file = hostile::Ball(2);
  auto server = Server::Open(file).value();
  const Bytes good = server->TransmitAll().value().stream;
  const Bytes forged = hostile::WithForgedBasePacket(good);
  auto state = server->StateAfter({forged});
  ASSERT_TRUE(state.ok());
  // The receiver lacks the forged base: the next transmission sends it.
  std::vector<LeafDecision> all(server->hierarchy().tree.leaf_count());
  for (uint32_t leaf = 0; leaf < all.size(); ++leaf) all[leaf] = {1, true, server->hierarchy().layer_count(leaf)};
  const Transmission rest = server->TransmitDecisions(all, state.value()).value();
  EXPECT_FALSE(rest.plan.base_nodes.empty());
  StreamDecoder with_forged;
  const std::string hash = StreamHash({&forged, &rest.stream}, &with_forged);
  StreamDecoder clean;
  EXPECT_EQ(hash, StreamHash({&good}, &clean));
}

// A fuzzed base chunk (fuzz_base, 2026-12-18) whose Draco POSITION
// attribute is declared bool with a byte of 68: Draco's own conversion loads
// it as a C++ bool, undefined behaviour UBSan reported. The chunk is now
// refused. Input as the fuzz target takes it (conformance/fuzz/fuzz_base.cc).
TEST(HostileInput, DracoBoolPositionOtherThanZeroOrOneIsRefused) {
  std::ifstream in(std::string(VDPM_SOURCE_DIR) + "/conformance/fuzz/regressions/base/draco_bool_position_68",
                   std::ios::binary);
  ASSERT_TRUE(in);
  const Bytes data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(data.size(), 1u);
  const uint32_t leaf_count = 1 + (data[0] & 7);
  const int qbits = 1 + (data[0] >> 3) % 23;
  ByteReader header(data.data() + 1, data.size() - 1);
  header.Varint();
  header.Bytes(12);
  header.Varint();
  const uint64_t faces = header.Varint();
  ASSERT_TRUE(header.ok());
  auto base = DecodeBaseChunk(data.data() + 1, data.size() - 1, leaf_count, qbits, faces, 1, nullptr);
  ASSERT_FALSE(base.ok());
  EXPECT_NE(base.status().message().find("bool component"), std::string::npos) << base.status().message();
}

}  // namespace
}  // namespace vdpm
