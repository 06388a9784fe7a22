// The OpenMesh progressive-mesh peer plays its own file back to the mesh it
// was made from, so the sizes, speeds and errors bench/ reports for it are
// those of a working progressive mesh.
#include "openmesh_peer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "repaired_input.h"

namespace {

using Corner = std::array<float, 3>;
using Face = std::array<Corner, 3>;

// Faces by their corners' positions, each rotated to start at its least
// corner (orientation kept), sorted: equal for equal meshes whatever the
// vertex order.
std::vector<Face> Faces(const std::vector<float>& positions, const std::vector<uint32_t>& indices) {
  std::vector<Face> faces;
  for (size_t i = 0; i + 2 < indices.size(); i += 3) {
    Face f;
    for (int k = 0; k < 3; ++k)
      f[k] = {positions[3 * indices[i + k]], positions[3 * indices[i + k] + 1], positions[3 * indices[i + k] + 2]};
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    faces.push_back(f);
  }
  std::sort(faces.begin(), faces.end());
  return faces;
}

TEST(OpenMeshPeer, PlaysBackToTheInput) {
  auto mesh = ReadRepairedMesh(std::string(VDPM_SOURCE_DIR) + "/data/cow.off");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  auto pm = OpenMeshEncodePm(mesh.value());
  ASSERT_TRUE(pm.ok()) << pm.status().message();
  auto player = PmPlayer::Open(pm.value());
  ASSERT_TRUE(player.ok()) << player.status().message();
  PmPlayer& p = *player.value();
  EXPECT_EQ(p.PrefixBytes(p.split_count()), pm->size());
  std::vector<float> pos;
  std::vector<uint32_t> idx;
  p.Arrays(&pos, &idx);
  EXPECT_LT(pos.size() / 3, 100u) << "the decimater should get far below the input's 2904 vertices";
  EXPECT_EQ(pos.size() / 3 + p.split_count(), mesh->positions.size());

  p.RefineTo(p.split_count() / 2);
  EXPECT_EQ(p.splits_applied(), p.split_count() / 2);
  p.RefineTo(p.split_count());
  p.Arrays(&pos, &idx);
  std::vector<float> in_pos;
  std::vector<uint32_t> in_idx;
  for (const vdpm::Vec3& v : mesh->positions)
    for (int k = 0; k < 3; ++k) in_pos.push_back(static_cast<float>(v[k]));
  for (const vdpm::Triangle& t : mesh->triangles) in_idx.insert(in_idx.end(), t.begin(), t.end());
  EXPECT_EQ(pos.size(), in_pos.size());
  EXPECT_TRUE(Faces(pos, idx) == Faces(in_pos, in_idx));
}

TEST(OpenMeshPeer, RejectsMalformedFiles) {
  auto mesh = ReadRepairedMesh(std::string(VDPM_SOURCE_DIR) + "/data/cow.off");
  ASSERT_TRUE(mesh.ok());
  const std::vector<uint8_t> pm = OpenMeshEncodePm(mesh.value()).value();
  EXPECT_FALSE(PmPlayer::Open(std::vector<uint8_t>(pm.begin(), pm.end() - 1)).ok());
  EXPECT_FALSE(PmPlayer::Open(std::vector<uint8_t>(pm.begin(), pm.begin() + 7)).ok());
  std::vector<uint8_t> bad_magic = pm;
  bad_magic[0] = 'Q';
  EXPECT_FALSE(PmPlayer::Open(bad_magic).ok());
  // The first split's v1 (bytes 12..15 of its record) names a vertex far past the base.
  const size_t base_vertices = pm[8] | pm[9] << 8;
  const size_t base_faces = pm[12] | pm[13] << 8;
  std::vector<uint8_t> bad_index = pm;
  bad_index[20 + 12 * base_vertices + 12 * base_faces + 15] = 0x7f;
  auto r = PmPlayer::Open(bad_index);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("not yet present"), std::string::npos) << r.status().message();
}

}  // namespace
