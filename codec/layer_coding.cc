#include "codec/layer_coding.h"

#include <algorithm>

#include "bitstream/byte_io.h"
#include "bitstream/symbol_coding.h"

namespace vdpm {

namespace {
constexpr uint64_t kMaxRounds = 255;
}  // namespace

StatusOr<std::vector<uint8_t>> EncodeLayer(std::vector<std::vector<PlannedSplit>> rounds, LeafMesh* mesh) {
  std::vector<uint32_t> flags, vl_index, wedge, residual;
  std::vector<uint32_t> nb;
  ByteWriter out;
  out.Varint(rounds.size());
  for (std::vector<PlannedSplit>& splits : rounds) {
    out.Varint(splits.size());
    std::sort(splits.begin(), splits.end(), [](const PlannedSplit& a, const PlannedSplit& b) { return a.vs < b.vs; });
    const size_t first_flag = flags.size();
    flags.resize(first_flag + mesh->vertex_count(), 0);
    for (const PlannedSplit& s : splits) {
      flags[first_flag + s.vs] = 1;
      mesh->SortedNeighbors(s.vs, &nb);
      auto it = std::lower_bound(nb.begin(), nb.end(), s.vl);
      uint32_t w = mesh->WedgeSize(s.vs, s.vl, s.vr);
      uint32_t vr = 0;
      if (it == nb.end() || *it != s.vl || w == 0 || !mesh->ApplySplit(s.vs, s.vl, w, s.position, &vr) ||
          vr != s.vr)
        return Status::Error("internal: planned vertex split does not fit the mesh");
      vl_index.push_back(static_cast<uint32_t>(it - nb.begin()));
      wedge.push_back(w - 1);
      GridPos pred = mesh->PredictLastSplit();
      for (int k = 0; k < 3; ++k) residual.push_back(ZigZag(s.position[k] - pred[k]));
    }
  }
  WriteSymbolStream(flags, out);
  WriteSymbolStream(vl_index, out);
  WriteSymbolStream(wedge, out);
  WriteSymbolStream(residual, out);
  return out.Take();
}

StatusOr<std::vector<VertexSplit>> DecodeLayer(const uint8_t* data, size_t size, int qbits,
                                               uint32_t expected_vertex_count, LeafMesh* mesh, ByteCosts* costs) {
  ByteReader in(data, size);
  // Round sizes first: they fix every stream's symbol count. Each round's
  // splits add vertices, so round r's flags cover more vertices than r-1's.
  const uint64_t round_count = in.VarintAtMost(kMaxRounds, "round_count");
  if (in.ok() && round_count == 0) in.Fail("layer with no rounds");
  std::vector<uint32_t> round_splits;
  uint64_t n = mesh->vertex_count(), flag_count = 0, split_count = 0;
  for (uint64_t r = 0; r < round_count && in.ok(); ++r) {
    uint64_t s = in.VarintAtMost(std::min<uint64_t>(n, expected_vertex_count - std::min<uint64_t>(n, expected_vertex_count)),
                                 "round split_count");
    if (in.ok() && s == 0) in.Fail("round with no splits");
    round_splits.push_back(static_cast<uint32_t>(s));
    flag_count += n;
    split_count += s;
    n += s;
  }
  // The rounds must end at the hierarchy's vertex count, which bounds every
  // stream's length (at most 255 flags per vertex) before anything is allocated.
  if (in.ok() && n != expected_vertex_count) in.Fail("round sizes do not reach the hierarchy's vertex count");
  // Streams hold at most kMaxSymbolsPerByte symbols a byte: refuse counts the
  // chunk cannot hold before allocating anything for them.
  if (in.ok() && flag_count > kMaxSymbolsPerByte * size) in.Fail("layer chunk too short for its round sizes");
  // Counts are now bounded by the chunk's size: room for the layer at once.
  if (in.ok()) mesh->Reserve(n, mesh->faces().size() + 2 * split_count);
  const size_t framing_end = in.position();
  std::vector<uint32_t> flags = in.ok() ? ReadSymbolStream(in, flag_count) : std::vector<uint32_t>();
  std::vector<uint32_t> vl_index = ReadSymbolStream(in, split_count);
  std::vector<uint32_t> wedge = ReadSymbolStream(in, split_count);
  const size_t connectivity_end = in.position();
  std::vector<uint32_t> residual = ReadSymbolStream(in, 3 * split_count);
  if (!in.ok()) return Status::Error(in.error());
  if (!in.at_end()) return Status::Error("trailing bytes after the layer's streams");
  if (costs) {
    costs->Add(cost::kFraming, framing_end);
    costs->Add(cost::kEnhancementConnectivity, connectivity_end - framing_end);
    costs->Add(cost::kEnhancementGeometry, in.position() - connectivity_end);
  }
  const int32_t max_q = (int32_t(1) << qbits) - 1;
  std::vector<VertexSplit> splits;
  splits.reserve(split_count);
  size_t i = 0, flag = 0;
  for (uint32_t expected : round_splits) {
    const uint32_t round_vertices = mesh->vertex_count();
    uint32_t found = 0;
    for (uint32_t vs = 0; vs < round_vertices; ++vs, ++flag) {
      if (flags[flag] > 1) return Status::Error("split flag above 1");
      if (!flags[flag]) continue;
      if (++found > expected) return Status::Error("round has more split flags than its split_count");
      VertexSplit s;
      s.vs = vs;
      s.wedge = wedge[i] + 1;
      uint32_t vr;
      bool bad_index = false;
      if (wedge[i] == UINT32_MAX ||
          !mesh->ApplySplitByIndex(vs, vl_index[i], s.wedge, GridPos{0, 0, 0}, &s.vl, &vr, &bad_index))
        return Status::Error(bad_index ? "vsplit names a neighbour that does not exist"
                                       : "vsplit wedge does not fit the mesh around vertex " + std::to_string(vs));
      GridPos pred = mesh->PredictLastSplit();
      for (int k = 0; k < 3; ++k) {
        int64_t v = int64_t(pred[k]) + UnZigZag(residual[3 * i + k]);
        if (v < 0 || v > max_q) return Status::Error("vsplit position outside the grid");
        s.position[k] = static_cast<int32_t>(v);
      }
      mesh->SetPosition(mesh->vertex_count() - 1, s.position);
      splits.push_back(s);
      ++i;
    }
    if (found != expected) return Status::Error("round has fewer split flags than its split_count");
  }
  return splits;
}

}  // namespace vdpm
