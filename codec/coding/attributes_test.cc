#include "codec/coding/attributes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "codec/coding/encoder.h"
#include "codec/decoding/canonical.h"
#include "codec/decoding/decoder.h"
#include "codec/decoding/inspect.h"
#include "codec/io/byte_source.h"
#include "codec/testing/test_support.h"
#include "draco/compression/decode.h"

namespace vdpm {
namespace {

AttributeInfo Normals(int bits) {
  AttributeInfo info;
  info.kind = AttributeKind::kNormal;
  info.components = 2;
  info.bits = static_cast<uint8_t>(bits);
  return info;
}

TEST(Attributes, OctahedralVectorsRoundTripThroughTheMapping) {
  // Every (u, v) of a small grid stands for a vector that maps back to a
  // (u, v) standing for the same vector (the square's border folds onto
  // itself, so (u, v) itself may differ there, never the vector).
  for (int32_t max : {2, 6, 14, 1022}) {
    int changed_pairs = 0;
    for (int32_t u = 0; u <= max; ++u)
      for (int32_t v = 0; v <= max; ++v) {
        const int32_t uv[2] = {u, v};
        int64_t vec[3], again[3];
        OctahedralToVector(uv, max, vec);
        ASSERT_EQ(std::llabs(vec[0]) + std::llabs(vec[1]) + std::llabs(vec[2]), max / 2);
        int32_t back[2];
        OctahedralFromVector(vec, max, back);
        OctahedralToVector(back, max, again);
        ASSERT_EQ(std::vector<int64_t>(vec, vec + 3), std::vector<int64_t>(again, again + 3)) << u << "," << v;
        changed_pairs += back[0] != u || back[1] != v;
      }
    // Only border pairs can be renamed: at most the square's perimeter.
    EXPECT_LE(changed_pairs, 4 * max) << max;
  }
}

TEST(Attributes, NormalsQuantizeWithinTheGridsAngle) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int bits : {8, 10, 12}) {
    const AttributeInfo info = Normals(bits);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
      double n[3] = {g(rng), g(rng), g(rng)};
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      const float in[3] = {float(n[0] / len), float(n[1] / len), float(n[2] / len)};
      int32_t q[2];
      QuantizeAttribute(info, in, q);
      ASSERT_GE(q[0], 0);
      ASSERT_LE(q[0], info.max_value());
      float out[3];
      DequantizeAttribute(info, q, out);
      ASSERT_NEAR(std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]), 1.0, 1e-6);
      const double dot = std::min(1.0, double(in[0]) * out[0] + double(in[1]) * out[1] + double(in[2]) * out[2]);
      worst = std::max(worst, std::acos(dot));
    }
    // Rounding moves a point of the octahedral square by at most half a
    // cell each way; the mapping stretches angles unevenly (measured
    // largest error: 1.31 x pi / (2h) at 8, 10 and 12 bits, h = max / 2).
    // The test allows pi / h.
    EXPECT_LT(worst, M_PI / (info.max_value() / 2)) << bits;
    EXPECT_GT(worst, M_PI / (4.0 * (info.max_value() / 2))) << bits;  // and the quantization is as coarse as claimed
  }
}

TEST(Attributes, RecordsRoundTripAndBadOnesAreRefused) {
  AttributeInfo uv = FitTexCoords({-1.f, 2.f, 3.f, 2.5f}, 12);
  EXPECT_EQ(uv.origin[0], -1.f);
  EXPECT_EQ(uv.origin[1], 2.f);
  EXPECT_EQ(uv.range, 4.f);
  ByteWriter w;
  WriteAttributeInfo(uv, w);
  std::vector<uint8_t> bytes = w.Take();
  ByteReader r(bytes.data(), bytes.size());
  auto back = ReadAttributeInfo(r);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->kind, AttributeKind::kTexCoord);
  EXPECT_EQ(back->bits, 12);
  EXPECT_EQ(back->range, 4.f);
  EXPECT_TRUE(r.at_end());
  struct Bad {
    std::vector<uint8_t> bytes;
    const char* why;
  };
  const Bad bad[] = {
      {{0, 2, 10, 0}, "kind 0"},         {{4, 2, 10, 0}, "kind 4"},      {{1, 3, 10, 0}, "normal of 3"},
      {{2, 2, 8, 0}, "colour of 2"},     {{1, 2, 1, 0}, "normal 1 bit"}, {{2, 3, 17, 0}, "17 bits"},
      {{2, 3, 8, 2}, "domain 2"},        {{3, 2, 12, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, "range 0"},
      {{3, 2, 12, 0, 0, 0}, "truncated"},
  };
  for (const Bad& b : bad) {
    ByteReader in(b.bytes.data(), b.bytes.size());
    EXPECT_FALSE(ReadAttributeInfo(in).ok()) << b.why;
  }
}

