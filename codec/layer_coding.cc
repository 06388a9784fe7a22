#include "codec/layer_coding.h"

#include <algorithm>

#include "bitstream/byte_io.h"
#include "bitstream/symbol_coding.h"

namespace vdpm {

StatusOr<std::vector<uint8_t>> EncodeLayer(std::vector<PlannedSplit> splits, LeafMesh* mesh) {
  std::sort(splits.begin(), splits.end(), [](const PlannedSplit& a, const PlannedSplit& b) { return a.vs < b.vs; });
  std::vector<uint32_t> flags(mesh->vertex_count(), 0), vl_index, wedge, residual;
  std::vector<uint32_t> nb;
  SplitUndo undo;
  for (const PlannedSplit& s : splits) {
    flags[s.vs] = 1;
    mesh->SortedNeighbors(s.vs, &nb);
    auto it = std::lower_bound(nb.begin(), nb.end(), s.vl);
    uint32_t w = mesh->WedgeSize(s.vs, s.vl, s.vr);
    uint32_t vr = 0;
    if (it == nb.end() || *it != s.vl || w == 0 || !mesh->ApplySplit(s.vs, s.vl, w, s.position, &undo, &vr) || vr != s.vr)
      return Status::Error("internal: planned vertex split does not fit the mesh");
    vl_index.push_back(static_cast<uint32_t>(it - nb.begin()));
    wedge.push_back(w - 1);
    GridPos pred = mesh->PredictPosition(mesh->vertex_count() - 1);
    for (int k = 0; k < 3; ++k) residual.push_back(ZigZag(s.position[k] - pred[k]));
  }
  ByteWriter out;
  WriteSymbolStream(flags, out);
  WriteSymbolStream(vl_index, out);
  WriteSymbolStream(wedge, out);
  WriteSymbolStream(residual, out);
  return out.Take();
}

StatusOr<std::vector<VertexSplit>> DecodeLayer(const uint8_t* data, size_t size, int qbits, LeafMesh* mesh,
                                               std::vector<SplitUndo>* undo, ByteCosts* costs) {
  ByteReader in(data, size);
  const uint32_t n = mesh->vertex_count();
  std::vector<uint32_t> flags = ReadSymbolStream(in, n);
  uint32_t split_count = 0;
  for (uint32_t f : flags) {
    if (f > 1) in.Fail("split flag above 1");
    split_count += f;
  }
  std::vector<uint32_t> vl_index = ReadSymbolStream(in, split_count);
  std::vector<uint32_t> wedge = ReadSymbolStream(in, split_count);
  size_t connectivity_end = in.position();
  std::vector<uint32_t> residual = ReadSymbolStream(in, 3ull * split_count);
  if (!in.ok()) return Status::Error(in.error());
  if (!in.at_end()) return Status::Error("trailing bytes after the layer's streams");
  if (costs) {
    costs->Add(cost::kEnhancementConnectivity, connectivity_end);
    costs->Add(cost::kEnhancementGeometry, in.position() - connectivity_end);
  }
  const int32_t max_q = (int32_t(1) << qbits) - 1;
  std::vector<VertexSplit> splits;
  splits.reserve(split_count);
  std::vector<uint32_t> nb;
  size_t i = 0;
  for (uint32_t vs = 0; vs < n; ++vs) {
    if (!flags[vs]) continue;
    mesh->SortedNeighbors(vs, &nb);
    if (vl_index[i] >= nb.size()) return Status::Error("vsplit names a neighbour that does not exist");
    VertexSplit s;
    s.vs = vs;
    s.vl = nb[vl_index[i]];
    s.wedge = wedge[i] + 1;
    SplitUndo u;
    uint32_t vr;
    if (wedge[i] == UINT32_MAX || !mesh->ApplySplit(vs, s.vl, s.wedge, GridPos{0, 0, 0}, &u, &vr))
      return Status::Error("vsplit wedge does not fit the mesh around vertex " + std::to_string(vs));
    GridPos pred = mesh->PredictPosition(mesh->vertex_count() - 1);
    for (int k = 0; k < 3; ++k) {
      int64_t v = int64_t(pred[k]) + UnZigZag(residual[3 * i + k]);
      if (v < 0 || v > max_q) return Status::Error("vsplit position outside the grid");
      s.position[k] = static_cast<int32_t>(v);
    }
    mesh->SetPosition(mesh->vertex_count() - 1, s.position);
    splits.push_back(s);
    undo->push_back(std::move(u));
    ++i;
  }
  return splits;
}

}  // namespace vdpm
