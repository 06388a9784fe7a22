// Materials (spec/vdpm-format-v2.md section 23): the hierarchy's material
// table, image chunks, and each face's material through every layer and in
// every mix of leaves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>

#include "bitstream/container.h"
#include "codec/coding/encoder.h"
#include "codec/coding/materials.h"
#include "codec/decoding/canonical.h"
#include "codec/decoding/decoder.h"
#include "codec/decoding/inspect.h"
#include "codec/io/byte_source.h"
#include "codec/io/mesh_io.h"
#include "codec/io/mtl_io.h"
#include "codec/io/shapes.h"
#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

using Point = std::array<float, 3>;
using FaceKey = std::array<Point, 3>;  // corner positions, rotated to start at the smallest

FaceKey Key(const Point (&p)[3]) {
  int s = 0;
  for (int k = 1; k < 3; ++k)
    if (p[k] < p[s]) s = k;
  return {p[s], p[(s + 1) % 3], p[(s + 2) % 3]};
}

Mesh BandedSphere() { return shapes::BandedSphere(40, 24); }

test::Encoded Encode(const Mesh& mesh) { return test::EncodeReported(mesh, 2, 2); }

// Each input face's material by its corners' decoded positions.
std::map<FaceKey, uint32_t> ExpectedMaterials(const Mesh& mesh, const Hierarchy& h) {
  std::map<FaceKey, uint32_t> out;
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    Point p[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3 q = h.grid.Dequantize(h.grid.Quantize(mesh.positions[mesh.triangles[f][k]]));
      p[k] = {float(q[0]), float(q[1]), float(q[2])};
    }
    out[Key(p)] = mesh.face_material[f];
  }
  return out;
}

std::map<FaceKey, uint32_t> DecodedMaterials(const DecodedMesh& d) {
  std::map<FaceKey, uint32_t> out;
  for (size_t f = 0; f < d.face_count(); ++f) {
    Point p[3];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = d.indices[3 * f + k];
      p[k] = {d.positions[3 * v], d.positions[3 * v + 1], d.positions[3 * v + 2]};
    }
    out[Key(p)] = d.face_material[f];
  }
  return out;
}

TEST(Materials, EveryFaceKeepsItsMaterialAndTheTableAndImageComeBack) {
  const Mesh mesh = BandedSphere();
  const test::Encoded e = Encode(mesh);
  const Hierarchy& h = e.report.hierarchy;
  EXPECT_TRUE(e.report.warnings.empty()) << e.report.warnings[0];
  ASSERT_EQ(h.attributes.size(), 1u);
  EXPECT_EQ(h.attributes[0].kind, AttributeKind::kMaterial);
  EXPECT_EQ(h.attributes[0].bits, 2);
  EXPECT_EQ(h.attributes[0].domain, 1);
  auto dec = Decoder::Open(std::make_unique<MemorySource>(e.file.data(), e.file.size()));
  ASSERT_TRUE(dec.ok()) << dec.status().message();
  const MaterialTable& table = dec.value()->hierarchy().materials;
  ASSERT_EQ(table.materials.size(), 3u);
  EXPECT_EQ(table.image_count, 1u);
  for (size_t m = 0; m < 3; ++m) {
    const Material &got = table.materials[m], &want = mesh.materials[m];
    EXPECT_EQ(got.name, want.name);
    EXPECT_EQ(got.base_color, want.base_color);
    EXPECT_EQ(got.roughness, want.roughness);
    EXPECT_EQ(got.double_sided, want.double_sided);
    EXPECT_EQ(got.alpha_mode, want.alpha_mode);
    EXPECT_EQ(got.alpha_cutoff, want.alpha_cutoff);
    EXPECT_EQ(got.base_color_texture, want.base_color_texture);
  }
  std::vector<std::string> problems;
  const std::vector<MeshTexture> images = dec.value()->LoadImages(&problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0].mime_type, "image/png");
  EXPECT_EQ(images[0].encoded, mesh.textures[0].encoded);
  std::vector<int> full(dec.value()->leaf_count());
  for (uint32_t l = 0; l < full.size(); ++l) full[l] = int(dec.value()->layer_count(l));
  ASSERT_TRUE(dec.value()->Select(full).ok());
  const DecodedMesh out = dec.value()->Mesh();
  ASSERT_EQ(out.face_material.size(), out.face_count());
  EXPECT_EQ(DecodedMaterials(out), ExpectedMaterials(mesh, h));
  // The bands do not stop the simplifier: the leaves have layers.
  size_t layers = 0;
  for (int l : full) layers += size_t(l);
  EXPECT_GE(layers, 2 * full.size());
  // As a Mesh: materials and the image attached.
  const Mesh back = AsMesh(out, &table, &images);
  EXPECT_EQ(back.face_material, out.face_material);
  ASSERT_EQ(back.materials.size(), 3u);
  EXPECT_EQ(back.materials[1].base_color_texture, 0);
  ASSERT_EQ(back.textures.size(), 1u);
}

