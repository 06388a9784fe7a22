// Per-corner attributes (wedges, spec/vdpm-format-v2.md section 22, domain
// 1): texture seams and hard normal edges kept exactly at full resolution,
// in every mix of leaves, up and down.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "codec/coding/attributes.h"
#include "codec/coding/encoder.h"
#include "codec/decoding/canonical.h"
#include "codec/decoding/decoder.h"
#include "codec/io/byte_source.h"
#include "codec/io/shapes.h"
#include "codec/testing/test_support.h"

namespace vdpm {
namespace {

Mesh SeamedSphere() { return shapes::SeamedSphere(40, 24); }

using Point = std::array<float, 3>;
// A face by its decoded corner positions, rotated to start at the smallest.
using FaceKey = std::array<Point, 3>;
// Per corner, in the face key's corner order: the decoded attribute floats.
using CornerValues = std::array<std::vector<float>, 3>;

FaceKey Rotated(const Point (&p)[3], int* first) {
  int s = 0;
  for (int k = 1; k < 3; ++k)
    if (p[k] < p[s]) s = k;
  *first = s;
  return {p[s], p[(s + 1) % 3], p[(s + 2) % 3]};
}

// What the decoder must give back at full resolution: each input face's
// corners, quantized and dequantized as the file's records say.
std::map<FaceKey, CornerValues> ExpectedCorners(const Mesh& mesh, const Hierarchy& h) {
  std::map<FaceKey, CornerValues> out;
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    Point p[3];
    CornerValues values;
    for (int k = 0; k < 3; ++k) {
      const Vec3 q = h.grid.Dequantize(h.grid.Quantize(mesh.positions[mesh.triangles[f][k]]));
      p[k] = {float(q[0]), float(q[1]), float(q[2])};
      for (const AttributeInfo& info : h.attributes) {
        const MeshAttribute& src = info.kind == AttributeKind::kNormal ? mesh.normals : mesh.texcoords;
        int32_t coded[4];
        float value[4];
        QuantizeAttribute(info, src.Value(src.ValueIndex(mesh.triangles, f, k)), coded);
        DequantizeAttribute(info, coded, value);
        values[k].insert(values[k].end(), value, value + info.output_components());
      }
    }
    int s = 0;
    const FaceKey key = Rotated(p, &s);
    out[key] = {values[s], values[(s + 1) % 3], values[(s + 2) % 3]};
  }
  return out;
}

std::map<FaceKey, CornerValues> DecodedCorners(const DecodedMesh& d) {
  std::map<FaceKey, CornerValues> out;
  for (size_t f = 0; f < d.face_count(); ++f) {
    Point p[3];
    CornerValues values;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = d.indices[3 * f + k];
      p[k] = {d.positions[3 * v], d.positions[3 * v + 1], d.positions[3 * v + 2]};
      values[k].insert(values[k].end(), &d.normals[3 * v], &d.normals[3 * v + 3]);
      values[k].insert(values[k].end(), &d.texcoords[2 * v], &d.texcoords[2 * v + 2]);
    }
    int s = 0;
    const FaceKey key = Rotated(p, &s);  // before the values: an assignment evaluates its right side first
    out[key] = {values[s], values[(s + 1) % 3], values[(s + 2) % 3]};
  }
  return out;
}

test::Encoded EncodeSeamed(const Mesh& mesh) { return test::EncodeReported(mesh, 2, 2); }

