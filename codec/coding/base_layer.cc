#include "codec/coding/base_layer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <new>
#include <stdexcept>
#include <unordered_map>

#include "bitstream/byte_io.h"
#include "bitstream/symbol_coding.h"
#include "draco/compression/config/compression_shared.h"
#include "draco/compression/decode.h"
#include "draco/compression/encode.h"
#include "draco/core/decoder_buffer.h"
#include "draco/core/encoder_buffer.h"
#include "draco/mesh/mesh.h"

namespace vdpm {
namespace {

// Draco codes positions as what they are, grid integers: a 32-bit integer
// attribute passes through exactly and, unlike explicit quantization of
// floats, needs no quantization header (17 bytes a chunk: the cow's file
// -1.5%).
//
// With `id_positions`, each vertex's position instead spells its index (16
// bits per coordinate, exact as Draco floats too). Draco's Edgebreaker
// traversal, and so its output order, depends on connectivity only;
// encoding the same connectivity with id positions shows where each vertex
// went. The encoder checks that assumption on every chunk.
constexpr int kIdBits = 16;

// The Draco attribute type that carries each kind (spec section 22).
// Normals go as GENERIC: Draco 1.5.6 does not code an integer NORMAL
// attribute losslessly (its normal-specific handling assumes floats it
// quantized itself; measured: octahedral pairs came back changed, whatever
// prediction scheme was asked for).
draco::GeometryAttribute::Type DracoType(AttributeKind kind) {
  switch (kind) {
    case AttributeKind::kNormal: return draco::GeometryAttribute::GENERIC;
    case AttributeKind::kColor: return draco::GeometryAttribute::COLOR;
    case AttributeKind::kTexCoord: return draco::GeometryAttribute::TEX_COORD;
    // Draco's MATERIAL type exists only in its transcoder builds (1.5.6:
    // not in the bitstream stock decoders read): GENERIC, one component.
    case AttributeKind::kMaterial: return draco::GeometryAttribute::GENERIC;
  }
  return draco::GeometryAttribute::GENERIC;
}

// Draco points: one per vertex without per-corner attributes; with them,
// one per distinct (vertex, per-corner values) of the faces' corners, so
// that Draco codes each seam as an attribute seam. Positions (and per-vertex
// attributes) map every point of a vertex to the vertex's value, which
// keeps Draco's connectivity, and so its traversal, the vertices'.
struct DracoPoints {
  std::vector<uint32_t> vertex;          // per point
  std::vector<uint32_t> first_corner;    // per point: a corner 3 f + k that uses it
  std::vector<uint32_t> corner_point;    // per corner 3 f + k
};

DracoPoints PointsOf(const BaseMesh& base) {
  DracoPoints pts;
  bool per_corner = false;
  for (const AttributeInfo& a : base.attribute_info) per_corner = per_corner || a.per_corner();
  const size_t corners = 3 * base.faces.size();
  pts.corner_point.resize(corners);
  if (!per_corner) {
    pts.vertex.resize(base.vertices.size());
    for (uint32_t v = 0; v < pts.vertex.size(); ++v) pts.vertex[v] = v;
    pts.first_corner.assign(base.vertices.size(), 0);
    for (uint32_t c = 0; c < corners; ++c) {
      pts.corner_point[c] = base.faces[c / 3][c % 3];
      pts.first_corner[pts.corner_point[c]] = c;
    }
    return pts;
  }
  std::map<std::vector<int32_t>, uint32_t> point_of;
  std::vector<int32_t> key;
  for (uint32_t c = 0; c < corners; ++c) {
    const uint32_t v = base.faces[c / 3][c % 3];
    key.assign(1, static_cast<int32_t>(v));
    for (size_t a = 0; a < base.attribute_info.size(); ++a) {
      if (!base.attribute_info[a].per_corner()) continue;
      const size_t n = base.attribute_info[a].components;
      key.insert(key.end(), &base.attributes[a][n * c], &base.attributes[a][n * (c + 1)]);
    }
    auto [it, inserted] = point_of.emplace(key, static_cast<uint32_t>(pts.vertex.size()));
    if (inserted) pts.vertex.push_back(v), pts.first_corner.push_back(c);
    pts.corner_point[c] = it->second;
  }
  return pts;
}

std::unique_ptr<draco::Mesh> BuildDracoMesh(const BaseMesh& base, const DracoPoints& pts, bool id_positions,
                                            DracoPositions type) {
  auto mesh = std::make_unique<draco::Mesh>();
  const uint32_t n = static_cast<uint32_t>(base.vertices.size());
  const uint32_t np = static_cast<uint32_t>(pts.vertex.size());
  mesh->set_num_points(np);
  const bool as_float = type == DracoPositions::kQuantizedFloat;
  // A per-vertex attribute: n values, each point mapped to its vertex's.
  auto per_vertex = [&](int id) {
    for (uint32_t p = 0; p < np; ++p)
      mesh->attribute(id)->SetPointMapEntry(draco::PointIndex(p), draco::AttributeValueIndex(pts.vertex[p]));
  };
  draco::GeometryAttribute pos;
  pos.Init(draco::GeometryAttribute::POSITION, nullptr, 3, as_float ? draco::DT_FLOAT32 : draco::DT_INT32, false, 12, 0);
  int pos_id = mesh->AddAttribute(pos, false, n);
  for (uint32_t i = 0; i < n; ++i) {
    const GridPos& q = base.vertices[i].q;
    int32_t p[3] = {q[0], q[1], q[2]};
    if (id_positions) {
      p[0] = static_cast<int32_t>(i & ((1u << kIdBits) - 1));
      p[1] = static_cast<int32_t>(i >> kIdBits);
      p[2] = 0;
    }
    const float f[3] = {float(p[0]), float(p[1]), float(p[2])};  // exact: below 2^24
    if (as_float)
      mesh->attribute(pos_id)->SetAttributeValue(draco::AttributeValueIndex(i), f);
    else
      mesh->attribute(pos_id)->SetAttributeValue(draco::AttributeValueIndex(i), p);
  }
  per_vertex(pos_id);
  // Attributes (version 2) as integer attributes after the position.
  for (size_t a = 0; a < base.attribute_info.size(); ++a) {
    const AttributeInfo& info = base.attribute_info[a];
    draco::GeometryAttribute att;
    att.Init(DracoType(info.kind), nullptr, info.components, draco::DT_INT32, false, 4 * info.components, 0);
    const size_t c = info.components;
    if (info.per_corner()) {
      const int id = mesh->AddAttribute(att, true, np);
      for (uint32_t p = 0; p < np; ++p)
        mesh->attribute(id)->SetAttributeValue(draco::AttributeValueIndex(p), &base.attributes[a][c * pts.first_corner[p]]);
    } else {
      const int id = mesh->AddAttribute(att, false, n);
      for (uint32_t i = 0; i < n; ++i)
        mesh->attribute(id)->SetAttributeValue(draco::AttributeValueIndex(i), &base.attributes[a][c * i]);
      per_vertex(id);
    }
  }
  for (size_t f = 0; f < base.faces.size(); ++f)
    mesh->AddFace({draco::PointIndex(pts.corner_point[3 * f]), draco::PointIndex(pts.corner_point[3 * f + 1]),
                   draco::PointIndex(pts.corner_point[3 * f + 2])});
  return mesh;
}

// `float_bits`: quantize a float position attribute at that many bits,
// origin 0 and range 2^bits - 1, making Draco's step exactly 1.
StatusOr<std::vector<uint8_t>> DracoEncode(const draco::Mesh& mesh, int float_bits,
                                           int prediction = draco::PREDICTION_UNDEFINED) {
  draco::Encoder encoder;
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  encoder.SetSpeedOptions(0, 0);
  if (prediction != draco::PREDICTION_UNDEFINED)
    encoder.SetAttributePredictionScheme(draco::GeometryAttribute::POSITION, prediction);
  if (float_bits > 0) {
    const float origin[3] = {0, 0, 0};
    encoder.SetAttributeExplicitQuantization(draco::GeometryAttribute::POSITION, float_bits, 3, origin,
                                             float((1 << float_bits) - 1));
  }
  draco::EncoderBuffer buffer;
  draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) return Status::Error(std::string("Draco encoder: ") + status.error_msg());
  return std::vector<uint8_t>(buffer.data(), buffer.data() + buffer.size());
}

StatusOr<std::unique_ptr<draco::Mesh>> DracoDecode(const uint8_t* data, size_t size) {
  // Draco allocates for its declared counts with std::vector: up to about
  // 34 bytes a declared face (spec section 13): about 9 KB per byte of a
  // chunk at version 1's 256 faces a byte, 1.1 KB at version 2's 32
  // (MaxBaseFacesPerDracoByte). Where the allocator refuses, that is this
  // chunk's error, never an exception through the decoder.
  try {
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(data), size);
    draco::Decoder decoder;
    auto result = decoder.DecodeMeshFromBuffer(&buffer);
    if (!result.ok()) return Status::Error(std::string("malformed Draco mesh: ") + result.status().error_msg());
    return std::move(result).value();
  } catch (const std::bad_alloc&) {
    return Status::Error("out of memory decoding the Draco mesh (" + std::to_string(size) + " bytes)");
  } catch (const std::length_error&) {
    return Status::Error("Draco mesh too large to decode (" + std::to_string(size) + " bytes)");
  }
}