TEST(Materials, EveryMixOfLeavesKeepsTheBandsAndUpAndDownAgree) {
  const Mesh mesh = BandedSphere();
  const test::Encoded e = Encode(mesh);
  auto dec = Decoder::Open(std::make_unique<MemorySource>(e.file.data(), e.file.size()));
  ASSERT_TRUE(dec.ok()) << dec.status().message();
  Decoder& d = *dec.value();
  const uint32_t leaves = d.leaf_count();
  std::vector<int> full(leaves), base(leaves, 0), odd(leaves), half(leaves);
  for (uint32_t l = 0; l < leaves; ++l) {
    full[l] = int(d.layer_count(l));
    odd[l] = l % 2 ? full[l] : 0;
    half[l] = full[l] / 2;
  }
  std::map<std::vector<int>, std::string> hash_of;
  for (const auto& sel : {full, base, odd, half, full, odd, base, half}) {
    const Status selected = d.Select(sel);
    ASSERT_TRUE(selected.ok()) << ::testing::PrintToString(sel) << ": " << selected.message();
    const DecodedMesh out = d.Mesh();
    ASSERT_EQ(out.face_material.size(), out.face_count());
    auto [it, inserted] = hash_of.emplace(sel, CanonicalHash(out));
    EXPECT_EQ(it->second, CanonicalHash(out)) << "a selection decoded twice differs";
    // Each band stays one band at every resolution: a face's material is
    // the one its centroid's height says, with the borders' rings kept
    // (they are seams: never collapsed across), and all three are there.
    std::set<uint32_t> present;
    size_t misplaced = 0;
    for (size_t f = 0; f < out.face_count(); ++f) {
      double z = 0;
      for (int k = 0; k < 3; ++k) z += out.positions[3 * out.indices[3 * f + k] + 2] / 3.0;
      const uint32_t m = out.face_material[f];
      present.insert(m);
      misplaced += (m == 0 && z < 0.2) || (m == 2 && z > -0.2) || (m == 1 && std::abs(z) > 0.6);
    }
    EXPECT_EQ(present.size(), 3u);
    EXPECT_EQ(misplaced, 0u) << ::testing::PrintToString(sel);
  }
  // Materials skipped: no face materials, the hash as without them.
  auto plain = Decoder::Open(std::make_unique<MemorySource>(e.file.data(), e.file.size()));
  ASSERT_TRUE(plain.ok());
  plain.value()->set_attributes(true, true, true, false);
  ASSERT_TRUE(plain.value()->Select(full).ok());
  EXPECT_TRUE(plain.value()->Mesh().face_material.empty());
  EXPECT_NE(CanonicalHash(plain.value()->Mesh()), hash_of[full]);
}