TEST(Wedges, SeamsAreCodedPerCornerAndComeBackExactlyAtFullResolution) {
  const Mesh mesh = SeamedSphere();
  const test::Encoded e = EncodeSeamed(mesh);
  const Hierarchy& h = e.report.hierarchy;
  ASSERT_EQ(h.attributes.size(), 2u);
  EXPECT_EQ(h.attributes[0].domain, 1);  // normals: flat in the north
  EXPECT_EQ(h.attributes[1].domain, 1);  // texture coordinates: the seam
  EXPECT_TRUE(e.report.warnings.empty()) << e.report.warnings[0];
  auto dec = Decoder::Open(std::make_unique<MemorySource>(e.file.data(), e.file.size()));
  ASSERT_TRUE(dec.ok()) << dec.status().message();
  std::vector<int> full(dec.value()->leaf_count());
  for (uint32_t l = 0; l < full.size(); ++l) full[l] = int(dec.value()->layer_count(l));
  ASSERT_TRUE(dec.value()->Select(full).ok());
  const DecodedMesh out = dec.value()->Mesh();
  EXPECT_EQ(DecodedCorners(out), ExpectedCorners(mesh, h));
  // The simplifier had room: the leaves have layers although every vertex
  // of the northern half is a corner of hard edges.
  size_t layers = 0;
  for (int l : full) layers += size_t(l);
  EXPECT_GE(layers, 2 * full.size());
  // A vertex with several values is output once per value: the decoded
  // mesh has more vertices than positions, and each (position, values)
  // once.
  std::set<std::vector<float>> distinct;
  for (size_t v = 0; v < out.vertex_count(); ++v) {
    std::vector<float> key(&out.positions[3 * v], &out.positions[3 * v + 3]);
    key.insert(key.end(), &out.normals[3 * v], &out.normals[3 * v + 3]);
    key.insert(key.end(), &out.texcoords[2 * v], &out.texcoords[2 * v + 2]);
    distinct.insert(key);
  }
  EXPECT_EQ(distinct.size(), out.vertex_count());
  EXPECT_GT(out.vertex_count(), mesh.positions.size());
}

TEST(Wedges, EveryMixOfLeavesIsCrackFreeAndUpAndDownAgree) {
  const Mesh mesh = SeamedSphere();
  const test::Encoded e = EncodeSeamed(mesh);
  const std::map<FaceKey, CornerValues> expected = ExpectedCorners(mesh, e.report.hierarchy);
  // At full resolution, the values each side of every edge: (edge's
  // vertex, the face on the edge's left) -> that corner's values.
  std::map<std::pair<Point, Point>, std::vector<float>> full_side;
  for (const auto& [face, values] : expected)
    for (int k = 0; k < 3; ++k) full_side[{face[k], face[(k + 1) % 3]}] = values[k];
  auto dec = Decoder::Open(std::make_unique<MemorySource>(e.file.data(), e.file.size()));
  ASSERT_TRUE(dec.ok()) << dec.status().message();
  Decoder& d = *dec.value();
  const uint32_t leaves = d.leaf_count();
  std::vector<std::vector<int>> selections;
  std::vector<int> full(leaves), base(leaves, 0), odd(leaves), half(leaves);
  for (uint32_t l = 0; l < leaves; ++l) {
    full[l] = int(d.layer_count(l));
    odd[l] = l % 2 ? full[l] : 0;
    half[l] = full[l] / 2;
  }
  // Up, down, across: the same selection hashes alike whatever came before.
  selections = {full, base, odd, half, full, odd, base, half};
  std::map<std::vector<int>, std::string> hash_of;
  int step = -1;
  for (const auto& sel : selections) {
    ++step;
    ASSERT_TRUE(d.Select(sel).ok());
    const DecodedMesh out = d.Mesh();
    const std::string hash = CanonicalHash(out);
    auto [it, inserted] = hash_of.emplace(sel, hash);
    EXPECT_EQ(it->second, hash) << "a selection decoded twice differs";
    // No cracks in position: the sphere is closed at every mix (edges by
    // position: a vertex with several values is output more than once).
    // None in attribute space: where two faces of different leaves meet,
    // the values each side of their edge are the full resolution's (leaf
    // boundaries are never collapsed).
    std::map<std::pair<Point, Point>, std::pair<uint32_t, std::vector<float>>> side;
    for (size_t f = 0; f < out.face_count(); ++f)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = out.indices[3 * f + k], b = out.indices[3 * f + (k + 1) % 3];
        const Point pa = {out.positions[3 * a], out.positions[3 * a + 1], out.positions[3 * a + 2]};
        const Point pb = {out.positions[3 * b], out.positions[3 * b + 1], out.positions[3 * b + 2]};
        std::vector<float> values(&out.normals[3 * a], &out.normals[3 * a + 3]);
        values.insert(values.end(), &out.texcoords[2 * a], &out.texcoords[2 * a + 2]);
        side[{pa, pb}] = {out.face_leaf[f], values};
      }
    size_t boundary_edges = 0;
    for (const auto& [edge, mine] : side) {
      auto other = side.find({edge.second, edge.first});
      ASSERT_NE(other, side.end());
      if (other->second.first == mine.first) continue;  // inside one leaf
      ++boundary_edges;
      auto want = full_side.find(edge);
      ASSERT_NE(want, full_side.end()) << "a leaf boundary edge that full resolution does not have";
      EXPECT_EQ(mine.second, want->second) << "step " << step << " selection " << ::testing::PrintToString(sel) << " leaves " << mine.first << "/" << other->second.first;
    }
    EXPECT_GT(boundary_edges, 0u);
  }
}