// Rotation-invariant key of an oriented triangle.
Triangle Canonical(Triangle t) {
  while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
  return t;
}

struct TriangleHash {
  size_t operator()(const Triangle& t) const {
    return (size_t(t[0]) * 0x9E3779B97F4A7C15ull) ^ (size_t(t[1]) << 20) ^ t[2];
  }
};

}  // namespace

std::vector<LeafBase> SplitBaseByLeaf(const BaseMesh& base, uint32_t leaf_count) {
  // Local ids follow key order (spec section 9). Rank the vertices by key
  // once; a decoded base is in key order already, so that costs nothing.
  const uint32_t n = static_cast<uint32_t>(base.vertices.size());
  std::vector<uint32_t> by_rank(n);
  for (uint32_t v = 0; v < n; ++v) by_rank[v] = v;
  if (!std::is_sorted(base.vertices.begin(), base.vertices.end()))
    std::sort(by_rank.begin(), by_rank.end(), [&](uint32_t a, uint32_t b) { return base.vertices[a] < base.vertices[b]; });
  std::vector<uint32_t> rank(n);
  for (uint32_t r = 0; r < n; ++r) rank[by_rank[r]] = r;
  std::vector<std::vector<uint32_t>> leaf_faces(leaf_count);
  for (uint32_t f = 0; f < base.faces.size(); ++f) leaf_faces[base.face_leaf[f]].push_back(f);

  std::vector<LeafBase> leaves(leaf_count);
  std::vector<uint32_t> local(n), ranks, seen(n, UINT32_MAX);
  for (uint32_t leaf = 0; leaf < leaf_count; ++leaf) {
    // Each vertex once (a vertex is in about six faces), then in key order.
    ranks.clear();
    for (uint32_t f : leaf_faces[leaf])
      for (uint32_t v : base.faces[f])
        if (seen[v] != leaf) seen[v] = leaf, ranks.push_back(rank[v]);
    std::sort(ranks.begin(), ranks.end());
    LeafBase& out = leaves[leaf];
    out.attributes.resize(base.attributes.size());
    auto per_corner = [&](size_t a) { return a < base.attribute_info.size() && base.attribute_info[a].per_corner(); };
    for (uint32_t i = 0; i < ranks.size(); ++i) {
      const uint32_t v = by_rank[ranks[i]];
      local[v] = i;
      out.vertices.push_back(base.vertices[v]);
      for (size_t a = 0; a < base.attributes.size(); ++a) {
        if (base.attributes[a].empty() || per_corner(a)) continue;  // not read, or per corner (below)
        const size_t c = base.attribute_info[a].components;
        out.attributes[a].insert(out.attributes[a].end(), &base.attributes[a][c * v], &base.attributes[a][c * (v + 1)]);
      }
    }
    for (uint32_t f : leaf_faces[leaf]) {
      out.faces.push_back({local[base.faces[f][0]], local[base.faces[f][1]], local[base.faces[f][2]]});
      for (size_t a = 0; a < base.attributes.size(); ++a) {
        if (base.attributes[a].empty() || !per_corner(a)) continue;
        const size_t c = base.attribute_info[a].components;
        out.attributes[a].insert(out.attributes[a].end(), &base.attributes[a][c * 3 * f], &base.attributes[a][c * 3 * (f + 1)]);
      }
    }
  }
  return leaves;
}