TEST(Materials, OneMaterialNeedsNoAttributeAndUnusedOnesAreLeftOut) {
  Mesh mesh = BandedSphere();
  for (uint32_t& m : mesh.face_material) m = 1;  // only the belt's
  const test::Encoded e = Encode(mesh);
  const Hierarchy& h = e.report.hierarchy;
  EXPECT_TRUE(h.attributes.empty());
  ASSERT_EQ(h.materials.materials.size(), 1u);
  EXPECT_EQ(h.materials.materials[0].name, "belt");
  EXPECT_EQ(h.materials.materials[0].base_color_texture, 0);
  auto dec = Decoder::Open(std::make_unique<MemorySource>(e.file.data(), e.file.size()));
  ASSERT_TRUE(dec.ok());
  ASSERT_TRUE(dec.value()->Select(std::vector<int>(dec.value()->leaf_count(), 0)).ok());
  const DecodedMesh out = dec.value()->Mesh();
  EXPECT_EQ(out.face_material, std::vector<uint32_t>(out.face_count(), 0));
}

// Crafted files (every checksum valid) for issue 14's promises on the
// material paths: each decodes its mesh, and its .glb is written. With
// VDPM_CRAFT_DIR set the files are written there for the CLI
// (bench/hostile_check.sh's material lines run them).
void KeepCrafted(const std::string& name, const std::vector<uint8_t>& file) {
  const char* dir = std::getenv("VDPM_CRAFT_DIR");
  if (!dir) return;
  std::ofstream(std::string(dir) + "/" + name, std::ios::binary)
      .write(reinterpret_cast<const char*>(file.data()), std::streamsize(file.size()));
}

struct Opened {
  DecodedMesh mesh;
  std::vector<MeshTexture> images;
  std::vector<std::string> problems;
  std::string glb_error;  // empty: the .glb was written
  Mesh as_mesh;
};

Opened OpenAll(const std::vector<uint8_t>& file) {
  Opened o;
  auto dec = Decoder::Open(std::make_unique<MemorySource>(file.data(), file.size()));
  EXPECT_TRUE(dec.ok()) << dec.status().message();
  if (!dec.ok()) return o;
  std::vector<int> full(dec.value()->leaf_count());
  for (uint32_t l = 0; l < full.size(); ++l) full[l] = int(dec.value()->layer_count(l));
  EXPECT_TRUE(dec.value()->Select(full).ok());
  o.mesh = dec.value()->Mesh();
  o.images = dec.value()->LoadImages(&o.problems);
  o.as_mesh = AsMesh(o.mesh, &dec.value()->hierarchy().materials, &o.images);
  auto glb = FormatMesh(".glb", o.as_mesh, o.mesh.face_leaf);
  if (!glb.ok()) o.glb_error = glb.status().message();
  return o;
}

