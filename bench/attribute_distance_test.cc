// bench/attribute_error's measure on cases with a known answer: values
// linear in position measure 0 wherever the surface is the same, a
// constant offset measures that offset, and an encoded plane whose
// attributes are linear in position decodes with error 0 at every layer.
#include "attribute_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "codec/coding/encoder.h"

namespace vdpm::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Per-vertex values of a point (u, v) of the unit square: uv, RGB, normal.
using ValuesAt = std::function<void(double x, double y, float uv[2], float rgb[3], float normal[3])>;

// The unit square cut into n x n cells, two faces each, counter-clockwise
// seen from +z, as the decoder outputs a mesh. With `seam_x` in (0, 1) on
// a vertex column, the faces right of it take their vertices' values from
// `right` (a copy of each vertex on the column, as the decoder makes for
// per-corner values), the others from `left`.
DecodedMesh Square(int n, const ValuesAt& left, const ValuesAt& right = nullptr, double seam_x = 2) {
  DecodedMesh m;
  m.color_components = 3;
  auto add = [&](double x, double y, const ValuesAt& values) {
    float uv[2], rgb[3], normal[3];
    values(x, y, uv, rgb, normal);
    m.positions.insert(m.positions.end(), {float(x), float(y), 0});
    m.texcoords.insert(m.texcoords.end(), uv, uv + 2);
    m.colors.insert(m.colors.end(), rgb, rgb + 3);
    m.normals.insert(m.normals.end(), normal, normal + 3);
    return uint32_t(m.vertex_count() - 1);
  };
  // Each grid point's vertex for the faces left and right of the seam.
  std::vector<uint32_t> id_left, id_right;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      const bool seamed = right != nullptr;
      id_left.push_back(!seamed || x <= seam_x ? add(x, y, left) : UINT32_MAX);
      id_right.push_back(!seamed ? id_left.back() : x >= seam_x ? add(x, y, right) : UINT32_MAX);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::vector<uint32_t>& id = right && double(i) / n >= seam_x ? id_right : id_left;
      const uint32_t a = id[j * (n + 1) + i], b = id[j * (n + 1) + i + 1], c = id[(j + 1) * (n + 1) + i + 1],
                     d = id[(j + 1) * (n + 1) + i];
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  m.face_leaf.assign(m.face_count(), 0);
  return m;
}

std::vector<AttributeInfo> Records(uint8_t domain) {
  AttributeInfo normal, colour, texcoord;
  normal.kind = AttributeKind::kNormal;
  colour.kind = AttributeKind::kColor, colour.components = 3, colour.bits = 8;
  texcoord.kind = AttributeKind::kTexCoord, texcoord.bits = 12;
  for (AttributeInfo* a : {&normal, &colour, &texcoord}) a->domain = domain;
  return {normal, colour, texcoord};
}

void Linear(double x, double y, float uv[2], float rgb[3], float normal[3]) {
  uv[0] = float(0.25 + 0.5 * x), uv[1] = float(y);
  rgb[0] = float(x), rgb[1] = float(0.5 * y), rgb[2] = float(1 - x);
  normal[0] = 0, normal[1] = 0, normal[2] = 1;
}

TEST(AttributeDistance, NearestBarycentric) {
  const Vec3 a{0, 0, 0}, b{2, 0, 0}, c{0, 2, 0};
  double w[3];
  NearestBarycentric({0.5, 0.5, 3}, a, b, c, w);  // above the inside
  EXPECT_NEAR(w[0], 0.5, 1e-12);
  EXPECT_NEAR(w[1], 0.25, 1e-12);
  EXPECT_NEAR(w[2], 0.25, 1e-12);
  NearestBarycentric({1, -1, 0}, a, b, c, w);  // beyond edge ab
  EXPECT_NEAR(w[0], 0.5, 1e-12);
  EXPECT_NEAR(w[1], 0.5, 1e-12);
  EXPECT_NEAR(w[2], 0, 1e-12);
  NearestBarycentric({-1, -1, 0}, a, b, c, w);  // beyond corner a
  EXPECT_NEAR(w[0], 1, 1e-12);
  NearestBarycentric({3, 1, 0}, a, a, b, w);  // degenerate: segment ab
  EXPECT_NEAR(w[2], 1, 1e-12);
}

TEST(AttributeDistance, LinearValuesOnTheSameSurfaceMeasureZero) {
  const DecodedMesh full = Square(8, Linear), coarse = Square(2, Linear);
  for (uint8_t domain : {0, 1}) {
    const std::vector<AttributeError> errors = MeasureAttributeErrors(full, coarse, Records(domain));
    ASSERT_EQ(errors.size(), 3u);
    for (const AttributeError& e : errors) {
      EXPECT_EQ(e.samples, 3 * full.face_count());
      EXPECT_LT(e.max, 1e-3) << int(e.kind);
    }
  }
}

TEST(AttributeDistance, AConstantOffsetMeasuresTheOffset) {
  const double tilt = 10 * kPi / 180;
  auto offset = [&](double x, double y, float uv[2], float rgb[3], float normal[3]) {
    Linear(x, y, uv, rgb, normal);
    uv[0] += 3.0f / 1024, uv[1] += 4.0f / 1024;  // 5 texels
    rgb[0] += 3.0f / 255, rgb[1] -= 4.0f / 255;  // 5 steps
    normal[0] = float(std::sin(tilt)), normal[2] = float(std::cos(tilt));
  };
  const DecodedMesh full = Square(6, Linear), coarse = Square(3, offset);
  for (uint8_t domain : {0, 1})
    for (const AttributeError& e : MeasureAttributeErrors(full, coarse, Records(domain))) {
      const double expected = e.kind == AttributeKind::kNormal ? 10 : 5;
      EXPECT_NEAR(e.max, expected, 1e-3) << int(e.kind);
      EXPECT_NEAR(e.rms(), expected, 1e-3) << int(e.kind);
    }
}