// A sphere with a normal, a colour and a texture coordinate per vertex,
// each a smooth function of the position.
Mesh AttributedSphere() {
  Mesh m = test::UvSphere(40, 24);
  m.normals.components = 3;
  m.colors.components = 4;
  m.texcoords.components = 2;
  for (const Vec3& p : m.positions) {
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int k = 0; k < 3; ++k) m.normals.values.push_back(float(p[k] / len));
    for (int k = 0; k < 3; ++k) m.colors.values.push_back(float(0.5 + 0.5 * p[k] / len));
    m.colors.values.push_back(0.75f);
    m.texcoords.values.push_back(float(std::atan2(p[1], p[0])));
    m.texcoords.values.push_back(float(p[2]));
  }
  return m;
}

// What the decoder must give back for each input vertex: the quantized
// value, dequantized, by position (the repair keeps every sphere vertex).
struct Expected {
  std::map<std::array<float, 3>, std::vector<float>> by_position;
};

TEST(Attributes, EveryVertexOfEverySelectionCarriesItsQuantizedValues) {
  const Mesh mesh = AttributedSphere();
  EncodeOptions options;
  options.k = 2;
  options.levels = 2;
  EncodeReport report;
  auto file = EncodeMesh(mesh, options, &report);
  ASSERT_TRUE(file.ok()) << file.status().message();
  const Hierarchy& h = report.hierarchy;
  ASSERT_EQ(h.attributes.size(), 3u);
  // Expected values: each input vertex's quantized value, by decoded position.
  std::map<std::array<float, 3>, std::vector<float>> expected;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3 p = h.grid.Dequantize(h.grid.Quantize(mesh.positions[v]));
    std::vector<float> values;
    for (size_t a = 0; a < h.attributes.size(); ++a) {
      const MeshAttribute& src = a == 0 ? mesh.normals : a == 1 ? mesh.colors : mesh.texcoords;
      int32_t q[4];
      float out[4];
      QuantizeAttribute(h.attributes[a], src.Value(static_cast<uint32_t>(v)), q);
      DequantizeAttribute(h.attributes[a], q, out);
      values.insert(values.end(), out, out + h.attributes[a].output_components());
    }
    expected[{float(p[0]), float(p[1]), float(p[2])}] = values;
  }
  auto dec = Decoder::Open(std::make_unique<MemorySource>(file->data(), file->size()));
  ASSERT_TRUE(dec.ok()) << dec.status().message();
  const uint32_t leaves = dec.value()->leaf_count();
  // Full resolution, base, and a mix (odd leaves full, even ones at their base).
  std::vector<std::vector<int>> selections(3, std::vector<int>(leaves, 0));
  for (uint32_t l = 0; l < leaves; ++l) {
    selections[0][l] = int(dec.value()->layer_count(l));
    selections[2][l] = l % 2 ? int(dec.value()->layer_count(l)) : 0;
  }
  for (const auto& sel : selections) {
    ASSERT_TRUE(dec.value()->Select(sel).ok());
    const DecodedMesh out = dec.value()->Mesh();
    ASSERT_EQ(out.normals.size(), 3 * out.vertex_count());
    ASSERT_EQ(out.colors.size(), 4 * out.vertex_count());
    ASSERT_EQ(out.color_components, 4);
    ASSERT_EQ(out.texcoords.size(), 2 * out.vertex_count());
    for (size_t v = 0; v < out.vertex_count(); ++v) {
      auto it = expected.find({out.positions[3 * v], out.positions[3 * v + 1], out.positions[3 * v + 2]});
      ASSERT_NE(it, expected.end());
      std::vector<float> got(out.normals.begin() + 3 * v, out.normals.begin() + 3 * v + 3);
      got.insert(got.end(), out.colors.begin() + 4 * v, out.colors.begin() + 4 * v + 4);
      got.insert(got.end(), out.texcoords.begin() + 2 * v, out.texcoords.begin() + 2 * v + 2);
      ASSERT_EQ(got, it->second) << "vertex " << v;
    }
  }
  // Skipping the attributes: the same positions and faces, no attributes,
  // and the hash of a mesh without them.
  auto plain = Decoder::Open(std::make_unique<MemorySource>(file->data(), file->size()));
  ASSERT_TRUE(plain.ok());
  plain.value()->set_attributes(false);
  ASSERT_TRUE(plain.value()->Select(selections[0]).ok());
  ASSERT_TRUE(dec.value()->Select(selections[0]).ok());
  const DecodedMesh with = dec.value()->Mesh(), without = plain.value()->Mesh();
  EXPECT_FALSE(without.has_attributes());
  EXPECT_EQ(with.positions, without.positions);
  EXPECT_EQ(with.indices, without.indices);
  EXPECT_NE(CanonicalHash(with), CanonicalHash(without));
  DecodedMesh stripped = with;
  stripped.normals.clear();
  stripped.colors.clear();
  stripped.texcoords.clear();
  EXPECT_EQ(CanonicalHash(stripped), CanonicalHash(without));
  // One kind only: that array alone, equal to the full decode's.
  auto some = Decoder::Open(std::make_unique<MemorySource>(file->data(), file->size()));
  ASSERT_TRUE(some.ok());
  some.value()->set_attributes(false, true, false);
  ASSERT_TRUE(some.value()->Select(selections[0]).ok());
  some.value()->set_attributes(true);  // after a Select: changes nothing
  const DecodedMesh colours = some.value()->Mesh();
  EXPECT_TRUE(colours.normals.empty());
  EXPECT_TRUE(colours.texcoords.empty());
  EXPECT_EQ(colours.colors, with.colors);
  EXPECT_EQ(colours.positions, with.positions);
}