TEST(Materials, CraftedImageChunksAreUnusableNeverFatal) {
  Mesh mesh = BandedSphere();
  // Texture coordinates, so that the .glb carries the textures.
  mesh.texcoords.components = 2;
  for (const Vec3& p : mesh.positions) {
    mesh.texcoords.values.push_back(float(p[0] * 0.5 + 0.5));
    mesh.texcoords.values.push_back(float(p[1] * 0.5 + 0.5));
  }
  const test::Encoded e = Encode(mesh);
  auto index = ParseContainerIndex(e.file.data(), e.file.size(), e.file.size());
  ASSERT_TRUE(index.ok());
  ASSERT_TRUE(NameChunks(ImpliedChunks(e.report.hierarchy), &index.value()).ok());
  size_t image_chunk = 0;
  for (size_t i = 0; i < index->chunks.size(); ++i)
    if (index->chunks[i].kind == ChunkKind::kImage) image_chunk = i;
  ASSERT_NE(image_chunk, 0u);
  KeepCrafted("materials_ok.vdpm", e.file);
  const std::vector<std::pair<std::string, std::vector<uint8_t>>> payloads = {
      {"image_empty", {}},
      {"image_type_0", {0}},
      {"image_type_33", [] { std::vector<uint8_t> p = {33}; p.resize(34 + 8, 'a'); return p; }()},
      {"image_type_past_end", {20, 'i', 'm'}},
      {"image_webp", [] { std::vector<uint8_t> p = {10}; for (char c : std::string("image/webpRIFF")) p.push_back(uint8_t(c)); return p; }()},
      {"image_png_no_bytes", [] { std::vector<uint8_t> p = {9}; for (char c : std::string("image/png")) p.push_back(uint8_t(c)); return p; }()},
      {"image_png_junk", [] { std::vector<uint8_t> p = {9}; for (char c : std::string("image/pngjunkjunk")) p.push_back(uint8_t(c)); return p; }()},
  };
  for (const auto& entry : payloads) {
    const std::string& name = entry.first;
    const std::vector<uint8_t>& payload = entry.second;
    const std::vector<uint8_t> file = test::Recrafted(e.file, [](Hierarchy&) {}, image_chunk, [&](std::vector<uint8_t>& p) { p = payload; });
    ASSERT_FALSE(file.empty()) << name;
    KeepCrafted(name + ".vdpm", file);
    const Opened o = OpenAll(file);
    EXPECT_EQ(o.mesh.face_material.size(), o.mesh.face_count()) << name;
    EXPECT_TRUE(o.glb_error.empty()) << name << ": " << o.glb_error;
    EXPECT_FALSE(o.mesh.texcoords.empty()) << name;
    // `info` keeps the file valid and names the image a decoder must not use
    // (its media type: section 23; the bytes themselves are not checked).
    auto info = InspectFile(file.data(), file.size());
    ASSERT_TRUE(info.ok()) << name << ": " << info.status().message();
    const bool bad_type = name != "image_png_no_bytes" && name != "image_png_junk";
    EXPECT_EQ(info->unusable_images.size(), bad_type ? 1u : 0u) << name;
    // Whatever the image chunk holds, no material of the output names an
    // image it cannot use.
    for (const Material& m : o.as_mesh.materials)
      if (m.base_color_texture >= 0) {
        ASSERT_LT(size_t(m.base_color_texture), o.as_mesh.textures.size()) << name;
        const MeshTexture& t = o.as_mesh.textures[m.base_color_texture];
        EXPECT_EQ(ImageMediaType(t.encoded), t.mime_type) << name;
      }
  }
}

TEST(Materials, CraftedTablesAtTheirLimitsDecode) {
  const test::Encoded e = Encode(BandedSphere());
  // 65536 materials (the most), the material attribute at 16 bits, image
  // count 1; then names of 1024 bytes that are not UTF-8.
  for (const bool long_names : {false, true}) {
    const std::vector<uint8_t> file = test::Recrafted(e.file, [&](Hierarchy& h) {
      h.materials.materials.resize(long_names ? 4096 : kMaxMaterials);
      for (size_t m = 0; m < h.materials.materials.size(); ++m)
        h.materials.materials[m].name = long_names ? std::string(kMaxMaterialNameBytes, char(0xC0 + m % 64)) : "m" + std::to_string(m);
      for (AttributeInfo& a : h.attributes)
        if (a.kind == AttributeKind::kMaterial) a.bits = 16;
    });
    ASSERT_FALSE(file.empty());
    KeepCrafted(long_names ? "materials_long_names.vdpm" : "materials_65536.vdpm", file);
    const Opened o = OpenAll(file);
    EXPECT_EQ(o.mesh.face_material.size(), o.mesh.face_count());
    EXPECT_TRUE(o.problems.empty());
    EXPECT_TRUE(o.glb_error.empty()) << o.glb_error;
  }
}