TEST(Wedges, PerVertexOnRequestKeepsTheFirstCornerAndWarns) {
  const Mesh mesh = SeamedSphere();
  EncodeOptions options;
  options.k = 2;
  options.levels = 2;
  options.attributes.per_corner = false;
  EncodeReport report;
  auto file = EncodeMesh(mesh, options, &report);
  ASSERT_TRUE(file.ok()) << file.status().message();
  ASSERT_EQ(report.hierarchy.attributes.size(), 2u);
  EXPECT_EQ(report.hierarchy.attributes[0].domain, 0);
  EXPECT_EQ(report.hierarchy.attributes[1].domain, 0);
  ASSERT_EQ(report.warnings.size(), 2u);
  EXPECT_NE(report.warnings[0].find("normals: "), std::string::npos);
  EXPECT_NE(report.warnings[1].find("texture coordinates: "), std::string::npos);
}

}  // namespace
}  // namespace vdpm

namespace vdpm {
namespace {

TEST(Wedges, AVertexWithAValuePerFaceIsOutputOncePerValue) {
  // A cone's apex in 200 faces, each of its corners there a texture
  // coordinate of its own: past the decoder's chain of 16 copies a vertex's
  // further copies are found in a table (linear work, one output vertex
  // per distinct value all the same).
  constexpr int kFaces = 200;
  Mesh m;
  m.positions.push_back({0, 0, 1});
  m.positions.push_back({0, 0, -1});
  for (int i = 0; i < kFaces; ++i) {
    const double a = 2 * 3.14159265358979 * i / kFaces;
    m.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  m.texcoords.components = 2;
  auto corner = [&](float u, float v) {
    m.texcoords.corners.push_back(static_cast<uint32_t>(m.texcoords.values.size() / 2));
    m.texcoords.values.push_back(u);
    m.texcoords.values.push_back(v);
  };
  for (int i = 0; i < kFaces; ++i) {
    const uint32_t a = 2 + i, b = 2 + (i + 1) % kFaces;
    m.triangles.push_back({0, a, b});  // apex: a value per face
    corner(float(i) / kFaces, 1);
    corner(float(i) / kFaces, 0.5f);
    corner(float(i + 1) / kFaces, 0.5f);
    m.triangles.push_back({1, b, a});  // the other apex: one value
    corner(0.5f, 0);
    corner(float(i + 1) / kFaces, 0.5f);
    corner(float(i) / kFaces, 0.5f);
  }
  EncodeOptions options;
  options.k = 1;
  options.levels = 0;
  options.simplify.max_passes = 0;  // everything in the base
  EncodeReport report;
  auto file = EncodeMesh(m, options, &report);
  ASSERT_TRUE(file.ok()) << file.status().message();
  auto dec = Decoder::Open(std::make_unique<MemorySource>(file->data(), file->size()));
  ASSERT_TRUE(dec.ok());
  ASSERT_TRUE(dec.value()->Select({0}).ok());
  const DecodedMesh out = dec.value()->Mesh();
  // The apex once per face; the other apex once; each rim vertex once per
  // distinct value its corners have (u = i / kFaces at v = 0.5, the same in
  // all four of its corners, except where the wrap makes u = 1 vs 0).
  size_t apex = 0;
  std::set<std::vector<float>> distinct;
  for (size_t v = 0; v < out.vertex_count(); ++v) {
    apex += out.positions[3 * v + 2] > 0.5f;
    distinct.insert({out.positions[3 * v], out.positions[3 * v + 1], out.positions[3 * v + 2], out.texcoords[2 * v],
                     out.texcoords[2 * v + 1]});
  }
  EXPECT_EQ(apex, size_t(kFaces));
  EXPECT_EQ(distinct.size(), out.vertex_count());
  EXPECT_EQ(out.face_count(), size_t(2 * kFaces));
}

}  // namespace
}  // namespace vdpm