StatusOr<std::vector<uint8_t>> EncodeBaseChunk(const BaseMesh& base, uint32_t leaf_count, int qbits,
                                               uint16_t format_version, DracoPositions positions) {
  // Learn Draco's point and face order from an encoding whose positions
  // spell vertex ids, then store the real one after checking that both
  // decode to the same order.
  const int32_t max_q = (int32_t(1) << qbits) - 1;
  for (const VertexKey& k : base.vertices)
    for (int32_t c : k.q)
      if (c < 0 || c > max_q) return Status::Error("internal: base vertex off the grid");
  const bool as_float = positions == DracoPositions::kQuantizedFloat;
  const DracoPoints points = PointsOf(base);
  auto with_ids = DracoEncode(*BuildDracoMesh(base, points, true, positions), as_float ? kIdBits : 0);
  if (!with_ids.ok()) return with_ids.status();
  // Draco's default position prediction (parallelograms) suits filled
  // meshes; the plain difference from the previous vertex suits the thin
  // strips along joint boundaries that most leaf bases are (cow: 2% off the
  // file). Any Draco decoder reads either: keep the shorter.
  const auto draco_mesh = BuildDracoMesh(base, points, false, positions);
  auto plain = DracoEncode(*draco_mesh, as_float ? qbits : 0);
  if (!plain.ok()) return plain.status();
  auto difference = DracoEncode(*draco_mesh, as_float ? qbits : 0, draco::PREDICTION_DIFFERENCE);
  if (difference.ok() && difference->size() < plain->size()) plain = std::move(difference);
  auto decoded_ids = DracoDecode(with_ids->data(), with_ids->size());
  auto decoded = DracoDecode(plain->data(), plain->size());
  if (!decoded_ids.ok() || !decoded.ok()) return Status::Error("Draco could not decode its own base mesh");
  const draco::Mesh& a = *decoded_ids.value();
  const draco::Mesh& b = *decoded.value();
  if (a.num_points() != b.num_points() || a.num_faces() != b.num_faces())
    return Status::Error("Draco's vertex order depends on attributes; cannot map base vertices");
  const draco::PointAttribute* pos_a = a.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  const draco::PointAttribute* pos_b = b.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  std::vector<uint32_t> point_vertex(a.num_points());
  for (uint32_t p = 0; p < a.num_points(); ++p) {
    int32_t pa[3], pb[3];
    if (!pos_a->ConvertValue<int32_t, 3>(pos_a->mapped_index(draco::PointIndex(p)), pa) ||
        !pos_b->ConvertValue<int32_t, 3>(pos_b->mapped_index(draco::PointIndex(p)), pb) || pa[0] < 0 || pa[1] < 0)
      return Status::Error("Draco changed the base mesh's vertices");
    const uint64_t id = uint64_t(pa[0]) | uint64_t(pa[1]) << kIdBits;
    if (id >= base.vertices.size()) return Status::Error("Draco changed the base mesh's vertices");
    const GridPos& q = base.vertices[id].q;
    if (pb[0] != q[0] || pb[1] != q[1] || pb[2] != q[2])
      return Status::Error("Draco's vertex order depends on positions; cannot map base vertices");
    point_vertex[p] = static_cast<uint32_t>(id);
    // Per-vertex attributes must come back exactly (integer attributes are
    // lossless); per-corner ones are checked face by face below.
    for (size_t att = 0; att < base.attributes.size(); ++att) {
      if (base.attribute_info[att].per_corner()) continue;
      const draco::PointAttribute* pa_att = b.attribute(static_cast<int32_t>(att + 1));
      const int c = base.attribute_info[att].components;
      int32_t v[4] = {0, 0, 0, 0};
      if (!pa_att || !pa_att->ConvertValue<int32_t>(pa_att->mapped_index(draco::PointIndex(p)), static_cast<int8_t>(c), v) ||
          !std::equal(v, v + c, &base.attributes[att][size_t(c) * id]))
        return Status::Error(std::string("Draco changed the base's ") + base.attribute_info[att].name() );
    }
  }
  std::unordered_map<Triangle, uint32_t, TriangleHash> face_index;
  for (uint32_t f = 0; f < base.faces.size(); ++f) face_index[Canonical(base.faces[f])] = f;
  std::vector<uint32_t> decoded_face_leaf(b.num_faces());
  for (uint32_t f = 0; f < b.num_faces(); ++f) {
    const auto& fa = a.face(draco::FaceIndex(f));
    const auto& fb = b.face(draco::FaceIndex(f));
    if (fa != fb) return Status::Error("Draco's face order depends on positions; cannot map base faces");
    Triangle t = {point_vertex[fa[0].value()], point_vertex[fa[1].value()], point_vertex[fa[2].value()]};
    auto it = face_index.find(Canonical(t));
    if (it == face_index.end()) return Status::Error("Draco changed a base face; cannot map base faces");
    decoded_face_leaf[f] = base.face_leaf[it->second];
    for (size_t att = 0; att < base.attributes.size(); ++att) {
      const AttributeInfo& info = base.attribute_info[att];
      if (!info.per_corner()) continue;
      const draco::PointAttribute* pa_att = b.attribute(static_cast<int32_t>(att + 1));
      const int c = info.components;
      for (int k = 0; k < 3; ++k) {
        int32_t v[4] = {0, 0, 0, 0};
        const Triangle& mine = base.faces[it->second];
        const int at = mine[0] == t[k] ? 0 : mine[1] == t[k] ? 1 : 2;
        if (!pa_att || !pa_att->ConvertValue<int32_t>(pa_att->mapped_index(fb[k]), static_cast<int8_t>(c), v) ||
            !std::equal(v, v + c, &base.attributes[att][size_t(c) * (3 * it->second + at)]))
          return Status::Error(std::string("Draco changed the base's ") + info.name());
      }
    }
  }

  const uint64_t most_per_byte = MaxBaseFacesPerDracoByte(format_version);
  if (base.faces.size() > most_per_byte * plain->size())
    return Status::Error("a base of " + std::to_string(base.faces.size()) + " faces codes in " +
                         std::to_string(plain->size()) + " Draco bytes, beyond the format's " +
                         std::to_string(most_per_byte) + " faces a byte");
  ByteWriter out;
  out.Varint(plain->size());
  out.Bytes(*plain);
  // Tie ranks: tie_mode 0 when every rank is 0, else 1 and a symbol stream
  // of one rank per Draco point (mostly zeros, so rANS codes them in well
  // under a bit each).
  std::vector<uint32_t> ranks(a.num_points());
  bool any_tie = false;
  for (uint32_t p = 0; p < a.num_points(); ++p) {
    ranks[p] = base.vertices[point_vertex[p]].t;
    any_tie = any_tie || ranks[p] != 0;
  }
  out.U8(any_tie ? 1 : 0);
  if (any_tie) WriteSymbolStream(ranks, out);
  if (leaf_count > 1) {
    std::vector<uint32_t> deltas(decoded_face_leaf.size());
    uint32_t prev = 0;
    for (size_t f = 0; f < deltas.size(); ++f) {
      deltas[f] = (decoded_face_leaf[f] + leaf_count - prev) % leaf_count;
      prev = decoded_face_leaf[f];
    }
    WriteSymbolStream(deltas, out);
  }
  return out.Take();
}