TEST(Materials, TableRoundTripsAndEveryBadFieldIsRejected) {
  MaterialTable table;
  table.materials.resize(2);
  Material& a = table.materials[0];  // every field away from glTF's defaults
  a.name = "a";
  a.base_color = {0.5f, 0.25f, 0.125f, 1};
  a.metallic = 0.5f;
  a.roughness = 0.75f;
  a.emissive = {0.5f, 0, 1};
  a.alpha_cutoff = 0.25f;
  a.double_sided = true;
  a.alpha_mode = "MASK";
  a.base_color_texture = 0;
  table.materials[1].alpha_mode = "BLEND";  // the other: defaults, 3 bytes
  table.image_count = 1;
  ByteWriter w;
  WriteMaterialTable(table, w);
  const std::vector<uint8_t> bytes = w.Take();
  // count, images; record 0: name_length, name, present, 4 + 1 + 1 + 3 + 1 floats, image; record 1: 3 bytes.
  const size_t present0 = 4, colour0 = 5, image0 = colour0 + 4 * 10;
  ASSERT_EQ(bytes.size(), image0 + 1 + 3);
  {
    ByteReader r(bytes.data(), bytes.size());
    auto back = ReadMaterialTable(r);
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_TRUE(r.at_end());
    const Material& b = back->materials[0];
    EXPECT_EQ(b.base_color, a.base_color);
    EXPECT_EQ(b.metallic, a.metallic);
    EXPECT_EQ(b.roughness, a.roughness);
    EXPECT_EQ(b.emissive, a.emissive);
    EXPECT_EQ(b.alpha_cutoff, a.alpha_cutoff);
    EXPECT_TRUE(b.double_sided);
    EXPECT_EQ(b.alpha_mode, "MASK");
    EXPECT_EQ(b.base_color_texture, 0);
    const Material& c = back->materials[1];
    EXPECT_EQ(c.alpha_mode, "BLEND");
    EXPECT_EQ(c.base_color, (std::array<float, 4>{1, 1, 1, 1}));
    EXPECT_EQ(c.metallic, 1.0f);
    EXPECT_EQ(c.base_color_texture, -1);
  }
  auto rejects = [](std::vector<uint8_t> b, const std::string& needle) {
    ByteReader r(b.data(), b.size());
    auto t = ReadMaterialTable(r);
    ASSERT_FALSE(t.ok()) << needle;
    EXPECT_NE(t.status().message().find(needle), std::string::npos) << t.status().message();
  };
  auto with = [&](size_t at, std::vector<uint8_t> patch) {
    std::vector<uint8_t> b = bytes;
    std::copy(patch.begin(), patch.end(), b.begin() + at);
    return b;
  };
  rejects(with(0, {0}), "no materials");
  rejects(with(1, {3}), "more images");
  rejects(with(colour0, {0, 0, 0x80, 0x7f}), "outside 0 .. 1");  // +inf
  rejects(with(colour0, {0, 0, 0xc0, 0x7f}), "outside 0 .. 1");  // NaN
  rejects(with(colour0, {0, 0, 0x80, 0xbf}), "outside 0 .. 1");  // -1
  rejects(with(present0, {uint8_t(bytes[present0] | 0xc0)}), "alpha mode 3");
  rejects(with(image0, {2}), "past the 1 images");
  rejects(std::vector<uint8_t>(bytes.begin(), bytes.begin() + 5), "truncated");
  // Images: the media type named, others refused.
  const MeshTexture png{"image/png", {1, 2, 3}};
  const std::vector<uint8_t> chunk = WriteImageChunk(png);
  auto image = ReadImageChunk(chunk.data(), chunk.size());
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image->encoded, png.encoded);
  const std::vector<uint8_t> gif = WriteImageChunk({"image/gif", {1}});
  EXPECT_FALSE(ReadImageChunk(gif.data(), gif.size()).ok());
}

TEST(Materials, HierarchyRefusesAMaterialAttributeWithoutATableOrBits) {
  const test::Encoded e = Encode(BandedSphere());
  auto check = [&](const std::function<void(Hierarchy&)>& edit, const std::string& needle) {
    const std::vector<uint8_t> file = test::Recrafted(e.file, edit);
    auto dec = Decoder::Open(std::make_unique<MemorySource>(file.data(), file.size()));
    ASSERT_FALSE(dec.ok()) << needle;
    EXPECT_NE(dec.status().message().find(needle), std::string::npos) << dec.status().message();
  };
  check([](Hierarchy& h) { h.materials.materials.clear(); }, "no material table");  // image_count kept: the chunks stay
  check([](Hierarchy& h) { h.attributes[0].bits = 1; }, "material attribute of 1 bits for 3 materials");
  check([](Hierarchy& h) { h.attributes[0].domain = 0; }, "not per corner");
}

}  // namespace
}  // namespace vdpm