TEST(Attributes, BaseChunksAreDracoMeshesAStockDecoderReadsWithTheirAttributes) {
  const Mesh mesh = AttributedSphere();
  EncodeReport report;
  auto file = EncodeMesh(mesh, EncodeOptions(), &report);
  ASSERT_TRUE(file.ok());
  auto dec = Decoder::Open(std::make_unique<MemorySource>(file->data(), file->size()));
  ASSERT_TRUE(dec.ok());
  const ChunkEntry* root = dec.value()->FindChunk(ChunkKind::kBase, 0, 0);
  ASSERT_NE(root, nullptr);
  ByteReader in(file->data() + root->offset, static_cast<size_t>(root->length));
  const uint64_t draco_size = in.Varint();
  const uint8_t* draco_bytes = in.Bytes(static_cast<size_t>(draco_size));
  ASSERT_TRUE(in.ok());
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(draco_bytes), draco_size);
  draco::Decoder draco_decoder;
  auto decoded = draco_decoder.DecodeMeshFromBuffer(&buffer);
  ASSERT_TRUE(decoded.ok());
  const draco::Mesh& m = *decoded.value();
  ASSERT_EQ(m.num_attributes(), 4);
  EXPECT_EQ(m.attribute(0)->attribute_type(), draco::GeometryAttribute::POSITION);
  EXPECT_EQ(m.attribute(1)->attribute_type(), draco::GeometryAttribute::GENERIC);
  EXPECT_EQ(m.attribute(1)->num_components(), 2);
  EXPECT_EQ(m.attribute(2)->attribute_type(), draco::GeometryAttribute::COLOR);
  EXPECT_EQ(m.attribute(2)->num_components(), 4);
  EXPECT_EQ(m.attribute(3)->attribute_type(), draco::GeometryAttribute::TEX_COORD);
}

