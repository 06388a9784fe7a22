#include "bitstream/packet.h"

#include <gtest/gtest.h>

namespace vdpm {
namespace {

std::vector<uint8_t> ThreePackets() {
  std::vector<uint8_t> out;
  WritePacket({1, 0, 0, {1, 2, 3}}, &out);
  WritePacket({2, 4, 0, std::vector<uint8_t>(300, 7)}, &out);
  WritePacket({3, 9, 2, {}}, &out);
  return out;
}

std::vector<Packet> ReadAll(const std::vector<uint8_t>& bytes, size_t piece, std::vector<std::string>* problems) {
  PacketReader r;
  std::vector<Packet> packets;
  auto drain = [&] {
    Packet p;
    std::string problem;
    for (;;) {
      auto res = r.Next(&p, &problem);
      if (res == PacketReader::Result::kNeedMore) break;
      if (res == PacketReader::Result::kPacket) packets.push_back(p);
      else problems->push_back(problem);
    }
  };
  for (size_t i = 0; i < bytes.size(); i += piece) {
    r.Push(bytes.data() + i, std::min(piece, bytes.size() - i));
    drain();
  }
  if (r.Finish(nullptr)) drain();
  return packets;
}

TEST(Packet, RoundTripsInAnyPieces) {
  std::vector<uint8_t> bytes = ThreePackets();
  for (size_t piece : {size_t(1), size_t(7), bytes.size()}) {
    std::vector<std::string> problems;
    auto packets = ReadAll(bytes, piece, &problems);
    ASSERT_EQ(packets.size(), 3u) << piece;
    EXPECT_TRUE(problems.empty());
    EXPECT_EQ(packets[1].node, 4u);
    EXPECT_EQ(packets[1].payload.size(), 300u);
    EXPECT_EQ(packets[2].layer, 2u);
  }
}

TEST(Packet, DamagedPacketIsSkippedAndTheRestSurvive) {
  std::vector<uint8_t> bytes = ThreePackets();
  bytes[20] ^= 0xFF;  // inside the second packet's payload
  std::vector<std::string> problems;
  auto packets = ReadAll(bytes, 5, &problems);
  ASSERT_EQ(packets.size(), 2u);
  EXPECT_EQ(packets[0].type, 1);
  EXPECT_EQ(packets[1].type, 3);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("checksum mismatch"), std::string::npos) << problems[0];
}

TEST(Packet, DamagedLengthDoesNotSwallowTheStream) {
  std::vector<uint8_t> bytes = ThreePackets();
  bytes[14] = 0x7F;  // the second packet's length varint now claims too much
  std::vector<std::string> problems;
  auto packets = ReadAll(bytes, 3, &problems);
  ASSERT_GE(packets.size(), 2u);
  EXPECT_EQ(packets.back().type, 3);
  EXPECT_FALSE(problems.empty());
}

TEST(Packet, TruncatedStreamReportsTheCutPacket) {
  std::vector<uint8_t> bytes = ThreePackets();
  bytes.resize(bytes.size() - 3);
  std::vector<std::string> problems;
  auto packets = ReadAll(bytes, 64, &problems);
  EXPECT_EQ(packets.size(), 2u);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("truncated packet"), std::string::npos) << problems[0];
}

}  // namespace
}  // namespace vdpm
