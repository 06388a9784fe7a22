#include "codec/mesh_io.h"

#include <gtest/gtest.h>

#include <cstring>

namespace vdpm {
namespace {

TEST(MeshIo, ObjTriangulatesPolygonsAndResolvesNegativeIndices) {
  auto m = ParseObj("# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1/1/1 2//1 3 4\nf -4 -2 -1\n");
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_EQ(m->positions.size(), 4u);
  ASSERT_EQ(m->triangles.size(), 3u);
  EXPECT_EQ(m->triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(m->triangles[2], (Triangle{0, 2, 3}));
}

TEST(MeshIo, ObjErrorsNameTheLine) {
  EXPECT_EQ(ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").status().message(),
            "line 4: vertex index 3 out of range (3 vertices)");
  EXPECT_EQ(ParseObj("v 0 nan 0\n").status().message(), "line 1: coordinate is NaN or infinite");
  EXPECT_EQ(ParseObj("v 0 0\n").status().message(), "line 1: malformed vertex");
  EXPECT_FALSE(ParseObj("v 0 0 0\nf 1 x 1\n").ok());
}

TEST(MeshIo, OffReadsCommentsAndPolygons) {
  auto m = ParseOff("OFF\n# c\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_EQ(m->triangles.size(), 2u);
}

TEST(MeshIo, OffRejectsHugeCountsBeforeAllocating) {
  auto m = ParseOff("OFF\n4000000000 1 0\n0 0 0\n");
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("more than the file can hold"), std::string::npos);
  EXPECT_FALSE(ParseOff("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n").ok());
  EXPECT_FALSE(ParseOff("OFF\n3 1 0\n0 0 0\n1 0 0\n").ok());
}

std::string BinaryPly(bool truncate) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  s.append(reinterpret_cast<const char*>(v), sizeof v);
  s.push_back(3);
  int idx[3] = {0, 1, 2};
  s.append(reinterpret_cast<const char*>(idx), truncate ? 8 : 12);
  return s;
}

TEST(MeshIo, PlyBinaryAndAscii) {
  auto b = ParsePly(BinaryPly(false));
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->triangles.size(), 1u);
  EXPECT_EQ(b->positions[1][0], 1.0);
  EXPECT_FALSE(ParsePly(BinaryPly(true)).ok());
  auto a = ParsePly(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nelement face 1\nproperty list uchar uint vertex_index\nend_header\n"
      "0 0 0 255\n1 0 0 0\n0 1 0 9\n3 0 1 2\n");
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->triangles.size(), 1u);
  EXPECT_FALSE(ParsePly("ply\nformat ascii 1.0\nelement vertex 999999999\nproperty float x\nend_header\n").ok());
}

TEST(MeshIo, StlBinaryAndAscii) {
  std::string bin(80, ' ');
  uint32_t n = 1;
  bin.append(reinterpret_cast<const char*>(&n), 4);
  float rec[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  bin.append(reinterpret_cast<const char*>(rec), sizeof rec);
  bin.append(2, '\0');
  auto b = ParseStl(bin);
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->triangles.size(), 1u);
  EXPECT_EQ(b->positions.size(), 3u);
  auto a = ParseStl(
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n");
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->triangles.size(), 1u);
  EXPECT_FALSE(ParseStl(bin.substr(0, bin.size() - 1)).ok());
}

TEST(MeshIo, UnknownExtensionAndMissingFile) {
  EXPECT_NE(ReadMeshFile("/nonexistent/x.obj").status().message().find("cannot open"), std::string::npos);
  EXPECT_NE(ReadMeshFile("/etc/hostname").status().message().find("unknown mesh format"), std::string::npos);
}

}  // namespace
}  // namespace vdpm