TEST(AttributeDistance, CornersTakeTheirSideOfASeam) {
  // A texture seam at x = 1/2: the right side's uv jumps by 0.25. Both
  // resolutions keep the seam; a corner on it is compared with the coarse
  // face on its own side, so the error stays 0 (sampled at the vertex
  // itself it could meet the jump).
  auto jumped = [](double x, double y, float uv[2], float rgb[3], float normal[3]) {
    Linear(x, y, uv, rgb, normal);
    uv[0] += 0.25f;
  };
  const DecodedMesh full = Square(8, Linear, jumped, 0.5), coarse = Square(2, Linear, jumped, 0.5);
  const std::vector<AttributeError> errors = MeasureAttributeErrors(full, coarse, Records(1));
  EXPECT_LT(errors[2].max, 1e-3);
  // The seam moved a column over (x = 3/4 on the coarse surface): the
  // corners between are off by the jump, 0.25 x 1024 texels.
  const DecodedMesh moved = Square(4, Linear, jumped, 0.75);
  const AttributeError e = MeasureAttributeErrors(full, moved, Records(1))[2];
  EXPECT_NEAR(e.max, 256, 1e-2);
  EXPECT_GT(e.rms(), 10);
}

TEST(AttributeDistance, CoincidentFacesAreTakenFacingTheCornersWay) {
  // A double-sided sheet: each face also the other way round, with normals
  // pointing down. The top's corners find the top's faces, the bottom's
  // the bottom's, though both are equally near.
  auto two_sided = [](DecodedMesh m) {
    const size_t vertices = m.vertex_count(), faces = m.face_count();
    for (size_t v = 0; v < vertices; ++v) {
      for (int i = 0; i < 3; ++i) m.positions.push_back(m.positions[3 * v + i]);
      m.normals.insert(m.normals.end(), {0, 0, -1});
      for (int i = 0; i < 2; ++i) m.texcoords.push_back(m.texcoords[2 * v + i]);
      for (int i = 0; i < 3; ++i) m.colors.push_back(m.colors[3 * v + i]);
    }
    for (size_t f = 0; f < faces; ++f)
      for (int k : {0, 2, 1}) m.indices.push_back(m.indices[3 * f + k] + uint32_t(vertices));
    m.face_leaf.assign(m.face_count(), 0);
    return m;
  };
  const DecodedMesh full = two_sided(Square(4, Linear)), coarse = two_sided(Square(2, Linear));
  EXPECT_LT(MeasureAttributeErrors(full, coarse, Records(1))[0].max, 1e-3);
  EXPECT_LT(MeasureAttributeErrors(full, full, Records(0))[0].max, 1e-3);
}

// A plane of (n + 1)^2 vertices on the 12-bit grid's own points, with
// texture coordinates and colours linear in position, also exact at their
// quantization (steps of 4095 / n grid units, n dividing 4095). Small: the
// error bounds of a plane are slow to settle (every distance is 0, so the
// refinement runs to its limit).
Mesh LinearPlane(int n) {
  const int step = 4095 / n, colour_step = 255 / n;
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = i * step, y = j * step;
      m.positions.push_back({x, y, 0});
      m.texcoords.values.insert(m.texcoords.values.end(), {float(x / 4095), float(y / 4095)});
      m.colors.values.insert(m.colors.values.end(),
                             {float(i * colour_step / 255.0), float(j * colour_step / 255.0), 1.0f});
      m.normals.values.insert(m.normals.values.end(), {0, 0, 1});
    }
  m.texcoords.components = 2, m.colors.components = 3, m.normals.components = 3;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

TEST(AttributeError, LinearAttributesOfAnEncodedPlaneDecodeExactlyAtEveryLayer) {
  EncodeOptions options;
  options.threads = 1;
  // One leaf, few layers: each resolution's error bound on a plane costs
  // the bound's whole refinement budget (every distance is 0).
  options.levels = 0;
  options.max_layers = 4;
  EncodeReport report;
  auto encoded = EncodeMesh(LinearPlane(9), options, &report);
  ASSERT_TRUE(encoded.ok()) << encoded.status().message();
  auto dec = Decoder::Open(std::make_unique<MemorySource>(encoded.value().data(), encoded.value().size()));
  ASSERT_TRUE(dec.ok());
  const std::vector<AttributeInfo>& records = dec.value()->hierarchy().attributes;
  ASSERT_EQ(records.size(), 3u);
  size_t coarse_layers = 0;
  for (uint32_t leaf = 0; leaf < dec.value()->leaf_count(); ++leaf) {
    std::vector<int> selection(dec.value()->leaf_count(), Decoder::kAbsent);
    selection[leaf] = int(dec.value()->layer_count(leaf));
    ASSERT_TRUE(dec.value()->Select(selection).ok());
    const DecodedMesh full = dec.value()->Mesh();
    for (int l = 0; l < int(dec.value()->layer_count(leaf)); ++l, ++coarse_layers) {
      selection[leaf] = l;
      ASSERT_TRUE(dec.value()->Select(selection).ok());
      const DecodedMesh coarse = dec.value()->Mesh();
      EXPECT_LT(coarse.vertex_count(), full.vertex_count());
      for (const AttributeError& e : MeasureAttributeErrors(full, coarse, records)) {
        EXPECT_EQ(e.samples, 3 * full.face_count());
        EXPECT_LT(e.max, 1e-3) << "leaf " << leaf << " layer " << l << " attribute " << int(e.kind);
      }
    }
  }
  EXPECT_EQ(coarse_layers, 4u);
}

}  // namespace
}  // namespace vdpm::bench