TEST(Attributes, SeamsAreKeptPerCornerOrNamedInAWarning) {
  // Two triangles sharing an edge, whose shared vertices carry a different
  // texture coordinate in each (a seam, per corner).
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {2, 1, 3}};
  m.texcoords.components = 2;
  m.texcoords.values = {0, 0, 1, 0, 0, 1, 0.5f, 0.5f, 0.25f, 0.75f, 1, 1};
  m.texcoords.corners = {0, 1, 2, 3, 4, 5};
  const std::vector<uint32_t> same_faces = {0, 1};
  // By default per corner (domain 1): six distinct values, one per corner.
  auto prepared = PrepareAttributes(m, m, same_faces, AttributeOptions());
  ASSERT_TRUE(prepared.ok());
  EXPECT_TRUE(prepared->warnings.empty());
  ASSERT_EQ(prepared->info.size(), 1u);
  EXPECT_EQ(prepared->info[0].domain, 1);
  EXPECT_EQ(prepared->corner_ids[0], (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(prepared->values[0].size(), 12u);
  // Asked for per-vertex values: the first corner's, and a warning.
  AttributeOptions per_vertex;
  per_vertex.per_corner = false;
  prepared = PrepareAttributes(m, m, same_faces, per_vertex);
  ASSERT_TRUE(prepared.ok());
  ASSERT_EQ(prepared->warnings.size(), 1u);
  EXPECT_EQ(prepared->warnings[0],
            "texture coordinates: 2 vertices carry several values (texture seams or hard edges); each keeps the value "
            "of its first corner, as asked (per-vertex attributes)");
  EXPECT_EQ(prepared->info[0].domain, 0);
  // Without a seam (every corner of a vertex agrees), per vertex and no warning.
  m.texcoords.values = {0, 0, 1, 0, 0, 1, 1, 1};
  m.texcoords.corners = {0, 1, 2, 2, 1, 3};
  prepared = PrepareAttributes(m, m, same_faces, AttributeOptions());
  ASSERT_TRUE(prepared.ok());
  EXPECT_TRUE(prepared->warnings.empty());
  EXPECT_EQ(prepared->info[0].domain, 0);
  AttributeOptions bad;
  bad.normal_bits = 1;
  EXPECT_EQ(PrepareAttributes(m, m, same_faces, bad).status().message(), "--qnormal must be between 2 and 16");
}

TEST(Attributes, Version1AndNoAttributesCodePositionsOnly) {
  const Mesh mesh = AttributedSphere();
  EncodeOptions v1;
  v1.format_version = 1;
  EncodeOptions none;
  none.attributes.keep = false;
  EncodeReport r1, r2;
  ASSERT_TRUE(EncodeMesh(mesh, v1, &r1).ok());
  ASSERT_TRUE(EncodeMesh(mesh, none, &r2).ok());
  EXPECT_TRUE(r1.hierarchy.attributes.empty());
  EXPECT_TRUE(r2.hierarchy.attributes.empty());
}

}  // namespace
}  // namespace vdpm

namespace vdpm {
namespace {

TEST(Attributes, InfoCountsEachLayerChunksAttributeBytes) {
  Mesh mesh = test::UvSphere(40, 24);
  mesh.colors.components = 3;
  for (const Vec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) mesh.colors.values.push_back(float(0.5 + 0.4 * p[k]));
  EncodeReport report;
  auto file = EncodeMesh(mesh, EncodeOptions(), &report);
  ASSERT_TRUE(file.ok());
  auto info = InspectFile(file->data(), file->size());
  ASSERT_TRUE(info.ok()) << info.status().message();
  uint64_t sum = 0, layer_chunks_with_bytes = 0;
  for (size_t i = 0; i < info->index.chunks.size(); ++i) {
    if (info->index.chunks[i].kind != ChunkKind::kLayer) {
      EXPECT_EQ(info->chunk_attribute_bytes[i], 0u);
      continue;
    }
    sum += info->chunk_attribute_bytes[i];
    layer_chunks_with_bytes += info->chunk_attribute_bytes[i] > 0;
    EXPECT_LT(info->chunk_attribute_bytes[i], info->index.chunks[i].length);
  }
  EXPECT_EQ(sum, info->categories.bytes.at(cost::kEnhancementAttributes));
  EXPECT_GT(layer_chunks_with_bytes, 0u);
  EXPECT_NE(FormatInfoText(info.value()).find("attribute bytes (layers)"), std::string::npos);
}

}  // namespace
}  // namespace vdpm