bool HasDirectedEdgeTwice(const std::vector<Triangle>& faces, uint32_t vertex_count) {
  // Linear: bucket the edges by their first vertex (a counting sort), then
  // stamp each bucket's second vertices.
  std::vector<uint32_t> start(vertex_count + 1, 0);
  for (const Triangle& t : faces)
    for (uint32_t a : t) ++start[a + 1];
  for (uint32_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> fill(start.begin(), start.end() - 1), second(3 * faces.size());
  for (const Triangle& t : faces)
    for (int k = 0; k < 3; ++k) second[fill[t[k]]++] = t[k == 2 ? 0 : k + 1];
  std::vector<uint32_t> stamp(vertex_count, UINT32_MAX);
  for (uint32_t a = 0; a < vertex_count; ++a)
    for (uint32_t i = start[a]; i < start[a + 1]; ++i) {
      if (stamp[second[i]] == a) return true;
      stamp[second[i]] = a;
    }
  return false;
}

namespace {

// Spec section 10: the Draco header's fields up to the face count, read
// before Draco sees the mesh, since Draco allocates for the counts it
// declares before it reads the data that would contradict them.
Status CheckDracoHeader(const uint8_t* data, size_t size, uint64_t expected_faces, uint16_t format_version) {
  ByteReader in(data, size);
  const uint8_t* magic = in.Bytes(5);
  const uint8_t major = in.U8(), minor = in.U8(), geometry = in.U8(), method = in.U8();
  const uint16_t flags = in.U16();
  in.U8();  // traversal decoder type: Draco checks it
  const uint64_t encoded_vertices = in.Varint(), faces = in.Varint();
  if (!in.ok()) return Status::Error("Draco mesh header: " + in.error());
  if (std::memcmp(magic, "DRACO", 5) != 0) return Status::Error("base chunk does not hold a Draco mesh");
  if (major != 2 || minor != 2) return Status::Error("Draco bitstream version is not 2.2");
  if (geometry != 1 || method != 1) return Status::Error("Draco data is not an Edgebreaker-coded mesh");
  if (flags != 0) return Status::Error("Draco header flags are not 0 (metadata)");
  if (faces != expected_faces)
    return Status::Error("Draco mesh declares " + std::to_string(faces) + " faces; the hierarchy says " +
                         std::to_string(expected_faces));
  if (encoded_vertices > 3 * faces) return Status::Error("Draco mesh declares more vertices than its faces have corners");
  const uint64_t most_per_byte = MaxBaseFacesPerDracoByte(format_version);
  if (faces > most_per_byte * size)
    return Status::Error("Draco mesh declares more than " + std::to_string(most_per_byte) + " faces per byte");
  return Status();
}

}  // namespace

namespace {
// Spec section 22 (version 2): the Draco mesh holds the position then
// exactly the hierarchy's attributes, each of its Draco type and component count and an
// integer data type; every component in 0 .. max_value(), equal on every
// Draco copy of one vertex (key).
Status ReadDracoAttributes(const draco::Mesh& mesh, uint16_t format_version, const std::vector<AttributeInfo>& attributes,
                           uint32_t read_mask, const std::vector<uint32_t>& point_vertex, BaseMesh* base) {
  // Version 1 says nothing of further Draco attributes: they are ignored.
  if (format_version < 2) return Status();
  if (static_cast<size_t>(mesh.num_attributes()) != 1 + attributes.size())
    return Status::Error("Draco mesh has " + std::to_string(mesh.num_attributes()) + " attributes; the hierarchy says " +
                         std::to_string(1 + attributes.size()) + " (position and " + std::to_string(attributes.size()) + ")");
  if (mesh.attribute(0)->attribute_type() != draco::GeometryAttribute::POSITION)
    return Status::Error("Draco mesh's first attribute is not its position");
  const size_t vertices = base->vertices.size();
  base->attribute_info = attributes;
  base->attributes.assign(attributes.size(), {});
  for (size_t a = 0; a < attributes.size(); ++a) {
    const AttributeInfo& info = attributes[a];
    const draco::PointAttribute* att = mesh.attribute(static_cast<int32_t>(a + 1));
    if (att->attribute_type() != DracoType(info.kind) || att->num_components() != info.components)
      return Status::Error(std::string("Draco attribute ") + std::to_string(a + 1) + " is not the hierarchy's " + info.name() +
                           " of " + std::to_string(info.components) + " components");
    const draco::DataType type = att->data_type();
    if (type < draco::DT_INT8 || type > draco::DT_UINT32)
      return Status::Error(std::string("Draco ") + info.name() + " are not of an integer type (8 to 32 bits)");
    if (!((read_mask >> a) & 1)) continue;
    const size_t c = info.components;
    std::vector<int32_t>& out = base->attributes[a];
    const int32_t max = info.max_value();
    if (info.per_corner()) {
      // Each face corner takes its Draco point's value (faces in Draco's order).
      out.assign(c * 3 * mesh.num_faces(), 0);
      for (uint32_t f = 0; f < mesh.num_faces(); ++f)
        for (int k = 0; k < 3; ++k) {
          const draco::PointIndex p = mesh.face(draco::FaceIndex(f))[k];
          if (p.value() >= point_vertex.size()) return Status::Error("Draco face names a missing point");
          int32_t v[4] = {0, 0, 0, 0};
          if (!att->ConvertValue<int32_t>(att->mapped_index(p), static_cast<int8_t>(c), v))
            return Status::Error(std::string("unreadable Draco ") + info.name());
          for (size_t i = 0; i < c; ++i) {
            if (v[i] < 0 || v[i] > max)
              return Status::Error(std::string("base ") + info.name() + " value outside 0 .. " + std::to_string(max));
            out[c * (3 * f + k) + i] = v[i];
          }
        }
      // A material is the face's: every corner of a face carries it (spec section 23).
      if (info.kind == AttributeKind::kMaterial)
        for (uint32_t f = 0; f < mesh.num_faces(); ++f)
          if (out[3 * f] != out[3 * f + 1] || out[3 * f] != out[3 * f + 2])
            return Status::Error("base face " + std::to_string(f) + " has corners of different materials");
      continue;
    }
    out.assign(c * vertices, 0);
    std::vector<uint8_t> seen(vertices, 0);
    for (uint32_t p = 0; p < point_vertex.size(); ++p) {
      int32_t v[4] = {0, 0, 0, 0};
      if (!att->ConvertValue<int32_t>(att->mapped_index(draco::PointIndex(p)), static_cast<int8_t>(c), v))
        return Status::Error(std::string("unreadable Draco ") + info.name());
      const uint32_t vertex = point_vertex[p];
      for (size_t k = 0; k < c; ++k) {
        if (v[k] < 0 || v[k] > max)
          return Status::Error(std::string("base ") + info.name() + " value outside 0 .. " + std::to_string(max));
        if (seen[vertex] && out[c * vertex + k] != v[k])
          return Status::Error(std::string("Draco copies of one base vertex carry different ") + info.name());
        out[c * vertex + k] = v[k];
      }
      seen[vertex] = 1;
    }
  }
  return Status();
}
}  // namespace

StatusOr<BaseMesh> DecodeBaseChunk(const uint8_t* data, size_t size, uint32_t leaf_count, int qbits,
                                   uint64_t expected_faces, uint16_t format_version, ByteCosts* costs,
                                   const std::vector<AttributeInfo>& attributes, uint32_t read_mask) {
  ByteReader in(data, size);
  size_t start = in.position();
  uint64_t draco_size = in.VarintAtMost(in.remaining(), "draco_size");
  const uint8_t* draco_bytes = in.Bytes(static_cast<size_t>(draco_size));
  if (!in.ok()) return Status::Error(in.error());
  size_t framing = in.position() - start - draco_size;
  VDPM_RETURN_IF_ERROR(CheckDracoHeader(draco_bytes, static_cast<size_t>(draco_size), expected_faces, format_version));
  auto decoded = DracoDecode(draco_bytes, static_cast<size_t>(draco_size));
  if (!decoded.ok()) return decoded.status();
  const draco::Mesh& mesh = *decoded.value();
  const draco::PointAttribute* pos = mesh.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!pos || pos->num_components() != 3) return Status::Error("Draco mesh has no 3-component position");
  const uint32_t np = mesh.num_points();
  const int32_t max_q = (int32_t(1) << qbits) - 1;
  std::vector<VertexKey> point_key(np);
  for (uint32_t p = 0; p < np; ++p) {
    float v[3] = {0, 0, 0};
    const draco::AttributeValueIndex at = pos->mapped_index(draco::PointIndex(p));
    if (pos->data_type() == draco::DT_BOOL) {
      // Draco converts a bool component by loading its byte as a C++ bool,
      // undefined for bytes other than 0 and 1 (a fuzzed chunk held 68):
      // read here, and refuse other bytes.
      const uint8_t* bytes = pos->GetAddress(at);
      for (int k = 0; k < 3; ++k) {
        if (bytes[k] > 1) return Status::Error("unreadable Draco position (a bool component neither 0 nor 1)");
        v[k] = bytes[k];
      }
    } else if (!pos->ConvertValue<float, 3>(at, v)) {
      return Status::Error("unreadable Draco position");
    }
    for (int k = 0; k < 3; ++k) {
      if (!(v[k] >= 0 && v[k] <= max_q) || v[k] != std::floor(v[k]))
        return Status::Error("base vertex position is not on the grid");
      point_key[p].q[k] = static_cast<int32_t>(v[k]);
    }
  }
  size_t keys_start = in.position();
  const uint8_t tie_mode = in.U8();
  if (in.ok() && tie_mode > 1) in.Fail("tie_mode above 1");
  if (in.ok() && tie_mode == 1) {
    std::vector<uint32_t> ranks = ReadSymbolStream(in, np);
    for (uint32_t p = 0; p < ranks.size(); ++p) point_key[p].t = ranks[p];
  }
  if (!in.ok()) return Status::Error(in.error());
  size_t keys_bytes = in.position() - keys_start;

  BaseMesh base;
  // Distinct keys, in key order; Draco copies of one vertex share a key.
  std::vector<uint32_t> order(np);
  for (uint32_t p = 0; p < np; ++p) order[p] = p;
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return point_key[a] < point_key[b]; });
  std::vector<uint32_t> point_vertex(np);
  for (uint32_t i = 0; i < np; ++i) {
    if (i == 0 || !(point_key[order[i]] == point_key[order[i - 1]])) base.vertices.push_back(point_key[order[i]]);
    point_vertex[order[i]] = static_cast<uint32_t>(base.vertices.size() - 1);
  }
  VDPM_RETURN_IF_ERROR(ReadDracoAttributes(mesh, format_version, attributes, read_mask, point_vertex, &base));
  for (uint32_t f = 0; f < mesh.num_faces(); ++f) {
    const auto& face = mesh.face(draco::FaceIndex(f));
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      if (face[k].value() >= np) return Status::Error("Draco face names a missing point");
      t[k] = point_vertex[face[k].value()];
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return Status::Error("base face repeats a vertex");
    base.faces.push_back(t);
  }
  if (HasDirectedEdgeTwice(base.faces, static_cast<uint32_t>(base.vertices.size())))
    return Status::Error("base mesh has a directed edge in two faces");
  size_t leaf_start = in.position();
  if (leaf_count > 1) {
    std::vector<uint32_t> deltas = ReadSymbolStream(in, base.faces.size());
    if (!in.ok()) return Status::Error("face_leaf: " + in.error());
    uint32_t prev = 0;
    for (uint32_t d : deltas) {
      if (d >= leaf_count) return Status::Error("face_leaf delta out of range");
      prev = (prev + d) % leaf_count;
      base.face_leaf.push_back(prev);
    }
  } else {
    base.face_leaf.assign(base.faces.size(), 0);
  }
  if (!in.at_end()) return Status::Error("trailing bytes after the base chunk");
  if (costs) {
    costs->Add(cost::kFraming, framing);
    costs->Add(cost::kBaseMesh, draco_size);
    costs->Add(cost::kBaseVertexKeys, keys_bytes);
    costs->Add(cost::kBaseFaceLeaf, in.position() - leaf_start);
  }
  return base;
}

