#include "codec/coding/layer_coding.h"

#include <algorithm>
#include <array>

#include "bitstream/byte_io.h"
#include "bitstream/range_coder.h"
#include "codec/coding/residual_frame.h"

namespace vdpm {

namespace {

// The position predictors a layer chunk chooses from (spec section 11,
// step 7). The encoder tries each and keeps the shortest chunk.
constexpr SplitPredictor kPredictors[] = {{4, 1, 5}, {5, 5, 0}, {5, 2, 3}, {3, 1, 6}};
constexpr uint64_t kPredictorCount = sizeof kPredictors / sizeof kPredictors[0];
constexpr int kPredictorBits = 2;  // the row is the coded data's first two direct bits
static_assert(kPredictorCount == 1u << kPredictorBits, "every predictor value names a row");

// Contexts and classes by table, not by comparisons: face counts are data,
// and the comparisons become branches.
int FlagContext(const LeafMesh& mesh, uint32_t v) {
  // 1 up to 4 faces, 2 .. 5 for 5 .. 8, 6 from 9; 0 on the base border.
  static constexpr uint8_t kByFaces[10] = {1, 1, 1, 1, 1, 2, 3, 4, 5, 6};
  const int context = kByFaces[std::min<uint32_t>(mesh.FaceCount(v), 9)];
  return mesh.OnBaseBorder(v) ? 0 : context;
}

int WedgeClass(uint32_t faces) {
  static constexpr uint8_t kByFaces[9] = {0, 0, 0, 0, 0, 0, 1, 2, 3};  // 0 up to 5 faces, 1, 2, then 3 from 8
  return kByFaces[std::min<uint32_t>(faces, 8)];
}

// The tangential residual components are negated where vs lies below the
// prediction on their axis (spec section 11, step 7): the new vertex tends
// to lie on the far side of the prediction from vs, which skews the sign.
void OrientTangents(const GridPos& vs, const GridPos& prediction, const ResidualFrame& frame, std::array<int64_t, 3>* c) {
  // (x ^ m) - m negates x where m is all ones: no branch on the data.
  const int64_t ma = -int64_t(vs[frame.a] < prediction[frame.a]), mb = -int64_t(vs[frame.b] < prediction[frame.b]);
  (*c)[0] = ((*c)[0] ^ ma) - ma;
  (*c)[1] = ((*c)[1] ^ mb) - mb;
}

// Bits needed for an index below `count`.
int IndexBits(uint32_t count) {
  int bits = 0;
  while (count > 1 && ((count - 1) >> bits) != 0) ++bits;
  return bits;
}

// Marks the neighbours of the prepared split vertex (spec section 11, step
// 3), among the vertices that have flags this round.
void BlockNeighbors(const LeafMesh& mesh, std::vector<uint8_t>* blocked) {
  for (uint32_t w : mesh.PreparedNeighbors())
    if (w < blocked->size()) (*blocked)[w] = 1;
}

// The wedge is coded as its offset from half the split vertex's face count:
// collapsing an edge between vertices of similar valence leaves the removed
// vertex's faces as about half of the kept vertex's.
int32_t WedgeCentre(const LeafMesh& mesh, uint32_t vs) {
  return static_cast<int32_t>(mesh.FaceCount(vs) / 2);
}

StatusOr<std::vector<uint8_t>> EncodeLayerWith(std::vector<std::vector<PlannedSplit>> rounds, uint8_t predictor,
                                               LeafMesh* mesh, LayerModels* models, LayerRings* rings) {
  RangeEncoder rc;
  if (rings) rings->Clear(mesh->vertex_count());
  rc.Direct(predictor, kPredictorBits);
  // A local copy, written back at the end: models behind a pointer could
  // alias the mesh for the compiler (their counts are bytes), which costs
  // reloads on every bit (bunny decode 19 -> 27 ms).
  LayerModels m = *models;
  std::vector<uint8_t> blocked;
  for (size_t r = 0; r < rounds.size(); ++r) {
    std::vector<PlannedSplit>& splits = rounds[r];
    if (splits.empty()) return Status::Error("internal: empty round of vertex splits");
    std::sort(splits.begin(), splits.end(), [](const PlannedSplit& a, const PlannedSplit& b) { return a.vs < b.vs; });
    const uint32_t round_vertices = mesh->vertex_count();
    blocked.assign(round_vertices, 0);
    uint32_t next_flag = 0;  // the first vertex whose flag is not yet coded
    for (const PlannedSplit& s : splits) {
      if (s.vs >= round_vertices || s.vs < next_flag || blocked[s.vs])
        return Status::Error("internal: planned vertex splits are not independent");
      for (; next_flag < s.vs; ++next_flag)
        if (!blocked[next_flag]) rc.Bit(m.flag[FlagContext(*mesh, next_flag)], 0);
      rc.Bit(m.flag[FlagContext(*mesh, s.vs)], 1);
      next_flag = s.vs + 1;
      const int32_t centre = WedgeCentre(*mesh, s.vs);
      const int wedge_class = WedgeClass(mesh->FaceCount(s.vs));
      const uint32_t neighbors = mesh->PrepareSplit(s.vs);
      BlockNeighbors(*mesh, &blocked);
      const uint32_t w = mesh->WedgeSize(s.vs, s.vl, s.vr);
      const uint32_t vl_rank = w == 0 ? UINT32_MAX : mesh->PreparedRankOf(s.vl, w);
      uint32_t vr = 0;
      if (vl_rank == UINT32_MAX || !mesh->ApplyPreparedSplit(s.vl, w, s.position, &vr) || vr != s.vr)
        return Status::Error("internal: planned vertex split does not fit the mesh");
      rc.SInt(m.wedge[wedge_class], static_cast<int32_t>(w) - centre);
      const int bits = IndexBits(neighbors);
      if (bits <= TreeModel::kMaxTreeBits)
        rc.Tree(m.vl[bits], bits, vl_rank);
      else
        rc.Direct(vl_rank, bits);
      if (rings) {
        rings->Add(mesh->LastRing());
        if (rings->with_fans) rings->AddFan(mesh->SplitFan(), mesh->SplitSide(0), mesh->SplitSide(1), s.tag);
      }
      const GridPos pred = mesh->PredictLastSplit(kPredictors[predictor]);
      const ResidualFrame frame = ResidualFrame::FromRing(mesh->positions(), mesh->LastRing());
      std::array<int64_t, 3> coded = frame.ToCoded(
          {int64_t(s.position[0]) - pred[0], int64_t(s.position[1]) - pred[1], int64_t(s.position[2]) - pred[2]});
      OrientTangents(mesh->positions()[s.vs], pred, frame, &coded);
      for (int k = 0; k < 3; ++k) rc.SInt(k < 2 ? m.tangent : m.normal, static_cast<int32_t>(coded[k]));
    }
    // The layer ends with its last split: the decoder knows the count it
    // must reach, so the last round's remaining flags are not coded.
    if (r + 1 == rounds.size()) break;
    for (; next_flag < round_vertices; ++next_flag)
      if (!blocked[next_flag]) rc.Bit(m.flag[FlagContext(*mesh, next_flag)], 0);
  }
  *models = m;
  return rc.Finish();
}
}  // namespace

StatusOr<std::vector<uint8_t>> EncodeLayer(const std::vector<std::vector<PlannedSplit>>& rounds, LeafMesh* mesh,
                                           LayerModels* models, LayerRings* rings) {
  size_t split_count = 0;
  for (const auto& splits : rounds) split_count += splits.size();
  std::vector<uint8_t> best;
  LayerModels best_models;
  uint8_t best_predictor = 0;
  for (uint8_t p = 0; p < kPredictorCount; ++p) {
    LayerModels trial = *models;  // every trial starts where the last layer left the models
    auto bytes = EncodeLayerWith(rounds, p, mesh, &trial, rings);
    if (!bytes.ok()) return bytes.status();
    if (p == 0 || bytes->size() < best.size()) best = std::move(bytes.value()), best_predictor = p, best_models = trial;
    if (p + 1 == kPredictorCount && best_predictor == p) {  // the mesh holds the layer already
      *models = best_models;
      return best;
    }
    for (size_t i = 0; i < split_count; ++i) mesh->UndoLastSplit();
  }
  // Once more with the best, for its splits: the mesh must end holding them.
  auto again = EncodeLayerWith(rounds, best_predictor, mesh, models, rings);
  if (!again.ok()) return again.status();
  if (again.value() != best) return Status::Error("internal: layer coding is not deterministic");
  return best;
}

Status DecodeLayer(const uint8_t* data, size_t size, int qbits, uint32_t expected_vertex_count, LeafMesh* mesh,
                   LayerModels* models, ByteCosts* costs, LayerRings* rings) {
  // The hierarchy fixes how many splits the layer holds. A split decodes at
  // least five adaptive bits, each of which costs at least log2(2048/2033)
  // bits (spec 5.2): no chunk holds more than 151 splits a byte of the data
  // it reads. Even so nothing is allocated for the claim: the mesh grows
  // (amortised) with the splits the data actually decodes, so junk that
  // claims the bound fails at its first round having allocated nothing
  // (issue 14, finding 2: 300 KB of it made 1.07 GB).
  const uint32_t start_vertices = mesh->vertex_count();
  if (expected_vertex_count <= start_vertices) return Status::Error("layer adds no vertices");
  const uint64_t split_count = expected_vertex_count - start_vertices;
  if (split_count > MaxSplitsInLayerChunk(size)) return Status::Error("layer chunk too short for its split count");

  RangeDecoder rc(data, size);
  const uint32_t predictor = rc.Direct(kPredictorBits);
  LayerModels m = *models;  // local, as in EncodeLayerWith
  if (rings) rings->Clear(start_vertices);
  double connectivity_bits = 0, geometry_bits = 0;
  if (costs) rc.set_information_sink(&connectivity_bits);
  const int32_t max_q = (int32_t(1) << qbits) - 1;
  std::vector<uint8_t> blocked;
  // On corrupt data the range decoder yields arbitrary values; report a
  // truncation as such rather than as the nonsense it decodes to.
  auto fail = [&](const std::string& what) {
    return Status::Error(rc.overrun() ? "layer chunk truncated: range-coded data ends early" : what);
  };
  // Rounds until the leaf holds the hierarchy's vertex count; each round
  // reads at least one flag, so an overrun check per round bounds the work
  // by the chunk's size.
  while (mesh->vertex_count() < expected_vertex_count) {
    const uint32_t round_vertices = mesh->vertex_count();
    blocked.assign(round_vertices, 0);
    for (uint32_t vs = 0; vs < round_vertices && mesh->vertex_count() < expected_vertex_count; ++vs) {
      if (blocked[vs]) continue;  // a neighbour of an earlier split: no flag
      if (!rc.Bit(m.flag[FlagContext(*mesh, vs)])) continue;
      if (mesh->FaceCount(vs) > kMaxSplitFaces)
        return fail("vsplit of vertex " + std::to_string(vs) + ", which lies in more than 32768 faces");
      const int32_t centre = WedgeCentre(*mesh, vs);
      const int wedge_class = WedgeClass(mesh->FaceCount(vs));
      const uint32_t neighbors = mesh->PrepareSplit(vs);
      BlockNeighbors(*mesh, &blocked);
      const int64_t w = int64_t(centre) + rc.SInt(m.wedge[wedge_class]);
      if (w < 1 || w > int64_t(mesh->FaceCount(vs)))
        return fail("vsplit wedge does not fit the mesh around vertex " + std::to_string(vs));
      const int bits = IndexBits(neighbors);
      const uint32_t vl_rank = bits <= TreeModel::kMaxTreeBits ? rc.Tree(m.vl[bits], bits) : rc.Direct(bits);
      const uint32_t vl = mesh->PreparedNeighborByRank(vl_rank, static_cast<uint32_t>(w));
      if (vl == UINT32_MAX) return fail("vsplit names a neighbour that does not exist");
      uint32_t vr;
      if (!mesh->ApplyPreparedSplit(vl, static_cast<uint32_t>(w), GridPos{0, 0, 0}, &vr))
        return fail("vsplit wedge does not fit the mesh around vertex " + std::to_string(vs));
      if (rings) {
        rings->Add(mesh->LastRing());
        if (rings->with_fans) rings->AddFan(mesh->SplitFan(), mesh->SplitSide(0), mesh->SplitSide(1), 0);
      }
      const GridPos pred = mesh->PredictLastSplit(kPredictors[predictor]);
      if (costs) rc.set_information_sink(&geometry_bits);
      std::array<int64_t, 3> coded;
      for (int k = 0; k < 3; ++k) coded[k] = rc.SInt(k < 2 ? m.tangent : m.normal);
      const ResidualFrame frame = ResidualFrame::FromRing(mesh->positions(), mesh->LastRing());
      OrientTangents(mesh->positions()[vs], pred, frame, &coded);  // its own inverse
      const std::array<int64_t, 3> residual = frame.FromCoded(coded);
      GridPos position;
      for (int k = 0; k < 3; ++k) {
        const int64_t v = int64_t(pred[k]) + residual[k];
        if (v < 0 || v > max_q) return fail("vsplit position outside the grid");
        position[k] = static_cast<int32_t>(v);
      }
      if (costs) rc.set_information_sink(&connectivity_bits);
      if (rc.invalid()) return fail("layer chunk holds an integer code longer than any encoder writes");
      mesh->SetPosition(mesh->vertex_count() - 1, position);
    }
    if (mesh->vertex_count() == round_vertices) return fail("round with no vertex splits");
    if (rc.overrun()) return fail("");
  }
  if (!rc.at_end())
    return fail("trailing bytes after the layer's range-coded data");
  if (costs) {
    // Connectivity and geometry are interleaved in one range-coded piece.
    costs->AddShared(cost::kEnhancementGeometry, geometry_bits, cost::kEnhancementConnectivity, connectivity_bits, size);
  }
  *models = m;
  return Status();
}

// Version 2 with attributes (spec section 22): the geometry stream, then
// one stream per attribute; every stream but the last is preceded by its
// size.
std::vector<uint8_t> JoinLayerStreams(const std::vector<std::vector<uint8_t>>& streams) {
  ByteWriter out;
  for (size_t i = 0; i < streams.size(); ++i) {
    if (i + 1 < streams.size()) out.Varint(streams[i].size());
    out.Bytes(streams[i]);
  }
  return out.Take();
}

StatusOr<std::vector<LayerStream>> SplitLayerStreams(const uint8_t* data, size_t size, size_t attribute_count) {
  std::vector<LayerStream> streams;
  ByteReader in(data, size);
  for (size_t i = 0; i < attribute_count; ++i) {
    // Sizes count the bytes after themselves (spec section 22).
    const uint64_t n = in.Varint();
    if (!in.ok()) return Status::Error("layer chunk: " + in.error());
    if (n > in.remaining())
      return Status::Error(std::string("layer chunk: ") + (i == 0 ? "geometry stream size" : "attribute stream size") +
                           " past the chunk's end");
    const uint8_t* bytes = in.Bytes(static_cast<size_t>(n));
    streams.push_back({bytes, static_cast<size_t>(n)});
  }
  streams.push_back({data + in.position(), in.remaining()});
  return streams;
}

StatusOr<std::vector<uint8_t>> EncodeLayerChunk(const std::vector<std::vector<PlannedSplit>>& rounds, LeafMesh* mesh,
                                                LayerModels* models, const std::vector<AttributeInfo>& attributes,
                                                LeafAttributes* leaf_attributes) {
  LayerRings rings;
  for (const AttributeInfo& a : attributes) rings.with_fans = rings.with_fans || a.per_corner();
  if (rings.with_fans) mesh->set_record_fans(true);  // from the leaf's first split on: undoing needs them
  auto geometry = EncodeLayer(rounds, mesh, models, attributes.empty() ? nullptr : &rings);
  if (!geometry.ok() || attributes.empty()) return geometry;
  std::vector<std::vector<uint8_t>> streams{std::move(geometry.value())};
  leaf_attributes->models.resize(attributes.size());
  for (size_t a = 0; a < attributes.size(); ++a) {
    if (!attributes[a].per_corner()) {
      streams.push_back(EncodeAttributeStream(attributes[a], rings, leaf_attributes->values[a], mesh->positions(),
                                              &leaf_attributes->models[a]));
      continue;
    }
    auto stream = EncodeCornerAttributeStream(attributes[a], rings, leaf_attributes->planned[a], mesh->positions(),
                                              mesh->faces().size(), &leaf_attributes->values[a],
                                              &leaf_attributes->models[a]);
    if (!stream.ok()) return stream.status();
    streams.push_back(std::move(stream.value()));
  }
  return JoinLayerStreams(streams);
}

Status DecodeLayerChunk(const uint8_t* data, size_t size, int qbits, const std::vector<AttributeInfo>& attributes,
                        uint32_t decode_mask, uint32_t expected_vertex_count, LeafMesh* mesh, LayerModels* models,
                        LeafAttributes* leaf_attributes, ByteCosts* costs) {
  if (attributes.empty()) return DecodeLayer(data, size, qbits, expected_vertex_count, mesh, models, costs, nullptr);
  auto streams = SplitLayerStreams(data, size, attributes.size());
  if (!streams.ok()) return streams.status();
  const std::vector<LayerStream>& s = streams.value();
  LayerRings rings;
  for (size_t a = 0; a < attributes.size(); ++a)
    rings.with_fans = rings.with_fans || (attributes[a].per_corner() && ((decode_mask >> a) & 1));
  if (rings.with_fans) mesh->set_record_fans(true);  // from the leaf's first split on: undoing needs them
  VDPM_RETURN_IF_ERROR(DecodeLayer(s[0].data, s[0].size, qbits, expected_vertex_count, mesh, models, costs, &rings));
  if (costs) {
    size_t framing = size;  // the stream sizes
    for (const LayerStream& stream : s) framing -= stream.size;
    costs->Add(cost::kFraming, framing);
  }
  leaf_attributes->models.resize(attributes.size());
  leaf_attributes->values.resize(attributes.size());
  for (size_t a = 0; a < attributes.size(); ++a) {
    if (!((decode_mask >> a) & 1)) {  // skipped: its bytes only
      if (costs) costs->Add(cost::kEnhancementAttributes, s[a + 1].size);
      continue;
    }
    if (attributes[a].per_corner()) {
      double seam_bits = 0, value_bits = 0;
      VDPM_RETURN_IF_ERROR(DecodeCornerAttributeStream(attributes[a], s[a + 1].data, s[a + 1].size, rings,
                                                       mesh->positions(), mesh->faces().size(),
                                                       &leaf_attributes->values[a], &leaf_attributes->models[a],
                                                       costs ? &seam_bits : nullptr, costs ? &value_bits : nullptr));
      if (costs)  // seams and values interleaved in one range-coded piece
        costs->AddShared(cost::kEnhancementAttributeSeams, seam_bits, cost::kEnhancementAttributes, value_bits, s[a + 1].size);
      continue;
    }
    VDPM_RETURN_IF_ERROR(DecodeAttributeStream(attributes[a], s[a + 1].data, s[a + 1].size, rings, mesh->positions(),
                                               &leaf_attributes->values[a], &leaf_attributes->models[a]));
    if (costs) costs->Add(cost::kEnhancementAttributes, s[a + 1].size);
  }
  return Status();
}

}  // namespace vdpm