StatusOr<std::vector<LeafBase>> DecodeNodeBase(const Hierarchy& h, uint32_t node, const uint8_t* data, size_t size,
                                               ByteCosts* costs, uint32_t read_mask) {
  const Tree& tree = h.tree;
  const uint32_t first = tree.FirstLeafUnder(node), count = tree.LeavesUnder(node);
  const NodeInfo& n = h.nodes[node];
  auto base = DecodeBaseChunk(data, size, count, h.grid.bits, n.base_face_count, h.format_version, costs,
                              h.attributes, read_mask);
  if (!base.ok()) return base.status();
  if (base->vertices.size() != n.base_vertex_count || base->faces.size() != n.base_face_count)
    return Status::Error("disagrees with the hierarchy's counts: " + std::to_string(base->vertices.size()) + " vertices, " +
                         std::to_string(base->faces.size()) + " faces; the hierarchy says " +
                         std::to_string(n.base_vertex_count) + " and " + std::to_string(n.base_face_count));
  std::vector<LeafBase> leaves = SplitBaseByLeaf(base.value(), count);
  for (uint32_t i = 0; i < count; ++i) {
    const LayerInfo& want = h.leaf_layers[first + i][0];
    if (leaves[i].vertices.size() != want.vertex_count || leaves[i].faces.size() != want.face_count)
      return Status::Error("leaf " + std::to_string(first + i) + "'s part disagrees with the hierarchy's counts");
  }
  return leaves;
}

}  // namespace vdpm
