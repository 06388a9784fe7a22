// Writes the conformance vectors (conformance/vectors/): valid files and
// streams with the canonical hashes of several selections, and invalid files
// a decoder must reject, each with a README line. This is the explicit
// update command: scripts/update-vectors.sh runs it; nothing else rewrites
// the vectors.
//
// usage: make_vectors SOURCE_DIR OUT_DIR
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "bitstream/byte_io.h"
#include "bitstream/container.h"
#include "bitstream/packet.h"
#include "bitstream/crc32c.h"
#include "bitstream/range_coder.h"
#include "bitstream/symbol_coding.h"
#include "codec/decoding/canonical.h"
#include "codec/decoding/decoder.h"
#include "codec/coding/encoder.h"
#include "codec/coding/base_layer.h"
#include "codec/coding/hierarchy.h"
#include "codec/coding/layer_coding.h"
#include "codec/coding/leaf_mesh.h"
#include "codec/coding/materials.h"
#include "codec/io/mesh_io.h"
#include "codec/coding/residual_frame.h"
#include "codec/view/server.h"
#include "codec/io/shapes.h"
#include "codec/decoding/stream_decoder.h"
#include "draco/compression/entropy/symbol_encoding.h"
#include "draco/core/encoder_buffer.h"

namespace {

using Bytes = std::vector<uint8_t>;
std::string g_out;
// The format version whose vectors are written (make_vectors' third argument).
uint16_t g_version = 1;
std::ostringstream g_valid_readme, g_invalid_readme, g_valid_expected, g_invalid_expected;

void Die(const std::string& why) {
  std::fprintf(stderr, "make_vectors: %s\n", why.c_str());
  std::exit(1);
}

// The vector set being written: "" for the frozen v1 set, then the
// directory of the additions (written beside the frozen files, never over them).
std::string g_set;

void Write(const std::string& path, const Bytes& bytes) {
  std::ofstream out(g_out + "/" + g_set + path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) Die("cannot write " + path);
}

Bytes Encode(const vdpm::Mesh& mesh, uint32_t k, uint32_t levels, int qbits, uint32_t layers, bool vertex_map = false) {
  vdpm::EncodeOptions o;
  o.format_version = g_version;
  o.vertex_map = vertex_map;
  o.k = k;
  o.levels = levels;
  o.qbits = qbits;
  o.max_layers = layers;
  vdpm::EncodeReport report;
  auto bytes = vdpm::EncodeMesh(mesh, o, &report);
  if (!bytes.ok()) Die(bytes.status().message());
  return bytes.value();
}

std::string HashOf(const Bytes& file, const std::vector<int>& selection) {
  auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(file.data(), file.size()));
  if (!d.ok()) Die(d.status().message());
  vdpm::Status st = d.value()->Select(selection);
  if (!st.ok()) Die(st.message());
  return vdpm::CanonicalHash(d.value()->Mesh());
}

// Records a valid file with hashes for: all, base, and a mixed selection.
void Valid(const std::string& name, const Bytes& file, const std::string& what) {
  Write("valid/" + name, file);
  auto opened = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(file.data(), file.size()));
  if (!opened.ok()) Die(name + ": " + opened.status().message());
  auto d = std::move(opened.value());
  const uint32_t leaves = d->leaf_count();
  std::vector<int> all(leaves), base(leaves, 0), mixed(leaves, vdpm::Decoder::kAbsent);
  std::string mixed_spec;
  for (uint32_t i = 0; i < leaves; ++i) {
    all[i] = static_cast<int>(d->layer_count(i));
    if (i % 3 == 2 && leaves > 1) continue;  // every third leaf left out
    mixed[i] = static_cast<int>(std::min<uint32_t>(i % 4, d->layer_count(i)));
    mixed_spec += (mixed_spec.empty() ? "" : ",") + std::to_string(i) + ":" + std::to_string(mixed[i]);
  }
  g_valid_expected << name << " all " << HashOf(file, all) << "\n";
  g_valid_expected << name << " base " << HashOf(file, base) << "\n";
  g_valid_expected << name << " " << mixed_spec << " " << HashOf(file, mixed) << "\n";
  g_valid_readme << "| `" << name << "` | " << file.size() << " | " << what << " |\n";
}

void ValidStreams(const std::string& stem, const Bytes& file, const std::string& what) {
  auto server = vdpm::Server::Open(file).value();
  vdpm::View v;
  v.direction = vdpm::Vec3{0, 0, 1};
  auto s1 = server->Transmit(v, vdpm::ViewingMode::kStatic, vdpm::DecisionSource::kVertexNormals,
                             vdpm::ReceiverState::Empty(server->hierarchy()));
  v.direction = vdpm::Vec3{1, 0, -1};
  auto s2 = server->Transmit(v, vdpm::ViewingMode::kDynamic, vdpm::DecisionSource::kVertexNormals, s1->after);
  if (!s1.ok() || !s2.ok()) Die("stream");
  Write("valid/" + stem + "_static.vdps", s1->stream);
  Write("valid/" + stem + "_dynamic.vdps", s2->stream);
  auto hash = [](const std::vector<const Bytes*>& streams) {
    vdpm::StreamDecoder dec;
    for (const Bytes* b : streams) {
      dec.Feed(b->data(), b->size());
      dec.Finish();
    }
    if (!dec.problems().empty()) Die("stream problems");
    return vdpm::CanonicalHash(dec.Mesh());
  };
  g_valid_expected << stem << "_static.vdps - " << hash({&s1->stream}) << "\n";
  g_valid_expected << stem << "_static.vdps+" << stem << "_dynamic.vdps - " << hash({&s1->stream, &s2->stream}) << "\n";
  g_valid_readme << "| `" << stem << "_static.vdps` | " << s1->stream.size() << " | " << what
                 << ": static stream for view (0,0,1) |\n";
  // The same packets in reverse order (the header last) with one packet
  // twice: receivers must accept packets in any order and ignore repeats.
  {
    vdpm::PacketReader reader;
    reader.Push(s1->stream.data(), s1->stream.size());
    std::vector<vdpm::Packet> packets;
    vdpm::Packet p;
    std::string problem;
    while (reader.Next(&p, &problem) == vdpm::PacketReader::Result::kPacket) packets.push_back(p);
    Bytes shuffled;
    for (size_t i = packets.size(); i-- > 0;) vdpm::WritePacket(packets[i], &shuffled);
    vdpm::WritePacket(packets[packets.size() / 2], &shuffled);
    Write("valid/" + stem + "_reordered.vdps", shuffled);
    g_valid_expected << stem << "_reordered.vdps - " << hash({&s1->stream}) << "\n";
    g_valid_readme << "| `" << stem << "_reordered.vdps` | " << shuffled.size()
                   << " | the static stream's packets in reverse order (stream header last), one packet repeated: "
                      "same mesh as the static stream |\n";
  }
  g_valid_readme << "| `" << stem << "_dynamic.vdps` | " << s2->stream.size() << " | " << what
                 << ": after the static one, what the change of view to (1,0,-1) adds (decode both, in order) |\n";
}

void Invalid(const std::string& name, const Bytes& bytes, const std::string& error, const std::string& what) {
  Write("invalid/" + name, bytes);
  g_invalid_expected << name << " " << error << "\n";
  g_invalid_readme << "| `" << name << "` | " << what << " | `" << error << "` |\n";
}

// The chunks of a valid file, to rebuild variants of it.
struct Parts {
  vdpm::ContainerIndex index;
  vdpm::Hierarchy hierarchy;
  std::vector<Bytes> payloads;
};

Parts Split(const Bytes& file) {
  Parts p;
  p.index = vdpm::ParseContainerIndex(file.data(), file.size(), file.size()).value();
  for (const auto& e : p.index.chunks) p.payloads.emplace_back(file.begin() + e.offset, file.begin() + e.offset + e.length);
  p.hierarchy = vdpm::ReadHierarchy(p.payloads[0].data(), p.payloads[0].size(), p.index.version).value();
  if (!vdpm::NameChunks(vdpm::ImpliedChunks(p.hierarchy), &p.index).ok()) Die("directory and hierarchy disagree");
  // Version 2: the visibility chunk comes right after the hierarchy (section 21).
  if (p.hierarchy.visibility_chunk &&
      !vdpm::ReadVisibilityChunk(p.payloads[1].data(), p.payloads[1].size(), &p.hierarchy).ok())
    Die("visibility chunk");
  return p;
}

// The index of chunk (kind, node, layer) in p, or dies.
size_t ChunkAt(const Parts& p, vdpm::ChunkKind kind, uint32_t node, uint32_t layer) {
  for (size_t i = 0; i < p.index.chunks.size(); ++i)
    if (p.index.chunks[i].kind == kind && p.index.chunks[i].node == node && p.index.chunks[i].layer == layer) return i;
  Die(std::string("no ") + vdpm::ChunkKindName(kind) + " chunk of node " + std::to_string(node));
  return 0;
}

// Rebuilds a container (fresh checksums) from parts, optionally changed.
Bytes Rebuild(const Parts& p) {
  vdpm::ContainerWriter w(p.index.version);
  for (size_t i = 0; i < p.index.chunks.size(); ++i)
    w.AddChunk(p.index.chunks[i].kind, p.index.chunks[i].node, p.index.chunks[i].layer, p.payloads[i]);
  auto file = w.Finish();
  if (!file.ok()) Die(file.status().message());
  return file.value();
}

// Writes header + directory by hand so that entries can break the rules
// (a claimed count, bytes after the last entry); checksums are computed, so
// only the rule breaks.
Bytes RawContainer(const std::vector<vdpm::ChunkEntry>& entries, const std::vector<Bytes>& payloads,
                   uint64_t claimed_count = UINT64_MAX, const Bytes& after_entries = {}) {
  vdpm::ByteWriter dir;
  dir.Varint(claimed_count == UINT64_MAX ? entries.size() : claimed_count);
  for (size_t i = 0; i < entries.size(); ++i) {
    dir.Varint(entries[i].length);
    dir.U32(i < payloads.size() ? vdpm::Crc32c(payloads[i].data(), payloads[i].size()) : 0);
  }
  dir.Bytes(after_entries);
  vdpm::ByteWriter out;
  out.Bytes(vdpm::kMagic, 4);
  out.U16(g_version);
  out.U16(0);
  out.U32(static_cast<uint32_t>(dir.size()));
  out.U32(vdpm::Crc32c(dir.bytes().data(), dir.size()));
  out.Bytes(dir.bytes());
  for (const Bytes& b : payloads) out.Bytes(b);
  return out.Take();
}

// Sorts a Parts' chunks into directory order (kind, layer, node).
Parts Sorted(const Parts& p) {
  std::vector<size_t> order(p.index.chunks.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return vdpm::ChunkOrderBefore(p.index.version, p.index.chunks[a], p.index.chunks[b]); });
  Parts sorted = p;
  for (size_t i = 0; i < order.size(); ++i) {
    sorted.index.chunks[i] = p.index.chunks[order[i]];
    sorted.payloads[i] = p.payloads[order[i]];
  }
  return sorted;
}

size_t EntryIndex(const Parts& p, vdpm::ChunkKind kind, uint32_t layer_or_any) {
  for (size_t i = 0; i < p.index.chunks.size(); ++i)
    if (p.index.chunks[i].kind == kind && (layer_or_any == UINT32_MAX || p.index.chunks[i].layer == layer_or_any)) return i;
  Die("no such chunk");
  return 0;
}

// A base chunk's Draco mesh and the fields after it (spec section 10).
struct BaseChunkParts {
  Bytes draco, rest;
};
BaseChunkParts SplitBaseChunk(const Bytes& chunk) {
  vdpm::ByteReader r(chunk.data(), chunk.size());
  const uint64_t draco_size = r.Varint();
  const size_t draco_at = r.position();
  return {Bytes(chunk.begin() + draco_at, chunk.begin() + draco_at + draco_size),
          Bytes(chunk.begin() + draco_at + draco_size, chunk.end())};
}
Bytes JoinBaseChunk(const Bytes& draco, const Bytes& rest) {
  vdpm::ByteWriter w;
  w.Varint(draco.size());
  w.Bytes(draco);
  w.Bytes(rest);
  return w.Take();
}
// `file` (one base chunk, as a one-leaf file has) with that chunk replaced by
// what `change` makes of its Draco mesh and the fields after it.
Bytes WithOnlyBase(const Bytes& file, const std::function<Bytes(const Bytes& draco, const Bytes& rest)>& change) {
  Parts p = Split(file);
  const size_t at = EntryIndex(p, vdpm::ChunkKind::kBase, UINT32_MAX);
  const BaseChunkParts parts = SplitBaseChunk(p.payloads[at]);
  p.payloads[at] = change(parts.draco, parts.rest);
  return Rebuild(p);
}

// One vertex split of a hand-written layer: vs, the raw vl_rank, the wedge
// (not its coded offset) and the residual per axis (before the residual
// frame of section 11, step 7).
struct HandSplit {
  uint32_t vs = 0, vl_rank = 0;
  int64_t wedge = 1;
  std::array<int32_t, 3> residual{0, 0, 0};
  bool long_uint = false;  // the wedge offset's uint prefix as 31 ones, then stop
};

// The predictor table of section 11, step 7, as the spec writes it.
constexpr vdpm::SplitPredictor kSpecPredictors[] = {{4, 1, 5}, {5, 5, 0}, {5, 2, 3}, {3, 1, 6}};

// A layer chunk written field by field from spec section 11 against `mesh`
// (the leaf before the layer): the predictor row, then rounds[r] in
// ascending vs, the last round's flags ending with its last split (where a
// decoder that reaches the hierarchy's count stops; an empty last round
// codes all its flags as 0). Writing stops after the first split the mesh
// cannot take: a decoder must reject the chunk there, so nothing after it
// matters.
// The models of section 11, as a leaf's previous layer leaves them.
struct SpecModels {
  vdpm::BitModel flag[7];
  vdpm::TreeModel vl[5];
  vdpm::SIntModel wedge[4], tangent, normal;
};

Bytes LayerBytes(vdpm::LeafMesh mesh, const std::vector<std::vector<HandSplit>>& rounds, uint8_t predictor = 0,
                 SpecModels* carried = nullptr) {
  vdpm::RangeEncoder rc;
  rc.Direct(predictor, 2);
  SpecModels fresh;
  SpecModels& models = carried ? *carried : fresh;  // layer 1 starts fresh; later layers carry on
  auto& flag = models.flag;
  auto& vl = models.vl;
  auto& wedge = models.wedge;
  auto& tangent = models.tangent;
  auto& normal = models.normal;
  auto context = [&](uint32_t v) {  // "Flag context"
    if (mesh.OnBaseBorder(v)) return 0;
    const size_t f = mesh.FaceCount(v);
    return f <= 4 ? 1 : f >= 9 ? 6 : int(f) - 3;
  };
  bool stopped = false;
  for (size_t r = 0; r < rounds.size(); ++r) {
    const std::vector<HandSplit>& splits = rounds[r];
    const bool last_round = r + 1 == rounds.size();
    const uint32_t n = mesh.vertex_count();
    std::vector<bool> blocked(n, false);
    size_t next = 0;
    for (uint32_t v = 0; v < n && !stopped && !(last_round && !splits.empty() && next == splits.size()); ++v) {
      const bool splits_here = next < splits.size() && splits[next].vs == v;
      if (blocked[v]) {
        if (splits_here) Die("hand-written split of a blocked vertex");
        continue;
      }
      rc.Bit(flag[context(v)], splits_here);
      if (!splits_here) continue;
      const HandSplit& s = splits[next++];
      const uint32_t faces = mesh.FaceCount(v);
      mesh.ForEachFace(v, [&](uint32_t f) {
        for (uint32_t x : mesh.faces()[f])
          if (x < n) blocked[x] = true;
      });
      const uint32_t d = mesh.PrepareSplit(v);
      int b = 0;
      while ((uint32_t(1) << b) < d) ++b;
      if (s.vl_rank >= (1u << b)) Die("hand-written vl_rank does not fit its code");
      const int wedge_class = faces <= 5 ? 0 : faces >= 8 ? 3 : int(faces) - 5;  // "Wedge class"
      if (s.long_uint) {  // section 5.3: a decoder must reject k = 31
        rc.Bit(wedge[wedge_class].zero, 1);
        rc.Bit(wedge[wedge_class].sign, 0);
        for (auto& prefix : wedge[wedge_class].magnitude.prefix) rc.Bit(prefix, 1);
        stopped = true;
        break;
      }
      rc.SInt(wedge[wedge_class], static_cast<int32_t>(s.wedge - int64_t(faces / 2)));
      if (b <= 4)
        rc.Tree(vl[b], b, s.vl_rank);
      else
        rc.Direct(s.vl_rank, b);
      uint32_t vr;
      stopped = s.wedge < 1 || s.wedge > int64_t(faces);
      if (stopped) break;
      const uint32_t vl_id = mesh.PreparedNeighborByRank(s.vl_rank, static_cast<uint32_t>(s.wedge));
      stopped = vl_id == UINT32_MAX || !mesh.ApplyPreparedSplit(vl_id, static_cast<uint32_t>(s.wedge), {0, 0, 0}, &vr);
      if (stopped) break;
      const vdpm::GridPos pred = mesh.PredictLastSplit(kSpecPredictors[predictor]);
      const vdpm::ResidualFrame frame = vdpm::ResidualFrame::FromRing(mesh.positions(), mesh.LastRing());
      std::array<int64_t, 3> coded = frame.ToCoded({s.residual[0], s.residual[1], s.residual[2]});
      // Tangential signs oriented by where vs lies from the prediction.
      if (mesh.positions()[v][frame.a] < pred[frame.a]) coded[0] = -coded[0];
      if (mesh.positions()[v][frame.b] < pred[frame.b]) coded[1] = -coded[1];
      vdpm::GridPos q;
      for (int k = 0; k < 3; ++k) {
        rc.SInt(k < 2 ? tangent : normal, static_cast<int32_t>(coded[k]));
        q[k] = pred[k] + s.residual[k];
      }
      mesh.SetPosition(mesh.vertex_count() - 1, q);
    }
    if (stopped) break;
  }
  return rc.Finish();
}

Bytes LayerBytes(const vdpm::LeafMesh& mesh, const std::vector<HandSplit>& splits, uint8_t predictor = 0) {
  return LayerBytes(mesh, std::vector<std::vector<HandSplit>>{splits}, predictor);
}

// The hand-written form (predictor 0) of a split the mesh can take.
HandSplit ToHandSplit(const vdpm::LeafMesh& mesh, const vdpm::VertexSplit& v) {
  vdpm::LeafMesh m = mesh;
  HandSplit h;
  h.vs = v.vs;
  h.wedge = v.wedge;
  m.PrepareSplit(v.vs);
  h.vl_rank = m.PreparedRankOf(v.vl, v.wedge);
  uint32_t vr;
  if (h.vl_rank == UINT32_MAX || !m.ApplyPreparedSplit(v.vl, v.wedge, {0, 0, 0}, &vr)) Die("split does not fit");
  const vdpm::GridPos pred = m.PredictLastSplit(kSpecPredictors[0]);
  for (int k = 0; k < 3; ++k) h.residual[k] = v.position[k] - pred[k];
  return h;
}

// Leaf 0 of `file` rewritten with 255 layers: its first 254 splits one per
// layer, the next 255 as 255 one-split rounds of layer 255; later splits are
// dropped (the leaf's full resolution is what they reach).
Bytes LongestLeaf(const Bytes& file) {
  constexpr uint32_t kLayers = 255, kRounds = 255;
  Parts p = Split(file);
  const vdpm::Tree& tree = p.hierarchy.tree;
  const uint32_t leaf_node = tree.LeafNode(0);
  const int qbits = p.hierarchy.grid.bits;
  vdpm::LeafMesh full;
  std::vector<size_t> layer_entries;
  vdpm::LayerModels decoding;  // leaf 0's layers decode in order, carrying the models
  for (size_t i = 0; i < p.index.chunks.size(); ++i) {
    const auto& e = p.index.chunks[i];
    if (e.node != leaf_node) continue;
    if (e.kind == vdpm::ChunkKind::kBase) {
      auto base = vdpm::DecodeBaseChunk(p.payloads[i].data(), p.payloads[i].size(), 1, qbits,
                                        p.hierarchy.nodes[e.node].base_face_count, g_version, nullptr).value();
      vdpm::LeafBase lb = std::move(vdpm::SplitBaseByLeaf(base, 1)[0]);
      std::vector<vdpm::GridPos> q;
      for (const auto& k : lb.vertices) q.push_back(k.q);
      if (!full.Init(q, lb.faces)) Die("leaf base with a directed edge twice");
    } else if (e.kind == vdpm::ChunkKind::kLayer) {
      layer_entries.push_back(i);
    }
  }
  auto& L = p.hierarchy.leaf_layers[0];
  for (size_t i : layer_entries) {
    const uint32_t layer = p.index.chunks[i].layer;
    if (!vdpm::DecodeLayer(p.payloads[i].data(), p.payloads[i].size(), qbits, L[layer].vertex_count, &full, &decoding,
                           nullptr).ok())
      Die("cannot decode the source leaf");
  }
  std::vector<vdpm::VertexSplit> splits;
  while (full.applied_splits() > 0) {
    splits.push_back(full.LastSplit());
    full.UndoLastSplit();
  }
  std::reverse(splits.begin(), splits.end());
  const uint32_t used = (kLayers - 1) + kRounds;
  if (splits.size() < used) Die("source leaf has too few splits for 255 layers");
  vdpm::LeafMesh mesh = full;  // the base again
  std::vector<Bytes> layers;
  size_t next = 0;
  auto take = [&]() {
    const vdpm::VertexSplit& v = splits[next++];
    HandSplit h = ToHandSplit(mesh, v);
    uint32_t vr;
    if (!mesh.ApplySplit(v.vs, v.vl, v.wedge, v.position, &vr)) Die("split does not fit");
    return h;
  };
  SpecModels models;
  for (uint32_t l = 1; l < kLayers; ++l) {
    const vdpm::LeafMesh before = mesh;
    layers.push_back(LayerBytes(before, {{take()}}, 0, &models));
  }
  const vdpm::LeafMesh before = mesh;
  std::vector<std::vector<HandSplit>> rounds;
  for (uint32_t r = 0; r < kRounds; ++r) rounds.push_back({take()});
  layers.push_back(LayerBytes(before, rounds, 0, &models));

  // The hierarchy: one vertex and two faces per split, errors falling to 0.
  const vdpm::LayerInfo old_full = L.back();
  const uint32_t error0 = L[0].error_q;
  L.resize(kLayers + 1);
  for (uint32_t l = 1; l <= kLayers; ++l) {
    const uint32_t added = l < kLayers ? l : used;
    L[l] = {L[0].vertex_count + added, L[0].face_count + 2 * added, uint32_t(uint64_t(error0) * (kLayers - l) / kLayers)};
  }
  p.hierarchy.vertex_count -= old_full.vertex_count - L.back().vertex_count;
  p.hierarchy.face_count -= old_full.face_count - L.back().face_count;
  p.payloads[0] = vdpm::WriteHierarchy(p.hierarchy);
  // The new layer chunks replace the old, the directory in its order
  // (section 4: kind, then layer, then node).
  for (size_t k = layer_entries.size(); k-- > 0;) {
    p.index.chunks.erase(p.index.chunks.begin() + layer_entries[k]);
    p.payloads.erase(p.payloads.begin() + layer_entries[k]);
  }
  for (uint32_t l = 1; l <= kLayers; ++l) {
    vdpm::ChunkEntry e;
    e.kind = vdpm::ChunkKind::kLayer;
    e.node = leaf_node;
    e.layer = l;
    p.index.chunks.push_back(e);
    p.payloads.push_back(layers[l - 1]);
  }
  return Rebuild(Sorted(p));
}

// `file` with every base chunk's Draco positions as quantized floats (the
// form earlier encoders wrote; spec section 10: decoders read either).
Bytes WithFloatBases(const Bytes& file) {
  Parts p = Split(file);
  const vdpm::Tree& tree = p.hierarchy.tree;
  const int qbits = p.hierarchy.grid.bits;
  for (size_t i = 0; i < p.index.chunks.size(); ++i) {
    const auto& e = p.index.chunks[i];
    if (e.kind != vdpm::ChunkKind::kBase) continue;
    const uint32_t leaves = tree.LeavesUnder(e.node);
    auto base = vdpm::DecodeBaseChunk(p.payloads[i].data(), p.payloads[i].size(), leaves, qbits,
                                      p.hierarchy.nodes[e.node].base_face_count, g_version, nullptr);
    if (!base.ok()) Die(base.status().message());
    auto bytes = vdpm::EncodeBaseChunk(base.value(), leaves, qbits, g_version, vdpm::DracoPositions::kQuantizedFloat);
    if (!bytes.ok()) Die(bytes.status().message());
    p.payloads[i] = bytes.value();
  }
  return Rebuild(p);
}

// ---- Additions of 2026-12-18 ------------------------------------------------

constexpr const char* kAdditions = "added-2026-12-18";
constexpr const char* kAdditionsE11 = "added-2026-12-18-e11";
constexpr const char* kAdditionsE12 = "added-2026-12-18-e12";
constexpr const char* kAdditionsE13 = "added-2026-12-18-e13";
constexpr const char* kAdditionsRanges = "added-2026-12-18-ranges";
std::ostringstream g_no_fallback;

std::vector<vdpm::Packet> PacketsOf(const Bytes& stream) {
  vdpm::PacketReader reader;
  reader.Push(stream.data(), stream.size());
  std::vector<vdpm::Packet> packets;
  vdpm::Packet p;
  std::string problem;
  while (reader.Next(&p, &problem) == vdpm::PacketReader::Result::kPacket) packets.push_back(p);
  return packets;
}

Bytes Join(const std::vector<vdpm::Packet>& packets) {
  Bytes out;
  for (const vdpm::Packet& p : packets) vdpm::WritePacket(p, &out);
  return out;
}

// The stream header packet of `file` (spec section 16: its bytes up to the
// end of the hierarchy chunk).
vdpm::Packet HeaderPacket(const Bytes& file) {
  auto index = vdpm::ParseContainerIndex(file.data(), file.size(), file.size());  // not the hierarchy: it may be bad
  if (!index.ok()) Die(index.status().message());
  vdpm::Packet h;
  h.type = 1;
  const auto& e = index->chunks[0];
  h.payload.assign(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(e.offset + e.length));
  return h;
}

// A stream of `file` carrying its header, the base chunks of `base_nodes`
// only, and every layer of every leaf (in the directory's order): a receiver can
// take the bases only from those (merged) chunks.
Bytes StreamWithBases(const Bytes& file, const std::vector<uint32_t>& base_nodes) {
  Parts p = Split(file);
  std::vector<vdpm::Packet> packets{HeaderPacket(file)};
  for (uint32_t node : base_nodes) {
    bool found = false;
    for (size_t i = 0; i < p.index.chunks.size(); ++i)
      if (p.index.chunks[i].kind == vdpm::ChunkKind::kBase && p.index.chunks[i].node == node) {
        packets.push_back({2, node, 0, p.payloads[i]});
        found = true;
      }
    if (!found) Die("no base chunk of node " + std::to_string(node));
  }
  for (size_t i = 0; i < p.index.chunks.size(); ++i)
    if (p.index.chunks[i].kind == vdpm::ChunkKind::kLayer)
      packets.push_back({3, p.index.chunks[i].node, p.index.chunks[i].layer, p.payloads[i]});
  return Join(packets);
}

// The canonical hash the production stream decoder gives `streams`, fed in
// order; `clean`: no packet may be rejected.
std::string StreamHash(const std::vector<const Bytes*>& streams, bool clean) {
  vdpm::StreamDecoder dec;
  for (const Bytes* b : streams) {
    dec.Feed(b->data(), b->size());
    dec.Finish();
  }
  if (!dec.status().ok()) Die("stream: " + dec.status().message());
  if (clean && !dec.problems().empty()) Die("stream problems: " + dec.problems()[0]);
  return vdpm::CanonicalHash(dec.Mesh());
}

std::string AllHash(const Bytes& file) {
  auto d = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(file.data(), file.size()));
  if (!d.ok()) Die(d.status().message());
  std::vector<int> all(d.value()->leaf_count());
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(d.value()->layer_count(i));
  return HashOf(file, all);
}

// A valid stream whose hash must equal `want` (the hash of what it carries,
// known independently of the stream decoder).
void ValidStream(const std::string& name, const Bytes& stream, const std::string& want, const std::string& what) {
  Write("valid/" + name, stream);
  g_valid_expected << name << " - " << want << "\n";
  g_valid_readme << "| `" << name << "` | " << stream.size() << " | " << what << " |\n";
}


// A container whose chunk `at` holds `bytes` while the directory keeps the
// old length and checksum (so the chunk is damaged, section 4). Same length.
Bytes WithDamagedChunk(const Bytes& file, size_t at) {
  Parts p = Split(file);
  Bytes out = file;
  const auto& e = p.index.chunks[at];
  out[e.offset + e.length / 2] ^= 0x10;
  return out;
}

// Grid origin x and step for `file` such that, for one base vertex, origin +
// q * step with both binary64 roundings (spec section 13, step 1) is exactly
// halfway between two binary32 values, and a fused multiply-add would land
// on the other side of that tie. The step is the binary64 value nearest 1/3.
Bytes WithRoundingTie(const Bytes& file) {
  Parts p = Split(file);
  const double step = 1.0 / 3.0;
  std::vector<int32_t> xs;
  for (size_t i = 0; i < p.index.chunks.size(); ++i) {
    const auto& e = p.index.chunks[i];
    if (e.kind != vdpm::ChunkKind::kBase) continue;
    auto base = vdpm::DecodeBaseChunk(p.payloads[i].data(), p.payloads[i].size(), p.hierarchy.tree.LeavesUnder(e.node),
                                      p.hierarchy.grid.bits, p.hierarchy.nodes[e.node].base_face_count, g_version, nullptr);
    if (!base.ok()) Die(base.status().message());
    for (const auto& k : base->vertices) xs.push_back(k.q[0]);
  }
  std::sort(xs.begin(), xs.end());
  for (int32_t q : xs) {
    const double product = double(q) * step;
    const double error = std::fma(double(q), step, -product);  // exact: q * step - product
    if (error == 0) continue;
    int e = 0;
    std::frexp(product, &e);
    for (int k = e; k > e - 60; --k) {
      // A tie between two binary32 neighbours whose even one lies on the
      // side away from `error`: the unfused sum lands on the tie and rounds
      // to even, the fused one lands beside it and rounds the other way.
      const double tie = std::ldexp(1.0 + (error < 0 ? 3 : 1) * std::ldexp(1.0, -24), k - 1);
      const double origin = tie - product;
      {  // Knuth's TwoSum: tie - product is exact iff its rounding error is 0
        const double bb = origin - tie, err = (tie - (origin - bb)) + (-product - bb);
        if (err != 0 || origin + product != tie) continue;
      }
      const float unfused = static_cast<float>(origin + double(q) * step);
      const float fused = static_cast<float>(std::fma(double(q), step, origin));
      if (unfused == fused || static_cast<double>(unfused) == tie) continue;
      p.hierarchy.grid.origin[0] = origin;
      p.hierarchy.grid.step = step;
      p.payloads[0] = vdpm::WriteHierarchy(p.hierarchy);
      return Rebuild(p);
    }
  }
  Die("no base vertex gives a binary32 tie");
  return {};
}

std::string g_src;

// A frozen v1 vector, read from the source tree: the additions are cut from
// the frozen files (which every decoder decodes), not from today's encoder.
// For version 2 (whose release set was written whole) the same cuts are
// made from the files of its main set, written before the additions.
Bytes Frozen(const std::string& path) {
  // Version 1's additions are cut from its frozen files; version 2's release
  // set cut them from its own files just written, and its later additions
  // (errata E13 on) from its frozen files (the same bytes).
  const std::string frozen_dir = g_src + "/conformance/vectors/v" + std::to_string(g_version) + "/";
  const bool from_tree = g_version == 1 || (!g_set.empty() && std::filesystem::exists(frozen_dir + "FROZEN"));
  std::ifstream in(from_tree ? frozen_dir + path : g_out + "/" + path, std::ios::binary);
  if (!in) Die("cannot read the frozen vector " + path);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void Additions() {
  std::filesystem::create_directories(g_out + "/" + g_set + "valid");
  std::filesystem::create_directories(g_out + "/" + g_set + "invalid");
  const Bytes cow_k2_l3 = Frozen("valid/cow_k2_l3.vdpm"), good = Frozen("invalid/_source.vdpm");
  const std::string cow_all = AllHash(cow_k2_l3);

  // -- merged bases, decoded with no leaf chunk to fall back to
  {
    const Bytes k1 = Frozen("valid/sphere_k1_l3.vdpm");
    for (uint32_t node : {0u, 1u}) {
      const std::string name = "sphere_k1_l3_node" + std::to_string(node) + "_base.vdps";
      const Bytes s = StreamWithBases(k1, {node});
      if (StreamHash({&s}, true) != AllHash(k1)) Die(name + ": hash differs from the file's");
      ValidStream(name, s, AllHash(k1),
                  "sphere_k1_l3.vdpm (K=1) with the base of inner node " + std::to_string(node) +
                      " only, and every layer: a K=1 inner base has no face_leaf stream (errata E1)");
    }
    const Bytes root_only = StreamWithBases(cow_k2_l3, {0});
    if (StreamHash({&root_only}, true) != cow_all) Die("cow root stream: hash differs");
    ValidStream("cow_k2_l3_root_base.vdps", root_only, cow_all,
                "cow_k2_l3.vdpm with the root's merged base only, and every layer: K=2 merged base, no leaf base to fall back to");
    const Bytes level1 = StreamWithBases(cow_k2_l3, {1, 2});
    if (StreamHash({&level1}, true) != cow_all) Die("cow level-1 stream: hash differs");
    ValidStream("cow_k2_l3_level1_bases.vdps", level1, cow_all,
                "cow_k2_l3.vdpm with the merged bases of nodes 1 and 2 only, and every layer");
    struct Shape {
      std::string name;
      Bytes file;
      std::vector<uint32_t> nodes;
      std::string what;
    };
    const std::vector<Shape> shapes = {
        {"ball_k3_l3_root_base.vdps", Frozen("valid/ball_k3_l3.vdpm"), {0},
         "ball_k3_l3.vdpm (K=3) with the root's merged base only (27 leaves in one base), and every layer"},
        {"sphere_k64_l1_root_base.vdps", Frozen("valid/sphere_k64_l1.vdpm"), {0},
         "sphere_k64_l1.vdpm with the root's merged base only (face_leaf over 64 leaves), and every layer"},
        {"cow_q4_ties_root_base.vdps", Frozen("valid/cow_q4_ties.vdpm"), {0},
         "cow_q4_ties.vdpm with the root's merged base only: tie ranks and Draco point copies in a merged base"},
        {"tetra_k2_l3_root_base.vdps", Frozen("valid/tetra_k2_l3.vdpm"), {0},
         "tetra_k2_l3.vdpm with the root's merged base only: a merged base over empty leaves"},
    };
    for (const Shape& sh : shapes) {
      const Bytes s = StreamWithBases(sh.file, sh.nodes);
      const std::string want = AllHash(sh.file);
      if (StreamHash({&s}, true) != want) Die(sh.name + ": hash differs from the file's");
      ValidStream(sh.name, s, want, sh.what);
    }
  }

  // -- a damaged merged base, its descendants standing in; a damaged leaf
  // base, an ancestor standing in (errata E5). Cut from valid/cow_k2_l3.vdpm
  // (8 leaves; node 3 holds leaves 0 and 1).
  {
    const Bytes& file = cow_k2_l3;
    Parts p = Split(file);
    auto base_of = [&](uint32_t node) {
      for (size_t i = 0; i < p.index.chunks.size(); ++i)
        if (p.index.chunks[i].kind == vdpm::ChunkKind::kBase && p.index.chunks[i].node == node) return i;
      Die("no base chunk of node " + std::to_string(node));
      return size_t(0);
    };
    const uint32_t leaves = p.hierarchy.tree.leaf_count();
    std::vector<int> all(leaves), base(leaves, 0), pair(leaves, -1), one(leaves, -1);
    for (uint32_t i = 0; i < leaves; ++i) all[i] = static_cast<int>(p.hierarchy.layer_count(i));
    pair[0] = 1, pair[1] = 2, one[0] = 2;
    auto lines = [&](const std::string& name, const Bytes& bytes, const std::string& what) {
      Write("valid/" + name, bytes);
      g_valid_expected << name << " all " << HashOf(file, all) << "\n" << name << " base " << HashOf(file, base) << "\n";
      g_valid_expected << name << " 0:1,1:2 " << HashOf(file, pair) << "\n" << name << " 0:2 " << HashOf(file, one) << "\n";
      g_valid_readme << "| `" << name << "` | " << bytes.size() << " | " << what << " |\n";
    };
    lines("cow_k2_l3_root_base_damaged.vdpm", WithDamagedChunk(file, base_of(0)),
          "valid/cow_k2_l3.vdpm with a bit flipped in the root's merged base (its checksum fails): `all` and `base` "
          "decode from the children's chunks; without fallback they are rejected; `0:1,1:2` (node 3's base) and `0:2` "
          "(leaf 0's) are untouched");
    g_no_fallback << "cow_k2_l3_root_base_damaged.vdpm all reject\ncow_k2_l3_root_base_damaged.vdpm base reject\n";
    Parts q = p;
    q.payloads[base_of(0)].push_back(0);  // a byte after the last field: rejected (section 10), checksum fresh
    lines("cow_k2_l3_root_base_rejected.vdpm", Rebuild(q),
          "the same with the root's merged base followed by one byte (the chunk's checksum holds, its payload is "
          "rejected, section 10)");
    g_no_fallback << "cow_k2_l3_root_base_rejected.vdpm all reject\ncow_k2_l3_root_base_rejected.vdpm base reject\n";
    lines("cow_k2_l3_leaf0_base_damaged.vdpm", WithDamagedChunk(file, base_of(p.hierarchy.tree.LeafNode(0))),
          "valid/cow_k2_l3.vdpm with a bit flipped in leaf 0's own base chunk: `0:2` takes leaf 0's base from an "
          "ancestor's merged base (node 3, 1 or the root); without fallback it is rejected");
    g_no_fallback << "cow_k2_l3_leaf0_base_damaged.vdpm 0:2 reject\n";
  }

  // -- the canonical form's arithmetic (errata E8): two binary64 roundings,
  // then binary32 round to nearest even; and selections (errata E6)
  {
    const Bytes tie = WithRoundingTie(good);
    Valid("grid_rounding_tie.vdpm", tie,
          "grid origin x and step chosen so that one base vertex's x, origin + q * step in binary64 (two roundings), is "
          "exactly halfway between two binary32 values: a decoder that rounds to nearest even passes, one that fuses "
          "the multiply-add or rounds ties otherwise fails");
    g_valid_expected << "grid_rounding_tie.vdpm 1:0 " << HashOf(tie, {-1, 0}) << "\n";
    g_valid_expected << "grid_rounding_tie.vdpm 1:0,0:2 " << HashOf(tie, {2, 0}) << "\n";
    g_valid_expected << "grid_rounding_tie.vdpm 0:1,0:1 reject\n";
    g_valid_expected << "grid_rounding_tie.vdpm 2:0 reject\n";
    g_valid_expected << "grid_rounding_tie.vdpm 0:4 reject\n";
    const uint32_t layers0 = Split(tie).hierarchy.layer_count(0);
    if (layers0 < 2 || layers0 > 3) Die("grid_rounding_tie: leaf 0 has " + std::to_string(layers0) + " layers");
    g_valid_readme << "| (selections) | | on `grid_rounding_tie.vdpm`: `1:0` (leaf 0 absent), `1:0,0:2` (any order), and "
                      "three a decoder must reject: a leaf named twice, leaf 2 of 2, 4 layers of leaf 0's "
                   << layers0 << " |\n";
  }

  // -- streams (errata E3, E8), cut from valid/cow_k2_l3_static.vdps
  {
    const Bytes stat = Frozen("valid/cow_k2_l3_static.vdps");
    const std::string want = StreamHash({&stat}, true);
    const std::vector<vdpm::Packet> packets = PacketsOf(stat);
    auto damaged = [](vdpm::Packet p) {  // same chunk, wrong bytes; the packet's own checksum holds
      p.payload[p.payload.size() / 2] ^= 0x10;
      return p;
    };
    size_t first_base = 0, last_layer = 0;
    for (size_t i = 0; i < packets.size(); ++i) {
      if (packets[i].type == 2 && first_base == 0) first_base = i;
      if (packets[i].type == 3) last_layer = i;
    }
    {
      // Header last (as in cow_k2_l3_reordered.vdps): a damaged copy of a
      // base packet before its good copy, a damaged copy of a layer packet
      // after its good one; all judged when the header arrives.
      std::vector<vdpm::Packet> out;
      for (size_t i = packets.size(); i-- > 0;) {
        if (i == first_base) out.push_back(damaged(packets[i]));
        out.push_back(packets[i]);
        if (i == last_layer) out.push_back(damaged(packets[i]));
      }
      const Bytes s = Join(out);
      ValidStream("cow_k2_l3_early_damaged_copies.vdps", s, want,
                  "the static stream's packets in reverse order (header last), with a damaged copy (checksum of the "
                  "packet holds, of the chunk does not) of a base packet before its good copy and of a layer packet "
                  "after its good copy: packets before the header are held and judged when it arrives; a rejected "
                  "copy blocks no good one (errata E3)");
    }
    {
      std::vector<vdpm::Packet> out{packets[0], damaged(packets[first_base])};
      out.insert(out.end(), packets.begin() + 1, packets.end());
      ValidStream("cow_k2_l3_damaged_then_good.vdps", Join(out), want,
                  "the static stream with a damaged copy of its first base packet right after the header, before the "
                  "good copy (errata E3)");
    }
    {
      // A header packet whose hierarchy breaks section 8 (a byte after its
      // last record; checksums fresh), then the good stream: refused, and
      // the good header after it is accepted.
      Parts bad = Split(cow_k2_l3);
      bad.payloads[0].push_back(0);
      std::vector<vdpm::Packet> out{HeaderPacket(Rebuild(bad))};
      out.insert(out.end(), packets.begin(), packets.end());
      ValidStream("cow_k2_l3_bad_header_then_good.vdps", Join(out), want,
                  "a stream header packet whose hierarchy chunk has a byte after its last record (every checksum "
                  "holds), then the static stream: the bad header is refused, the good one accepted (errata E8)");
    }
    {
      std::vector<vdpm::Packet> out{packets[0]};
      out[0].payload.push_back(0);
      out.insert(out.end(), packets.begin(), packets.end());
      ValidStream("cow_k2_l3_long_header_then_good.vdps", Join(out), want,
                  "a stream header packet whose payload goes one byte past the hierarchy chunk (packet checksum "
                  "fresh), then the static stream: the long header is refused, the good one accepted (section 16)");
    }
    {
      std::vector<vdpm::Packet> out = packets;
      out.insert(out.begin() + 1, vdpm::Packet{3, 7, 99, packets[last_layer].payload});
      out.push_back(vdpm::Packet{2, 1000, 0, packets[first_base].payload});
      ValidStream("cow_k2_l3_unknown_chunk.vdps", Join(out), want,
                  "the static stream with two packets for chunks the directory does not have (layer 99 of node 7, the "
                  "base of node 1000): refused (section 16)");
    }
    {
      Bytes s;
      for (size_t i = 0; i < packets.size(); ++i) {
        Bytes one;
        vdpm::WritePacket(packets[i], &one);
        if (i == packets.size() / 2) {  // a copy with a payload byte changed and the old checksum: unreadable
          Bytes bad = one;
          bad[bad.size() / 2] ^= 0x01;
          s.insert(s.end(), bad.begin(), bad.end());
        }
        s.insert(s.end(), one.begin(), one.end());
      }
      Bytes tail;
      vdpm::WritePacket(packets[first_base], &tail);
      s.insert(s.end(), tail.begin(), tail.begin() + static_cast<std::ptrdiff_t>(tail.size() / 2));  // truncated
      ValidStream("cow_k2_l3_damaged_packets.vdps", s, want,
                  "the static stream with a copy of one packet whose checksum fails, and a packet cut in half at its "
                  "end: both unreadable, skipped (section 16)");
    }
    {
      Bytes s = {'x', 'V', 'P', 0x07, 'V', 0x00, 0xFF};
      s.insert(s.end(), stat.begin(), stat.end());
      ValidStream("cow_k2_l3_leading_bytes.vdps", s, want,
                  "7 bytes before the static stream, one of them a false sync (`VP` then a type of 7): skipped by the "
                  "scan for the next packet (errata E8)");
    }
    {
      // The last layer packet travels only inside the payload of a packet of
      // type 4 whose checksum holds: a receiver that rescans from the byte
      // after the unknown packet's sync finds it.
      std::vector<vdpm::Packet> out;
      for (size_t i = 0; i < packets.size(); ++i) {
        if (i != last_layer) {
          out.push_back(packets[i]);
          continue;
        }
        vdpm::Packet unknown;
        unknown.type = 4;
        vdpm::WritePacket(packets[i], &unknown.payload);
        out.push_back(unknown);
      }
      ValidStream("cow_k2_l3_unknown_type.vdps", Join(out), want,
                  "the static stream with its last layer packet carried only inside the payload of a type-4 packet "
                  "whose checksum holds: an unknown type is an unreadable packet, the scan resumes after its sync and "
                  "finds the layer packet (errata E8)");
    }
    {
      std::vector<vdpm::Packet> out = packets;
      out[0].node = 1;
      Write("invalid/header_node_1.vdps", Join(out));
      g_invalid_expected << "header_node_1.vdps no stream header\n";
      g_invalid_readme << "| `header_node_1.vdps` | the static stream with node 1 in its stream header packet (checksum "
                          "fresh): the header is refused and no other comes (errata E3) | `no stream header` |\n";
      out = packets;
      out[0].layer = 1;
      Write("invalid/header_layer_1.vdps", Join(out));
      g_invalid_expected << "header_layer_1.vdps no stream header\n";
      g_invalid_readme << "| `header_layer_1.vdps` | the same with layer 1 in the stream header packet | `no stream header` |\n";
    }
    {
      std::vector<vdpm::Packet> out = packets;
      out.insert(out.begin() + static_cast<std::ptrdiff_t>(packets.size() / 2), HeaderPacket(good));
      Write("invalid/second_header_other_file.vdps", Join(out));
      g_invalid_expected << "second_header_other_file.vdps different file\n";
      g_invalid_readme << "| `second_header_other_file.vdps` | the static stream with another file's stream header "
                          "packet in its middle: the stream set is rejected (errata E8) | `different file` |\n";
    }
  }

  // -- the rest of sections 1 to 13, so that every decoder requirement has a
  // vector (conformance/README.md, Coverage)
  {
    const Bytes l0 = Frozen("valid/sphere_l0.vdpm");
    // Section 1: varints (the hierarchy's first field, k, rewritten).
    auto with_k_bytes = [&](const Bytes& k) {
      Parts p = Split(good);
      Bytes h(k);
      h.insert(h.end(), p.payloads[0].begin() + 1, p.payloads[0].end());
      p.payloads[0] = h;
      return Rebuild(p);
    };
    const uint8_t k = Split(good).payloads[0][0];
    Invalid("varint_not_minimal.vdpm", with_k_bytes({uint8_t(k | 0x80), 0x00}), "non-minimal varint",
            "the hierarchy's k written in 2 bytes, the last 0 (section 1)");
    Invalid("varint_10th_byte_2.vdpm", with_k_bytes({uint8_t(k | 0x80), 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x02}),
            "overflows 64 bits", "the hierarchy's k as a 10-byte varint whose 10th byte is 2 (a value of 2^64 or more; section 1)");
    Invalid("varint_11_bytes.vdpm",
            with_k_bytes({uint8_t(k | 0x80), 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x00}), "overflows 64 bits",
            "the hierarchy's k as an 11-byte varint (section 1)");
    // Section 4: the directory ends with its last entry.
    {
      Parts p = Split(good);
      std::vector<vdpm::ChunkEntry> entries = p.index.chunks;
      for (size_t i = 0; i < entries.size(); ++i) entries[i].length = p.payloads[i].size();
      const Bytes trailing = RawContainer(entries, p.payloads, UINT64_MAX, Bytes{0});
      Invalid("directory_trailing_byte.vdpm", trailing, "trailing bytes after the last directory entry",
              "one byte after the directory's last entry, inside directory_size (section 4)");
    }
    // Section 8.
    {
      Parts p = Split(good);
      p.payloads[0].push_back(0);
      Invalid("hierarchy_trailing_byte.vdpm", Rebuild(p), "trailing bytes",
              "one byte after the hierarchy chunk's last leaf record (section 8)");
    }
    {
      // Leaf 0's layer 1 adds 2^32 - 1 vertices: in range, but its derived
      // vertex count passes 2^32 - 1. Written with a marker value, then the
      // marker's varint replaced.
      Parts p = Split(good);
      auto& L = p.hierarchy.leaf_layers[0];
      const uint32_t marker = 0x0FEDCBA;
      const int64_t delta = int64_t(L[0].vertex_count) + marker - int64_t(L[1].vertex_count);
      for (size_t l = 1; l < L.size(); ++l) {
        L[l].vertex_count = static_cast<uint32_t>(L[l].vertex_count + delta);
        L[l].face_count = static_cast<uint32_t>(L[l].face_count + 2 * delta);
      }
      p.hierarchy.face_count = static_cast<uint32_t>(p.hierarchy.face_count + 2 * delta);
      Bytes h = vdpm::WriteHierarchy(p.hierarchy);
      vdpm::ByteWriter from, to;
      from.Varint(marker);
      to.Varint(0xFFFFFFFFu);
      auto at = std::search(h.begin(), h.end(), from.bytes().begin(), from.bytes().end());
      if (at == h.end()) Die("marker not found");
      const size_t pos = static_cast<size_t>(at - h.begin());
      h.erase(h.begin() + pos, h.begin() + pos + from.size());
      h.insert(h.begin() + pos, to.bytes().begin(), to.bytes().end());
      p.payloads[0] = h;
      Invalid("layer_count_overflow.vdpm", Rebuild(p), "added_vertices out of range",
              "leaf 0's layer 1 adds 2^32 - 1 vertices (in its field's range), so its derived vertex count exceeds "
              "2^32 - 1 (section 8)");
    }
    {
      Parts p = Split(good);
      auto& L = p.hierarchy.leaf_layers[0];
      const uint32_t old_faces = L.back().face_count;
      while (L.size() < 257) L.push_back({L.back().vertex_count + 1, L.back().face_count + 2, 0});
      p.hierarchy.face_count += L.back().face_count - old_faces;
      p.payloads[0] = vdpm::WriteHierarchy(p.hierarchy);
      Invalid("layer_count_256.vdpm", Rebuild(p), "layer_count",
              "leaf 0 with 256 layers, one above the limit (sections 8, 13; the directory is not reached)");
    }
    // Section 10, on the one-chunk valid/sphere_l0.vdpm (no other chunk holds
    // its base).
    auto with_base = [&](std::function<Bytes(const Bytes& draco, const Bytes& rest)> change) {
      return WithOnlyBase(l0, change);
    };
    const auto chunk_of = JoinBaseChunk;
    const size_t l0_points = [&] {
      Parts p = Split(l0);
      const size_t at = EntryIndex(p, vdpm::ChunkKind::kBase, UINT32_MAX);
      return vdpm::DecodeBaseChunk(p.payloads[at].data(), p.payloads[at].size(), 1, p.hierarchy.grid.bits,
                                   p.hierarchy.nodes[0].base_face_count, g_version, nullptr)
          .value()
          .vertices.size();
    }();
    Invalid("draco_mesh_truncated.vdpm", with_base([&](const Bytes& d, const Bytes& rest) {
              return chunk_of(Bytes(d.begin(), d.begin() + 24), rest);
            }),
            "malformed Draco mesh", "the base's Draco mesh cut to its first 24 bytes (its header intact): Draco does not decode it (section 10)");
    // The base with one byte set: of the Draco mesh, or of what follows it.
    auto with_byte = [&](bool in_draco, size_t at, uint8_t value) {
      return with_base([&](const Bytes& d, const Bytes& rest) {
        Bytes x = in_draco ? d : rest;
        x[at] = value;
        return in_draco ? chunk_of(x, rest) : chunk_of(d, x);
      });
    };
    Invalid("draco_header_version_2_1.vdpm", with_byte(true, 6, 1), "not 2.2",
            "the base's Draco header says version 2.1 (section 10)");
    Invalid("draco_header_flags.vdpm", with_byte(true, 9, 1), "flags are not 0",
            "the base's Draco header flags are 1 (section 10)");
    Invalid("tie_mode_2.vdpm", with_byte(false, 0, 2), "tie_mode above 1", "the base's tie_mode is 2 (section 10)");
    if (with_base([&](const Bytes& d, const Bytes& rest) { return chunk_of(d, rest); }) != l0) Die("sphere_l0 rebuilt differs");
    {
      const Parts l0_parts = Split(l0);
      if (l0_parts.payloads[ChunkAt(l0_parts, vdpm::ChunkKind::kBase, 0, 0)].back() != 0) Die("sphere_l0 has tie ranks");
    }
    auto ranks = [&](bool extra) {
      vdpm::ByteWriter s;
      vdpm::WriteSymbolStream(std::vector<uint32_t>(l0_points, 0), s);
      Bytes stream = s.Take();
      if (extra) {
        vdpm::ByteReader r(stream.data(), stream.size());
        const uint64_t length = r.Varint();
        vdpm::ByteWriter w;
        w.Varint(length + 1);
        w.Bytes(stream.data() + r.position(), stream.size() - r.position());
        w.U8(0);
        stream = w.Take();
      }
      return stream;
    };
    Valid("tie_ranks_all_zero.vdpm", with_base([&](const Bytes& d, const Bytes&) {
            Bytes x{1};
            const Bytes s = ranks(false);
            x.insert(x.end(), s.begin(), s.end());
            return chunk_of(d, x);
          }),
          "valid/sphere_l0.vdpm with tie_mode 1 and a tie rank stream of zeros (no encoder writes it; same mesh)");
    {
      // A coded part that decodes a symbol above 65535 (Draco codes any
      // 32-bit value), and a clamped symbol with its escape missing.
      std::vector<uint32_t> big(l0_points, 0);
      big[0] = 70000;
      draco::EncoderBuffer coded;
      if (!draco::EncodeSymbols(big.data(), static_cast<int>(big.size()), 1, nullptr, &coded)) Die("EncodeSymbols");
      vdpm::ByteWriter inner, stream;
      inner.Varint(coded.size());
      inner.Bytes(reinterpret_cast<const uint8_t*>(coded.data()), coded.size());
      stream.Varint(inner.size());
      stream.Bytes(inner.bytes());
      Invalid("tie_ranks_symbol_above_65535.vdpm", with_base([&](const Bytes& d, const Bytes&) {
                Bytes x{1};
                x.insert(x.end(), stream.bytes().begin(), stream.bytes().end());
                return chunk_of(d, x);
              }),
              "symbol above the escape value",
              "tie_mode 1 with a tie rank stream whose coded part decodes 70000 for the first point (section 5.1)");
      std::vector<uint32_t> escaped(l0_points, 0);
      escaped[0] = 65535;  // coded as 65535 plus an escape varint of 0, its last byte
      vdpm::ByteWriter e;
      vdpm::WriteSymbolStream(escaped, e);
      Bytes es = e.Take();
      if (es.back() != 0) Die("escape");
      vdpm::ByteReader er(es.data(), es.size());
      const uint64_t length = er.Varint();
      vdpm::ByteWriter cut;
      cut.Varint(length - 1);
      cut.Bytes(es.data() + er.position(), es.size() - er.position() - 1);
      Invalid("tie_ranks_escape_missing.vdpm", with_base([&](const Bytes& d, const Bytes&) {
                Bytes x{1};
                x.insert(x.end(), cut.bytes().begin(), cut.bytes().end());
                return chunk_of(d, x);
              }),
              "", "tie_mode 1 with a tie rank stream whose first symbol is 65535 and whose escape varint is missing (section 5.1)");
    }
    Invalid("tie_ranks_empty_stream.vdpm", with_base([&](const Bytes& d, const Bytes&) { return chunk_of(d, Bytes{1, 0}); }),
            "empty but symbols are expected", "tie_mode 1 with a tie rank stream of length 0, though the base has points (section 5.1)");
    Invalid("tie_ranks_extra_byte.vdpm", with_base([&](const Bytes& d, const Bytes&) {
              Bytes x{1};
              const Bytes s = ranks(true);
              x.insert(x.end(), s.begin(), s.end());
              return chunk_of(d, x);
            }),
            "symbol stream has trailing bytes", "tie_mode 1 with a tie rank stream of zeros followed, inside its stream_length, by a byte that no escape uses (section 5.1)");
    {
      Parts p = Split(l0);
      const size_t at = EntryIndex(p, vdpm::ChunkKind::kBase, UINT32_MAX);
      auto base = vdpm::DecodeBaseChunk(p.payloads[at].data(), p.payloads[at].size(), 1, 12,
                                        p.hierarchy.nodes[0].base_face_count, g_version, nullptr).value();
      base.vertices.back().q[0] = 4096;  // one step past the 12-bit grid
      auto bytes = vdpm::EncodeBaseChunk(base, 1, 13, g_version);
      if (!bytes.ok()) Die(bytes.status().message());
      p.payloads[at] = bytes.value();
      Invalid("base_position_off_grid.vdpm", Rebuild(p), "not on the grid",
              "a base vertex at x = 4096 on a 12-bit grid (section 10)");
    }
    // A merged base whose face_leaf names a leaf out of range: the leaves'
    // own chunks stand in (invalid/_source.vdpm's root, m = 2).
    {
      Parts p = Split(good);
      const size_t at = EntryIndex(p, vdpm::ChunkKind::kBase, UINT32_MAX);
      if (p.index.chunks[at].node != 0) Die("first base is not the root's");
      const Bytes& chunk = p.payloads[at];
      auto base = vdpm::DecodeBaseChunk(chunk.data(), chunk.size(), 2, 12, p.hierarchy.nodes[0].base_face_count, g_version, nullptr).value();
      vdpm::ByteReader r(chunk.data(), chunk.size());
      r.Bytes(static_cast<size_t>(r.Varint()));
      if (r.U8() != 0) Die("_source root has tie ranks");
      Bytes out(chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(r.position()));
      std::vector<uint32_t> deltas(base.face_leaf.size());
      uint32_t prev = 0;
      for (size_t f = 0; f < deltas.size(); ++f) {
        deltas[f] = (base.face_leaf[f] + 2 - prev) % 2;
        prev = base.face_leaf[f];
      }
      deltas[0] += 2;  // the same leaf modulo 2, but not below m
      vdpm::ByteWriter w;
      vdpm::WriteSymbolStream(deltas, w);
      out.insert(out.end(), w.bytes().begin(), w.bytes().end());
      p.payloads[at] = out;
      const Bytes file = Rebuild(p);
      Write("valid/root_face_leaf_out_of_range.vdpm", file);
      const std::string name = "root_face_leaf_out_of_range.vdpm";
      g_valid_expected << name << " all " << HashOf(good, {int(p.hierarchy.layer_count(0)), int(p.hierarchy.layer_count(1))})
                       << "\n" << name << " base " << HashOf(good, {0, 0}) << "\n";
      g_no_fallback << name << " all reject\n" << name << " base reject\n";
      g_valid_readme << "| `" << name << "` | " << file.size() << " | invalid/_source.vdpm whose root base's first "
                        "face_leaf symbol is 2 where m = 2 (section 10: rejected), its checksum fresh: the leaves' own "
                        "chunks stand in; without fallback, rejected |\n";
    }
  }
  // Sections 5.2 and 11: layer chunks of invalid/_source.vdpm's leaf 0.
  {
    Parts p = Split(good);
    const uint32_t leaf_node = p.hierarchy.tree.LeafNode(0);
    size_t at = p.index.chunks.size();
    for (size_t i = 0; i < p.index.chunks.size(); ++i)
      if (p.index.chunks[i].kind == vdpm::ChunkKind::kLayer && p.index.chunks[i].node == leaf_node && p.index.chunks[i].layer == 1)
        at = i;
    {
      Parts q = p;
      q.payloads[at].insert(q.payloads[at].end(), 5, 0);
      Invalid("layer_bytes_left_over.vdpm", Rebuild(q), "trailing bytes after the layer",
              "leaf 0's first layer chunk with 5 zero bytes appended: the values read are the same (zeros past the "
              "end), but bytes are left over (sections 5.2, 11)");
    }
    {
      // The first split's wedge offset with a uint prefix of 31 ones.
      const size_t base_at = EntryIndex(p, vdpm::ChunkKind::kBase, UINT32_MAX) + 1;  // leaf 0's own base follows the root's
      if (p.index.chunks[base_at].node != leaf_node) Die("no base of leaf 0");
      auto leaf_base = vdpm::DecodeBaseChunk(p.payloads[base_at].data(), p.payloads[base_at].size(), 1, 12,
                                             p.hierarchy.nodes[leaf_node].base_face_count, g_version, nullptr).value();
      vdpm::LeafBase lb = vdpm::SplitBaseByLeaf(leaf_base, 1)[0];
      vdpm::LeafMesh m;
      std::vector<vdpm::GridPos> q;
      for (const auto& key : lb.vertices) q.push_back(key.q);
      if (!m.Init(q, lb.faces)) Die("leaf base");
      HandSplit h;
      h.vs = 0;
      h.long_uint = true;
      Parts r = p;
      r.payloads[at] = LayerBytes(m, {h});
      // A split of an interior vertex whose wedge is its whole fan: the walk
      // comes back to vl (vr = vl, section 12, step 2).
      uint32_t hv = UINT32_MAX;
      for (uint32_t v = 0; v < m.vertex_count() && hv == UINT32_MAX; ++v)
        if (!m.OnBaseBorder(v) && m.FaceCount(v) >= 3) hv = v;
      if (hv == UINT32_MAX) Die("no interior vertex in leaf 0");
      HandSplit whole;
      whole.vs = hv;
      whole.vl_rank = 0;
      whole.wedge = m.FaceCount(hv);
      Parts w = p;
      w.payloads[at] = LayerBytes(m, {whole});
      Invalid("vsplit_wedge_whole_fan.vdpm", Rebuild(w), "wedge does not fit",
              "a split of an interior vertex whose wedge is all F faces of its fan: the walk returns to vl, so vr = vl "
              "(section 12, step 2)");
      Invalid("uint_prefix_31.vdpm", Rebuild(r), "integer code longer than any encoder writes",
              "leaf 0's first layer: vertex 0 splits, and its wedge offset's uint prefix is 31 ones (section 5.3)");
    }
  }

  // -- the Draco header's other fields, a face that repeats a key, and two
  // bounds that need a big base: a vertex in 32769 faces (section 11, step
  // 4) and a symbol stream of more than 32768 symbols per coded byte
  // (section 13, Limits)
  {
    const Bytes l0 = Frozen("valid/sphere_l0.vdpm");
    auto with_draco = [&](std::function<void(Bytes&)> change) {
      return WithOnlyBase(l0, [&](const Bytes& draco, const Bytes& rest) {
        Bytes changed = draco;
        change(changed);
        return JoinBaseChunk(changed, rest);
      });
    };
    Invalid("draco_header_magic.vdpm", with_draco([](Bytes& d) { d[0] = 'X'; }), "does not hold a Draco mesh",
            "the base's Draco magic is `XRACO` (section 10)");
    Invalid("draco_header_method.vdpm", with_draco([](Bytes& d) { d[8] = 0; }), "not an Edgebreaker-coded mesh",
            "the base's Draco method byte is 0, sequential (section 10)");
    Invalid("draco_vertices_huge.vdpm", with_draco([](Bytes& d) {
              vdpm::ByteReader h(d.data() + 12, d.size() - 12);
              h.Varint();
              const size_t vertices_end = 12 + h.position();
              const uint64_t faces = h.Varint();
              vdpm::ByteWriter v;
              v.Varint(3 * faces + 1);
              Bytes out(d.begin(), d.begin() + 12);
              out.insert(out.end(), v.bytes().begin(), v.bytes().end());
              out.insert(out.end(), d.begin() + vertices_end, d.end());
              d = out;
            }),
            "more vertices than its faces have corners",
            "the base's Draco header declares 3 * num_faces + 1 encoded vertices (section 10)");
    {
      // Two vertices of one face moved onto one grid position, both tie rank
      // 0: one key, so the face repeats a vertex; the hierarchy counts one
      // base vertex fewer, so only that rule is broken.
      Parts p = Split(l0);
      const size_t at = EntryIndex(p, vdpm::ChunkKind::kBase, UINT32_MAX);
      auto base = vdpm::DecodeBaseChunk(p.payloads[at].data(), p.payloads[at].size(), 1, 12,
                                        p.hierarchy.nodes[0].base_face_count, g_version, nullptr).value();
      const vdpm::Triangle t = base.faces[0];
      base.vertices[t[1]].q = base.vertices[t[0]].q;
      auto bytes = vdpm::EncodeBaseChunk(base, 1, 12, g_version);
      if (bytes.ok()) {
        p.payloads[at] = bytes.value();
        p.hierarchy.nodes[0].base_vertex_count -= 1;
        for (auto& l : p.hierarchy.leaf_layers[0]) l.vertex_count -= 1;
        p.hierarchy.vertex_count -= 1;
        p.payloads[0] = vdpm::WriteHierarchy(p.hierarchy);
        Invalid("base_face_repeats_vertex.vdpm", Rebuild(p), "repeats a vertex",
                "two vertices of a base face on one grid position with tie rank 0, so one key: the face uses a "
                "vertex twice (section 10; the counts agree)");
      } else {
        Die("base_face_repeats_vertex: " + bytes.status().message());
      }
    }
    {
      // A closed double cone on a 23-bit grid: apex A (the smallest key, so
      // local id 0) and apex B joined by a ring of 32769 vertices; A and B
      // lie in 32769 faces each.
      constexpr uint32_t kRing = 32769;
      vdpm::BaseMesh cone;
      cone.vertices.push_back({{0, 4000000, 4000000}, 0});        // A
      cone.vertices.push_back({{2000000, 4000000, 4000000}, 0});  // B
      // The ring zigzags along y (decoders check topology and the grid, not
      // shape), so that Draco codes its positions in a few bits each.
      for (uint32_t i = 0; i < kRing; ++i)
        cone.vertices.push_back({{1000000, int32_t(4000000 - kRing / 2 + i), int32_t(4000000 + (i % 2) * 16)}, 0});
      for (uint32_t i = 0; i < kRing; ++i) {
        const uint32_t r0 = 2 + i, r1 = 2 + (i + 1) % kRing;
        cone.faces.push_back({0, r1, r0});
        cone.faces.push_back({1, r0, r1});
      }
      cone.face_leaf.assign(cone.faces.size(), 0);
      auto base = vdpm::EncodeBaseChunk(cone, 1, 23, g_version);
      if (!base.ok()) Die("cone: " + base.status().message());
      Parts p = Split(l0);
      vdpm::Hierarchy& h = p.hierarchy;
      h.grid.bits = 23;
      h.grid.origin = {0, 0, 0};
      h.grid.step = 1;
      h.nodes[0].center_q[0] = 1000000, h.nodes[0].center_q[1] = 4000000, h.nodes[0].center_q[2] = 4000000;
      h.nodes[0].radius_q = 3000002;
      h.nodes[0].cone_axis_q[0] = 0, h.nodes[0].cone_axis_q[1] = 0, h.nodes[0].cone_axis_q[2] = 127;
      h.nodes[0].cone_cos_q = -127;
      h.nodes[0].base_vertex_count = kRing + 2;
      h.nodes[0].base_face_count = 2 * kRing;
      auto build = [&](uint32_t layers, const Bytes& base_chunk, const Bytes& layer) {
        Parts q = p;
        q.hierarchy.visibility_chunk = false;  // the chunks are rebuilt from scratch below
        q.hierarchy.leaf_layers[0] = {{kRing + 2, 2 * kRing, 0}};
        if (layers) q.hierarchy.leaf_layers[0].push_back({kRing + 3, 2 * kRing + 2, 0});
        q.hierarchy.vertex_count = q.hierarchy.leaf_layers[0].back().vertex_count;
        q.hierarchy.face_count = q.hierarchy.leaf_layers[0].back().face_count;
        q.index.chunks.resize(2 + layers);
        q.payloads.resize(2 + layers);
        q.payloads[0] = vdpm::WriteHierarchy(q.hierarchy);
        q.index.chunks[1].kind = vdpm::ChunkKind::kBase, q.index.chunks[1].node = 0, q.index.chunks[1].layer = 0;
        q.payloads[1] = base_chunk;
        if (layers) {
          q.index.chunks[2].kind = vdpm::ChunkKind::kLayer, q.index.chunks[2].node = 0, q.index.chunks[2].layer = 1;
          q.payloads[2] = layer;
        }
        return Rebuild(q);
      };
      // The layer: predictor 0, then A's flag (context 6: 32769 faces) set.
      vdpm::RangeEncoder rc;
      rc.Direct(0, 2);
      vdpm::BitModel flag;
      rc.Bit(flag, 1);
      Invalid("split_faces_32769.vdpm", build(1, base.value(), rc.Finish()), "more than 32768 faces",
              "a one-leaf file whose base is a double cone with apexes in 32769 faces; its layer's first flag splits "
              "apex A: rejected (section 11, step 4)");
      Bytes ties = base.value();
      if (ties.back() != 0) Die("cone has tie ranks");
      ties.back() = 1;                         // tie_mode 1
      ties.insert(ties.end(), {2, 1, 0x00});  // stream_length 2, coded_length 1, one coded byte
      Invalid("symbols_per_byte.vdpm", build(0, ties, {}), "too short for 32771 symbols",
              "the double cone's base (32771 points) with tie_mode 1 and a tie rank stream whose coded part is 1 "
              "byte: more than 32768 symbols per coded byte, rejected before decoding (section 13, Limits)");
    }
  }

  // -- Draco data inside a base chunk (errata E8), cut from valid/sphere_l0.vdpm
  {
    const Bytes l0 = Frozen("valid/sphere_l0.vdpm");
    auto with_draco = [&](std::function<Bytes(const Bytes&)> change) {
      return WithOnlyBase(l0, [&](const Bytes& draco, const Bytes& rest) { return JoinBaseChunk(change(draco), rest); });
    };
    Valid("base_draco_padding.vdpm", with_draco([](const Bytes& d) {
            Bytes out = d;
            out.insert(out.end(), {0, 0, 0});
            return out;
          }),
          "valid/sphere_l0.vdpm with 3 zero bytes after the Draco mesh, inside draco_size: Draco leaves them unread, "
          "and that is no reason to reject (errata E8)");
    Invalid("draco_header_varint_long.vdpm", with_draco([](const Bytes& d) {
              // num_faces, after the 11-byte header, the traversal byte and
              // num_encoded_vertices, written one byte longer than minimal.
              vdpm::ByteReader h(d.data() + 12, d.size() - 12);
              h.Varint();
              const size_t faces_at = 12 + h.position();
              h.Varint();
              const size_t faces_end = 12 + h.position();
              Bytes out(d.begin(), d.begin() + faces_end);
              out.back() |= 0x80;
              out.push_back(0);
              out.insert(out.end(), d.begin() + faces_end, d.end());
              (void)faces_at;
              return out;
            }),
            "non-minimal varint",
            "valid/sphere_l0.vdpm with the num_faces varint of its Draco header one byte longer than minimal (Draco "
            "would read it; section 1's rules reject it, errata E8)");
  }

  // -- the allocation guard of section 11 (errata E4, E9)
  {
    Parts p = Split(good);
    auto& L = p.hierarchy.leaf_layers[0];
    const size_t at = [&] {
      for (size_t i = 0; i < p.index.chunks.size(); ++i)
        if (p.index.chunks[i].kind == vdpm::ChunkKind::kLayer && p.index.chunks[i].layer == 1 &&
            p.index.chunks[i].node == p.hierarchy.tree.LeafNode(0))
          return i;
      Die("no layer 1 of leaf 0");
      return size_t(0);
    }();
    const uint64_t n = p.index.chunks[at].length;
    // Layer 1 adds 2^31 - 2^20 vertices: far above 160 * (n + 4), and every
    // other field of the hierarchy consistent (later layers add theirs).
    const uint32_t added = (1u << 31) - (1u << 20);
    const int64_t delta = int64_t(L[0].vertex_count) + added - int64_t(L[1].vertex_count);
    for (size_t l = 1; l < L.size(); ++l) {
      L[l].vertex_count = static_cast<uint32_t>(L[l].vertex_count + delta);
      L[l].face_count = static_cast<uint32_t>(L[l].face_count + 2 * delta);
    }
    p.hierarchy.vertex_count = static_cast<uint32_t>(p.hierarchy.vertex_count + delta);
    p.hierarchy.face_count = static_cast<uint32_t>(p.hierarchy.face_count + 2 * delta);
    p.payloads[0] = vdpm::WriteHierarchy(p.hierarchy);
    if (!vdpm::ReadHierarchy(p.payloads[0].data(), p.payloads[0].size(), p.hierarchy.format_version).ok()) Die("layer_split_claim_huge: hierarchy");
    Invalid("layer_split_claim_huge.vdpm", Rebuild(p), "too short for its split count",
            "leaf 0's layer 1 adds " + std::to_string(added) + " vertices in a chunk of " + std::to_string(n) +
                " bytes, above 160 * (" + std::to_string(n) + " + 4), the hierarchy otherwise consistent: rejected "
                "before decoding the chunk or allocating for its vertices (section 11; errata E4)");
  }

  // -- empty leaves (errata E8)
  {
    const Bytes tetra = Frozen("valid/tetra_k2_l3.vdpm");
    Parts p = Split(tetra);
    uint32_t empty = UINT32_MAX;
    for (uint32_t leaf = 0; leaf < p.hierarchy.tree.leaf_count() && empty == UINT32_MAX; ++leaf)
      if (p.hierarchy.leaf_layers[leaf][0].face_count == 0) empty = leaf;
    if (empty == UINT32_MAX) Die("no empty leaf");
    const uint32_t node = p.hierarchy.tree.LeafNode(empty);
    {
      Parts q = p;
      q.hierarchy.leaf_layers[empty].push_back({1, 2, 0});
      q.hierarchy.face_count += 2;
      q.payloads[0] = vdpm::WriteHierarchy(q.hierarchy);
      vdpm::ChunkEntry e;
      e.kind = vdpm::ChunkKind::kLayer;
      e.node = node;
      e.layer = 1;
      q.index.chunks.push_back(e);
      q.payloads.push_back(Bytes{});
      Invalid("empty_leaf_with_layer.vdpm", Rebuild(Sorted(q)), "is empty but has layers",
              "leaf " + std::to_string(empty) + " has no base faces but one layer (adding 1 vertex; its chunk is "
              "present): rejected with the hierarchy (errata E8)");
    }
    {
      Parts q = p;
      q.hierarchy.nodes[node].base_vertex_count = 1;
      q.hierarchy.leaf_layers[empty][0].vertex_count = 1;
      q.payloads[0] = vdpm::WriteHierarchy(q.hierarchy);
      Invalid("empty_leaf_with_vertices.vdpm", Rebuild(q), "is empty but has layers or base vertices",
              "leaf " + std::to_string(empty) + " has no base faces but base_vertex_count 1 (errata E8)");
    }
    {
      Parts q = p;
      uint32_t inner = UINT32_MAX;
      for (uint32_t n = 0; n < q.hierarchy.tree.first_leaf_node() && inner == UINT32_MAX; ++n)
        if (q.hierarchy.nodes[n].base_face_count == 0) inner = n;
      if (inner == UINT32_MAX) Die("no empty inner node");
      q.hierarchy.nodes[inner].base_vertex_count = 1;
      q.payloads[0] = vdpm::WriteHierarchy(q.hierarchy);
      Invalid("empty_node_with_vertices.vdpm", Rebuild(q), "base vertices but no base faces",
              "inner node " + std::to_string(inner) + " has no base faces (its leaves are empty) but base_vertex_count "
              "1 (errata E8)");
    }
  }
}

}  // namespace

// Writes a set's expected.txt files and READMEs (each an intro, then the
// table of what the set's writers collected; no valid README when its intro
// is empty), and empties the collections for the next set.
void WriteSetFiles(const std::string& dir, const std::string& valid_intro, const std::string& invalid_intro) {
  std::ofstream(dir + "valid/expected.txt") << g_valid_expected.str();
  std::ofstream(dir + "invalid/expected.txt") << g_invalid_expected.str();
  if (!valid_intro.empty())
    std::ofstream(dir + "valid/README.md") << valid_intro << "\n\n| file | bytes | what it exercises |\n| --- | --- | --- |\n"
                                           << g_valid_readme.str();
  std::ofstream(dir + "invalid/README.md") << invalid_intro << "\n\n| file | what is wrong | error |\n| --- | --- | --- |\n"
                                           << g_invalid_readme.str();
  for (auto* o : {&g_valid_readme, &g_invalid_readme, &g_valid_expected, &g_invalid_expected}) o->str("");
}

// Errata E11 (issue 14): a grid past the binary32 range, cut from the
// frozen invalid/_source.vdpm with only the hierarchy's origin and step
// changed (every checksum recomputed).
// An invalid vector: `p`'s file with its hierarchy changed by `edit` (every
// checksum recomputed).
void InvalidHierarchy(const Parts& p, const std::string& name, const std::function<void(vdpm::Hierarchy&)>& edit,
                      const std::string& error, const std::string& what) {
  Parts q = p;
  edit(q.hierarchy);
  q.payloads[0] = vdpm::WriteHierarchy(q.hierarchy);
  Invalid(name, Rebuild(q), error, what);
}

// Version 2's attributes (spec/vdpm-format-v2.md section 22): a sphere with
// smooth normals, colours and texture coordinates (functions of the
// position), each kind alone and together, and files breaking section 22's
// MUSTs.
vdpm::Mesh AttributedSphere(bool normals, int color_components, bool texcoords) {
  vdpm::Mesh m = vdpm::shapes::UvSphere(24, 16);
  if (normals) m.normals.components = 3;
  if (color_components) m.colors.components = color_components;
  if (texcoords) m.texcoords.components = 2;
  for (const vdpm::Vec3& p : m.positions) {
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int k = 0; normals && k < 3; ++k) m.normals.values.push_back(float(p[k] / len));
    for (int k = 0; k < color_components; ++k) m.colors.values.push_back(float(0.5 + 0.5 * (k < 3 ? p[k] / len : 0.5)));
    if (texcoords) {
      m.texcoords.values.push_back(float(std::atan2(p[1], p[0])));
      m.texcoords.values.push_back(float(p[2] / len));
    }
  }
  return m;
}

void AttributeVectors() {
  const Bytes all = Encode(AttributedSphere(true, 4, true), 2, 2, 12, 4);
  Valid("attributes_all.vdpm", all,
        "a sphere with normals (10 bits), RGBA colours (8) and texture coordinates (12), K=2 L=2 (section 22)");
  Valid("attributes_normals.vdpm", Encode(AttributedSphere(true, 0, false), 2, 1, 10, 3),
        "normals alone (octahedral, 10 bits), K=2 L=1, 10-bit grid");
  Valid("attributes_rgb.vdpm", Encode(AttributedSphere(false, 3, false), 3, 1, 12, 3), "RGB colours alone, K=3 L=1");
  Valid("attributes_uv_one_leaf.vdpm", Encode(AttributedSphere(false, 0, true), 1, 0, 12, 5),
        "texture coordinates alone, one leaf, five layers");
  ValidStreams("attributes_all", all, "streams of attributes_all.vdpm");
  const Parts p = Split(all);
  // Colours claimed at 4 bits: the base's 8-bit values are out of range.
  InvalidHierarchy(p, "attribute_value_past_its_bits.vdpm", [](vdpm::Hierarchy& h) { h.attributes[1].bits = 4; },
                   "value outside",
                   "attributes_all.vdpm with the colour record's bits 8 -> 4: base colour values above 15 (section 22)");
  // The hierarchy declares two attributes; the chunks carry three.
  InvalidHierarchy(p, "attribute_count_short_of_draco.vdpm", [](vdpm::Hierarchy& h) { h.attributes.pop_back(); },
                   "attributes; the hierarchy says",
                   "attributes_all.vdpm with its last attribute record removed: the base chunks' Draco meshes carry "
                   "one attribute more than the hierarchy declares (section 22)");
  InvalidHierarchy(p, "attribute_kinds_out_of_order.vdpm",
                   [](vdpm::Hierarchy& h) { std::swap(h.attributes[0], h.attributes[1]); }, "increasing order",
                   "attributes_all.vdpm with the normal and colour records swapped: kinds must strictly increase "
                   "(section 22)");
  InvalidHierarchy(p, "attribute_normal_of_3.vdpm", [](vdpm::Hierarchy& h) { h.attributes[0].components = 3; },
                   "normals with 3 components",
                   "attributes_all.vdpm with the normal record's components 2 -> 3 (section 22: 2, octahedral)");
  {
    // The first layer chunk's last (texture coordinate) stream cut by two
    // bytes: it ends before the layer's last split has its value.
    Parts q = p;
    for (size_t i = 0; i < q.index.chunks.size(); ++i)
      if (q.index.chunks[i].kind == vdpm::ChunkKind::kLayer) {
        q.payloads[i].resize(q.payloads[i].size() - 2);
        break;
      }
    Invalid("attribute_stream_truncated.vdpm", Rebuild(q), "",
            "attributes_all.vdpm with the first layer chunk's last two bytes (its texture coordinate stream's) "
            "removed, checksum fixed: that layer still decodes (section 5.2 reads zeros past the end), to other "
            "values; the leaf's next layer, whose models start where the changed one left them, then fails, so "
            "`all` is rejected (section 22)");
  }
  {
    // Bytes after an attribute stream's range-coded data: the stream itself
    // is caught.
    Parts q = p;
    for (size_t i = 0; i < q.index.chunks.size(); ++i)
      if (q.index.chunks[i].kind == vdpm::ChunkKind::kLayer) {
        q.payloads[i].insert(q.payloads[i].end(), 6, 0);
        break;
      }
    Invalid("attribute_stream_trailing_bytes.vdpm", Rebuild(q), "trailing bytes after the texture coordinates stream",
            "attributes_all.vdpm with six zero bytes after the first layer chunk's last (texture coordinate) stream: "
            "its range-coded data must end with the layer's last split (section 22)");
  }
  {
    // geometry_size past the chunk's end.
    Parts q = p;
    for (size_t i = 0; i < q.index.chunks.size(); ++i)
      if (q.index.chunks[i].kind == vdpm::ChunkKind::kLayer) {
        vdpm::ByteReader in(q.payloads[i].data(), q.payloads[i].size());
        in.Varint();
        vdpm::ByteWriter w;
        w.Varint(q.payloads[i].size());
        Bytes changed = w.Take();
        changed.insert(changed.end(), q.payloads[i].begin() + static_cast<std::ptrdiff_t>(in.position()), q.payloads[i].end());
        q.payloads[i] = changed;
        break;
      }
    Invalid("attribute_geometry_size_past_end.vdpm", Rebuild(q), "geometry stream size",
            "attributes_all.vdpm with the first layer chunk's geometry_size set to the chunk's length: past the bytes "
            "that follow it (section 22)");
  }
  struct RecordEdit {
    const char* name;
    const char* error;
    const char* what;
    std::function<void(std::vector<vdpm::AttributeInfo>&)> edit;
  };
  const RecordEdit edits[] = {
      {"attribute_kind_0.vdpm", "attribute kind 0", "the normal record's kind 0 (1 to 3)",
       [](auto& a) { a[0].kind = static_cast<vdpm::AttributeKind>(0); }},
      {"attribute_kind_twice.vdpm", "increasing order", "two colour records (one of each kind at most)",
       [](auto& a) { a[0] = a[1]; }},
      {"attribute_texcoord_range_0.vdpm", "range not above 0", "the texture coordinate record's range 0",
       [](auto& a) { a[2].range = 0; }},
      {"attribute_colour_of_5.vdpm", "colours with 5 components", "a colour record of 5 components (3 or 4)",
       [](auto& a) { a[1].components = 5; }},
      {"attribute_normal_bits_17.vdpm", "quantized at 17 bits", "the normal record's bits 17 (2 to 16)",
       [](auto& a) { a[0].bits = 17; }},
  };
  for (const RecordEdit& e : edits)
    InvalidHierarchy(p, e.name, [&](vdpm::Hierarchy& h) { e.edit(h.attributes); }, e.error,
                     std::string("attributes_all.vdpm with ") + e.what + " (section 22)");
}

// Per-corner attributes (section 22, domain 1): a sphere with a texture
// seam and flat normals in its northern half, and files breaking the
// per-corner MUSTs.
void WedgeVectors() {
  const Bytes seams = Encode(vdpm::shapes::SeamedSphere(24, 16), 2, 2, 12, 4);
  Valid("wedges_seam_and_flat_normals.vdpm", seams,
        "per-corner normals (flat in the northern half: a hard edge at every edge) and texture coordinates "
        "(a seam where the longitude wraps), K=2 L=2; the mixed selection meets across the seam (section 22, "
        "domain 1)");
  Valid("wedges_one_leaf.vdpm", Encode(vdpm::shapes::SeamedSphere(16, 10), 1, 0, 10, 6),
        "the same with one leaf, six layers, 10-bit grid: every split's seam bits, groups and side bits in one chain");
  ValidStreams("wedges_seam_and_flat_normals", seams, "streams of wedges_seam_and_flat_normals.vdpm");
  {
    // RGBA colours per corner: each face of the northern half one colour of
    // its own (from its index), the southern half smooth.
    vdpm::Mesh m = vdpm::shapes::SeamedSphere(20, 12);
    m.normals = {};
    m.colors.components = 4;
    for (size_t f = 0; f < m.triangles.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const vdpm::Vec3& p = m.positions[m.triangles[f][k]];
        double z = 0;
        for (int j = 0; j < 3; ++j) z += m.positions[m.triangles[f][j]][2] / 3;
        m.colors.corners.push_back(static_cast<uint32_t>(m.colors.values.size() / 4));
        const bool flat = z > 0;
        m.colors.values.push_back(float(flat ? (f % 7) / 6.0 : 0.5 + 0.5 * p[0]));
        m.colors.values.push_back(float(flat ? (f % 5) / 4.0 : 0.5 + 0.5 * p[1]));
        m.colors.values.push_back(float(flat ? (f % 3) / 2.0 : 0.5 + 0.5 * p[2]));
        m.colors.values.push_back(0.75f);
      }
    Valid("wedges_colours.vdpm", Encode(m, 2, 1, 11, 4),
          "per-corner RGBA colours (a colour of its own per face in the northern half) and texture coordinates with "
          "a seam, K=2 L=1, 11-bit grid");
  }
  const Parts p = Split(seams);
  InvalidHierarchy(p, "wedge_domain_2.vdpm", [](vdpm::Hierarchy& h) { h.attributes[0].domain = 2; },
                   "attribute domain 2",
                   "wedges_seam_and_flat_normals.vdpm with the normal record's domain 2 (0 or 1, section 22)");
  // Per vertex, but the base's Draco points of a seam vertex differ.
  InvalidHierarchy(p, "wedge_seam_in_per_vertex_base.vdpm", [](vdpm::Hierarchy& h) { h.attributes[1].domain = 0; },
                   "Draco copies of one base vertex carry different",
                   "wedges_seam_and_flat_normals.vdpm with the texture coordinate record's domain 1 -> 0: the base's "
                   "Draco points of a seam vertex carry different values, which a per-vertex attribute forbids "
                   "(section 22)");
  // Section 22's two per-corner MUSTs, each alone: streams an encoder
  // writes with the rule broken at one split of each layer.
  struct Fault {
    const char* name;
    vdpm::CornerStreamFault fault;
    const char* error;
    const char* what;
  };
  const Fault faults[] = {
      {"wedge_one_seam.vdpm", vdpm::CornerStreamFault::kOneSeam, "fewer than two seams",
       "a split whose normals stream says `any` then sets one seam bit only (section 22, step 3: fewer than two "
       "seams round a closed fan)"},
      {"wedge_undo_mismatch.vdpm", vdpm::CornerStreamFault::kUndoMismatch, "not those undoing it restores",
       "a split whose new vertex's seam inside the wedge is moved by one face, so that undoing it would give vs "
       "other values than it had (section 22, step 6)"},
  };
  for (const Fault& f : faults) {
    vdpm::EncodeOptions o;
    o.format_version = g_version;
    o.k = 2;
    o.levels = 2;
    o.max_layers = 4;
    o.corner_fault = f.fault;
    vdpm::EncodeReport report;
    auto bytes = vdpm::EncodeMesh(vdpm::shapes::SeamedSphere(24, 16), o, &report);
    if (!bytes.ok()) Die(bytes.status().message());
    Invalid(f.name, bytes.value(), f.error, std::string("wedges_seam_and_flat_normals.vdpm's mesh with ") + f.what);
  }
  // Per-vertex streams read as per-corner ones.
  InvalidHierarchy(Split(Encode(AttributedSphere(true, 0, false), 2, 1, 10, 3)),
                   "wedge_domain_1_on_per_vertex_streams.vdpm", [](vdpm::Hierarchy& h) { h.attributes[0].domain = 1; }, "",
                   "attributes_normals.vdpm with the normal record's domain 0 -> 1: its layer streams, read as "
                   "per-corner ones (seam bits first), fail a rule of section 22 in every leaf with layers");
}

// Materials (section 23, revision 8): three bands of faces, one material
// with an image chunk; one material and no material attribute; files
// breaking the table's and the material attribute's rules.
void MaterialVectors() {
  const Bytes bands = Encode(vdpm::shapes::BandedSphere(24, 16), 2, 2, 12, 4);
  Valid("materials_bands.vdpm", bands,
        "three materials in bands (each face's material a per-corner attribute of kind 4: the bands' borders are "
        "seams), one with a base colour image in an image chunk (kind 5), K=2 L=2 (section 23)");
  ValidStreams("materials_bands", bands, "streams of materials_bands.vdpm (the hierarchy carries the table)");
  {
    vdpm::Mesh one = vdpm::shapes::BandedSphere(16, 10);
    for (uint32_t& m : one.face_material) m = 2;  // only "south": the others are left out
    Valid("materials_one.vdpm", Encode(one, 2, 1, 10, 3),
          "a material table of one material and no material attribute: every face has material 0 (section 23)");
  }
  const Parts p = Split(bands);
  // The material attribute is the last record.
  auto material = [](vdpm::Hierarchy& h) -> vdpm::AttributeInfo& { return h.attributes.back(); };
  InvalidHierarchy(p, "material_without_table.vdpm", [](vdpm::Hierarchy& h) { h.materials.materials.clear(); },
                   "no material table",
                   "materials_bands.vdpm with the hierarchy's flags bit 1 clear and no table: a material attribute "
                   "needs one (section 22)");
  InvalidHierarchy(p, "material_bits_short.vdpm", [&](vdpm::Hierarchy& h) { material(h).bits = 1; },
                   "material attribute of 1 bits for 3 materials",
                   "materials_bands.vdpm with the material record's bits 2 -> 1: 2^bits below material_count 3 "
                   "(section 22)");
  InvalidHierarchy(p, "material_per_vertex.vdpm", [&](vdpm::Hierarchy& h) { material(h).domain = 0; },
                   "materials not per corner",
                   "materials_bands.vdpm with the material record's domain 1 -> 0 (a material is per corner, "
                   "section 22)");
  InvalidHierarchy(p, "material_colour_past_one.vdpm",
                   [](vdpm::Hierarchy& h) { h.materials.materials[0].base_color[1] = 1.5f; }, "outside 0 .. 1",
                   "materials_bands.vdpm with material 0's base colour green 1.5 (each 0 .. 1, section 23)");
  InvalidHierarchy(p, "material_image_past_count.vdpm",
                   [](vdpm::Hierarchy& h) { h.materials.materials[2].base_color_texture = 1; }, "past the 1 images",
                   "materials_bands.vdpm with material 2's base_color_image 2 in a table of one image (section 23)");
  // The table's counts and a record's present byte, patched in the hierarchy's
  // bytes (the writer writes only valid tables): the table is found in the
  // hierarchy payload as WriteMaterialTable writes it.
  const auto patched_table = [&](const std::string& name, const std::function<void(Bytes&)>& patch,
                                 const std::string& error, const std::string& what) {
    vdpm::ByteWriter w;
    vdpm::WriteMaterialTable(p.hierarchy.materials, w);
    const Bytes table = w.Take();
    Parts q = p;
    Bytes& payload = q.payloads[0];
    const auto at = std::search(payload.begin(), payload.end(), table.begin(), table.end());
    if (at == payload.end() || std::search(at + 1, payload.end(), table.begin(), table.end()) != payload.end())
      Die("the material table is not once in the hierarchy");
    Bytes changed = table;
    patch(changed);
    const size_t offset = static_cast<size_t>(at - payload.begin());
    payload.erase(payload.begin() + offset, payload.begin() + offset + table.size());
    payload.insert(payload.begin() + offset, changed.begin(), changed.end());
    Invalid(name, Rebuild(q), error, what);
  };
  // The table starts with material_count (3) and image_count (1), one byte each.
  patched_table("material_count_0.vdpm", [](Bytes& t) { t[0] = 0; }, "no materials",
                "materials_bands.vdpm with the table's material_count 0 (1 .. 65536, section 23)");
  patched_table("material_count_65537.vdpm", [](Bytes& t) { t.erase(t.begin()); t.insert(t.begin(), {0x81, 0x80, 0x04}); },
                "material_count", "materials_bands.vdpm with the table's material_count 65537 (1 .. 65536, section 23)");
  patched_table("material_images_past_materials.vdpm", [](Bytes& t) { t[1] = 4; }, "more images",
                "materials_bands.vdpm with the table's image_count 4, above its material_count 3 (section 23)");
  patched_table("material_records_past_chunk.vdpm", [](Bytes& t) { t.erase(t.begin()); t.insert(t.begin(), {0xe0, 0xd4, 0x03}); },
                "truncated material records",
                "materials_bands.vdpm with the table's material_count 60000: 3 bytes a record at least, more than the "
                "hierarchy chunk holds after image_count; rejected before allocating for them (section 23)");
  {
    // Material 0's present byte follows the counts, its name_length and its name.
    const size_t present = 2 + 1 + p.hierarchy.materials.materials[0].name.size();
    if (p.hierarchy.materials.materials[0].name.size() > 127) Die("material name too long for this cut");
    patched_table("material_alpha_mode_3.vdpm", [present](Bytes& t) { t[present] |= 3 << 6; }, "alpha mode 3",
                  "materials_bands.vdpm with material 0's alpha mode 3 (0 OPAQUE, 1 MASK, 2 BLEND; section 23)");
  }
  {
    vdpm::EncodeOptions o;
    o.format_version = g_version;
    o.k = 2;
    o.levels = 2;
    o.max_layers = 4;
    o.corner_fault = vdpm::CornerStreamFault::kMaterialCorner;
    vdpm::EncodeReport report;
    auto bytes = vdpm::EncodeMesh(vdpm::shapes::BandedSphere(24, 16), o, &report);
    if (!bytes.ok()) Die(bytes.status().message());
    Invalid("material_corners_differ.vdpm", bytes.value(), "corners of different materials",
            "materials_bands.vdpm's mesh with a split per layer whose side bit gives vl's corner in a new face the "
            "material across the edge, not its face's (every corner of a face carries the face's material, "
            "section 22; a decoder without that check rejects the file at a later split, by step 6)");
  }
  // The base chunks' material rules: leaf 0's own base re-encoded with one
  // rule broken. The leaf then takes its base from an ancestor's merged
  // base (section 13), so these are valid files whose `0:0` is the
  // original's; without fallback it is rejected.
  {
    const uint32_t leaf_node = p.hierarchy.tree.LeafNode(0);
    size_t at = SIZE_MAX;
    for (size_t i = 0; i < p.index.chunks.size(); ++i)
      if (p.index.chunks[i].kind == vdpm::ChunkKind::kBase && p.index.chunks[i].node == leaf_node) at = i;
    if (at == SIZE_MAX) Die("materials_bands has no base chunk for leaf 0");
    const uint32_t faces = p.hierarchy.nodes[leaf_node].base_face_count;
    auto base = vdpm::DecodeBaseChunk(p.payloads[at].data(), p.payloads[at].size(), 1, p.hierarchy.grid.bits, faces,
                                      g_version, nullptr, p.hierarchy.attributes);
    if (!base.ok()) Die("materials_bands leaf 0 base: " + base.status().message());
    const size_t m = p.hierarchy.attributes.size() - 1;  // the material record, the last
    std::vector<int> only0(p.hierarchy.tree.leaf_count(), vdpm::Decoder::kAbsent);
    only0[0] = 0;
    const std::string hash = HashOf(bands, only0);
    auto mutant = [&](const std::string& name, const std::function<void(std::vector<int32_t>&)>& edit,
                      const std::string& what) {
      vdpm::BaseMesh b = base.value();
      edit(b.attributes[m]);
      auto payload = vdpm::EncodeBaseChunk(b, 1, p.hierarchy.grid.bits, g_version);
      if (!payload.ok()) Die(name + ": " + payload.status().message());
      Parts q = p;
      q.payloads[at] = std::move(payload.value());
      const Bytes file = Rebuild(q);
      Write("valid/" + name, file);
      g_valid_expected << name << " 0:0 " << hash << "\n";
      g_valid_readme << "| `" << name << "` | " << file.size() << " | " << what << " |\n";
      g_no_fallback << name << " 0:0 reject\n";
    };
    mutant("materials_leaf0_base_mixed_face.vdpm",
           [](std::vector<int32_t>& v) { v[1] = v[0] == 0 ? 1 : 0; },
           "materials_bands.vdpm with leaf 0's own base re-encoded so that its face 0 has corners of two materials "
           "(a base chunk a decoder MUST reject, section 22): `0:0` takes leaf 0's base from an ancestor's merged "
           "base; without fallback it is rejected");
    mutant("materials_leaf0_base_material_3.vdpm",
           [](std::vector<int32_t>& v) { v[0] = v[1] = v[2] = 3; },
           "the same with face 0's three corners material 3: within 2 bits, but past material_count - 1 = 2 "
           "(section 22's max for a material)");
  }
}

void AdditionsE11() {
  std::filesystem::create_directories(g_out + "/" + g_set + "valid");
  std::filesystem::create_directories(g_out + "/" + g_set + "invalid");
  Parts p = Split(Frozen("invalid/_source.vdpm"));
  p.hierarchy.grid.origin = {1e308, 0, 0};
  p.hierarchy.grid.step = 1e305;
  p.payloads[0] = vdpm::WriteHierarchy(p.hierarchy);
  Invalid("grid_past_float.vdpm", Rebuild(p), "past the float range",
          "origin 1e308 and step 1e305: grid points past the largest binary32, which would decode to infinite "
          "coordinates (section 8, errata E11)");
}

// Errata E12: the rule that a damaged hierarchy chunk rejects the file had
// no vector (truncated_hierarchy.vdpm ends the file instead).
void AdditionsE12() {
  std::filesystem::create_directories(g_out + "/" + g_set + "valid");
  std::filesystem::create_directories(g_out + "/" + g_set + "invalid");
  Bytes bytes = Frozen("invalid/_source.vdpm");
  const Parts p = Split(bytes);
  const auto& hc = p.index.chunks[0];
  bytes[hc.offset + hc.length / 2] ^= 0x10;
  Invalid("hierarchy_checksum.vdpm", bytes, "checksum mismatch",
          "a bit flipped inside the hierarchy chunk, the directory intact: no chunk can be named without the "
          "hierarchy, so the file is rejected (section 4, errata E12)");
}

// Errata E13 (the decoder written from the released text alone, 2026-12-18):
// a refused stream header after the accepted one is dropped like one before
// it (packets are accepted in any order), and a symbol stream's coded part
// may hold bytes Draco does not read. Cut from the frozen files of the
// version (1 or 2), in a dated set of its own.
void AdditionsE13() {
  std::filesystem::create_directories(g_out + "/" + g_set + "valid");
  std::filesystem::create_directories(g_out + "/" + g_set + "invalid");
  {
    const Bytes stat = Frozen("valid/cow_k2_l3_static.vdps");
    const std::string want = StreamHash({&stat}, true);
    std::vector<vdpm::Packet> packets = PacketsOf(stat);
    if (packets.empty() || packets[0].type != 1) Die("static stream without a header first");
    // The header again, its hierarchy chunk's bytes damaged (the chunk's
    // checksum in the directory fails; the packet's own checksum is fresh).
    vdpm::Packet bad = packets[0];
    auto index = vdpm::ParseContainerIndex(bad.payload.data(), bad.payload.size(), 0).value();
    const auto& hc = index.chunks[0];
    bad.payload[hc.offset + hc.length / 2] ^= 0x10;
    packets.insert(packets.begin() + 1, bad);
    ValidStream("cow_k2_l3_bad_header_after_good.vdps", Join(packets), want,
                "the static stream with, right after its header, a header packet whose hierarchy chunk fails its "
                "checksum (the packet's own checksum holds): refused and ignored as it would be before the good "
                "header, not taken for another file's (section 16, errata E13)");
  }
  {
    // Every tie_mode 1 base of cow_q4_ties.vdpm with a zero byte appended to
    // its tie rank stream's coded part (coded_length and stream_length one
    // larger): Draco decodes the expected count without reading it.
    const Bytes ties = Frozen("valid/cow_q4_ties.vdpm");
    Parts p = Split(ties);
    size_t changed = 0;
    for (size_t i = 0; i < p.payloads.size(); ++i) {
      if (p.index.chunks[i].kind != vdpm::ChunkKind::kBase) continue;
      const BaseChunkParts parts = SplitBaseChunk(p.payloads[i]);
      if (parts.rest.empty() || parts.rest[0] != 1) continue;
      vdpm::ByteReader r(parts.rest.data() + 1, parts.rest.size() - 1);
      const uint64_t stream_length = r.Varint();
      const size_t stream_at = r.position();
      const uint64_t coded_length = r.Varint();
      const size_t coded_at = r.position();
      if (!r.ok() || coded_at - stream_at + coded_length > stream_length) Die("cow_q4_ties: tie rank stream");
      const uint8_t* stream = parts.rest.data() + 1 + stream_at;
      vdpm::ByteWriter inner, rest;
      inner.Varint(coded_length + 1);
      inner.Bytes(parts.rest.data() + 1 + coded_at, static_cast<size_t>(coded_length));
      inner.U8(0);
      const size_t escapes_at = coded_at - stream_at + static_cast<size_t>(coded_length);
      inner.Bytes(stream + escapes_at, static_cast<size_t>(stream_length) - escapes_at);
      rest.U8(1);
      rest.Varint(inner.size());
      rest.Bytes(inner.bytes());
      const size_t after = 1 + stream_at + static_cast<size_t>(stream_length);
      rest.Bytes(parts.rest.data() + after, parts.rest.size() - after);
      p.payloads[i] = JoinBaseChunk(parts.draco, rest.Take());
      ++changed;
    }
    if (changed == 0) Die("cow_q4_ties has no tie_mode 1 base");
    const Bytes spare = Rebuild(p);
    Write("valid/tie_ranks_coded_byte_to_spare.vdpm", spare);
    // The hashes are the original file's: the spare bytes change nothing.
    std::vector<int> all(p.hierarchy.tree.leaf_count()), base(all.size(), 0);
    for (uint32_t leaf = 0; leaf < all.size(); ++leaf) all[leaf] = static_cast<int>(p.hierarchy.layer_count(leaf));
    g_valid_expected << "tie_ranks_coded_byte_to_spare.vdpm all " << HashOf(ties, all) << "\n";
    g_valid_expected << "tie_ranks_coded_byte_to_spare.vdpm base " << HashOf(ties, base) << "\n";
    g_valid_readme << "| `tie_ranks_coded_byte_to_spare.vdpm` | " << spare.size() << " | valid/cow_q4_ties.vdpm with a zero "
                   << "byte appended to the coded part of each of its " << changed << " tie rank streams (coded_length "
                   << "and stream_length one larger): where Draco's symbol decoder stops within the coded part is "
                   << "Draco's business, so it decodes as cow_q4_ties.vdpm (section 5.1, errata E13) |\n";
  }
}

// Ranges the frozen sets named no vector for (found by the decoder written
// from the released text, removing its checks one at a time): one field of
// a frozen valid file's hierarchy past its range, every checksum fresh.
void AdditionsRanges() {
  std::filesystem::create_directories(g_out + "/" + g_set + "valid");
  std::filesystem::create_directories(g_out + "/" + g_set + "invalid");
  // The deepest tree K = 1 allows: 64 levels, 65 nodes in a chain.
  const Bytes deepest = Encode(vdpm::shapes::UvSphere(16, 9), 1, 64, 12, 8);
  Valid("sphere_k1_l64.vdpm", deepest,
        "K = 1 with 64 levels, the most section 8 allows for K = 1: a chain of 65 nodes, one leaf");
  {
    // One level more, consistent in every other respect: 66 node records
    // (every node of a chain holds the leaf's whole base, so the new root's
    // record and merged base are copies of the old root's), the leaf one
    // node deeper, a base chunk per node. Only the levels check rejects it.
    Parts p = Split(deepest);
    p.hierarchy.tree.levels = 65;
    p.hierarchy.nodes.insert(p.hierarchy.nodes.begin(), p.hierarchy.nodes.front());
    vdpm::ContainerWriter w(p.index.version);
    w.AddChunk(vdpm::ChunkKind::kHierarchy, 0, 0, vdpm::WriteHierarchy(p.hierarchy));
    const size_t root_base = EntryIndex(p, vdpm::ChunkKind::kBase, UINT32_MAX);
    bool copied = false;
    for (size_t i = 1; i < p.index.chunks.size(); ++i) {
      const auto& e = p.index.chunks[i];
      if (e.kind == vdpm::ChunkKind::kBase && !copied) {
        w.AddChunk(vdpm::ChunkKind::kBase, 0, 0, p.payloads[root_base]);
        copied = true;
      }
      const uint32_t node = e.kind == vdpm::ChunkKind::kBase || e.kind == vdpm::ChunkKind::kLayer ? e.node + 1 : e.node;
      w.AddChunk(e.kind, node, e.layer, p.payloads[i]);
    }
    auto file = w.Finish();
    if (!file.ok()) Die("sphere_k1_l65: " + file.status().message());
    Invalid("sphere_k1_l65.vdpm", file.value(), "levels",
            "K = 1 with 65 levels (at most 64 when K = 1, section 8), every other part consistent: 66 node records, "
            "a base chunk per node, the leaf's layers one node deeper");
  }
  const Parts sphere = Split(Frozen("valid/sphere_l0.vdpm"));
  InvalidHierarchy(sphere, "sphere_radius_past_2_25.vdpm", [](vdpm::Hierarchy& h) { h.nodes[0].radius_q = (1u << 25) + 1; },
                   "radius", "valid/sphere_l0.vdpm with the root's bounding sphere radius 2^25 + 1 (0 .. 2^25, section 8)");
  InvalidHierarchy(sphere, "cone_cos_minus_128.vdpm", [](vdpm::Hierarchy& h) { h.nodes[0].cone_cos_q = -128; }, "-128",
                   "valid/sphere_l0.vdpm with the root's cone_cos -128 (-127 .. 127, section 8)");
  InvalidHierarchy(sphere, "cone_axis_minus_128.vdpm", [](vdpm::Hierarchy& h) { h.nodes[0].cone_axis_q[0] = -128; }, "-128",
                   "valid/sphere_l0.vdpm with the root's cone_axis x -128 (-127 .. 127, section 8)");
  if (g_version < 2) return;
  const Parts one = Split(Frozen("valid/materials_one.vdpm"));
  InvalidHierarchy(one, "material_metallic_past_one.vdpm",
                   [](vdpm::Hierarchy& h) { h.materials.materials[0].metallic = 1.5f; }, "outside 0 .. 1",
                   "valid/materials_one.vdpm with material 0's metallic factor 1.5 (0 .. 1, section 23)");
  InvalidHierarchy(one, "material_alpha_cutoff_negative.vdpm",
                   [](vdpm::Hierarchy& h) { h.materials.materials[0].alpha_cutoff = -0.5f; }, "alpha_cutoff",
                   "valid/materials_one.vdpm with material 0's alpha_cutoff -0.5 (finite, at least 0, section 23)");
  InvalidHierarchy(one, "material_name_1025_bytes.vdpm",
                   [](vdpm::Hierarchy& h) { h.materials.materials[0].name = std::string(1025, 'm'); }, "name_length",
                   "valid/materials_one.vdpm with material 0's name 1025 bytes long (at most 1024, section 23)");
  const Parts uv = Split(Frozen("valid/attributes_uv_one_leaf.vdpm"));
  auto texcoord = [](vdpm::Hierarchy& h) -> vdpm::AttributeInfo& {
    for (vdpm::AttributeInfo& a : h.attributes)
      if (a.kind == vdpm::AttributeKind::kTexCoord) return a;
    Die("no texture coordinate record");
    return h.attributes[0];
  };
  InvalidHierarchy(uv, "texcoord_origin_nan.vdpm", [&](vdpm::Hierarchy& h) { texcoord(h).origin[0] = std::nanf(""); },
                   "not finite", "valid/attributes_uv_one_leaf.vdpm with the texture coordinate origin's s a NaN (section 22)");
  InvalidHierarchy(uv, "texcoord_origin_plus_range_past_float.vdpm",
                   [&](vdpm::Hierarchy& h) { texcoord(h).origin[0] = 3e38f; texcoord(h).range = 3e38f; }, "float range",
                   "valid/attributes_uv_one_leaf.vdpm with the texture coordinate origin's s and the range 3e38, each "
                   "finite, their binary32 sum not (section 22)");
}

// Errata E13's vectors as a set of their own, in either version.
void AdditionsE13Set() {
  g_set = std::string(kAdditionsE13) + "/";
  AdditionsE13();
  const std::string v = std::to_string(g_version);
  WriteSetFiles(g_out + "/" + g_set,
                "# Valid vectors (version " + v + ", added 2026-12-18 with errata E13)\n\nAdded beside the frozen set "
                "(spec/vdpm-format.md section 19, errata E13). A decoder MUST decode these. `expected.txt` as in "
                "`../../valid/`.",
                "# Invalid vectors (version " + v + ", added 2026-12-18 with errata E13)\n\nNone.");
}

// The ranges' vectors, a set of their own in either version.
void AdditionsRangesSet() {
  g_set = std::string(kAdditionsRanges) + "/";
  AdditionsRanges();
  WriteSetFiles(g_out + "/" + g_set,
                "# Valid vectors (version " + std::to_string(g_version) + ", added 2026-12-18: ranges)\n\nA range's "
                "edge value the frozen set had no vector for. A decoder MUST decode these. `expected.txt` as in "
                "`../../valid/`.",
                "# Invalid vectors (version " + std::to_string(g_version) + ", added 2026-12-18: ranges)\n\nRanges "
                "of sections 8, 22 and 23 the frozen set had no vector for, found by the decoder written from the "
                "released text alone (spec/vdpm-format.md section 19, errata E13). A decoder MUST reject these. "
                "`expected.txt` as in `../../invalid/`.");
}

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) Die("usage: make_vectors SOURCE_DIR OUT_DIR [FORMAT_VERSION]");
  const std::string src = argv[1];
  g_out = argv[2];
  if (argc == 4) g_version = static_cast<uint16_t>(std::atoi(argv[3]));
  if (!vdpm::IsKnownFormatVersion(g_version)) Die("unknown format version");
  const std::string version = std::to_string(g_version);
  auto cow = vdpm::ReadMeshFile(src + "/data/cow.off");
  if (!cow.ok()) Die(cow.status().message());
  const vdpm::Mesh tetra = vdpm::shapes::Tetrahedron();

  // ---- valid files: real meshes and every structure's edge values
  const Bytes cow_k2_l3 = Encode(cow.value(), 2, 3, 12, 8);
  Valid("cow_k2_l3.vdpm", cow_k2_l3, "the bundled cow (CC0, data/README.md), K=2, L=3, 12-bit grid, 8 layers: the defaults");
  Valid("cow_k2_l5_q10.vdpm", Encode(cow.value(), 2, 5, 10, 8), "cow, K=2, L=5 (the thesis's COW setup), 10-bit grid");
  Valid("cow_k3_l2_layers1.vdpm", Encode(cow.value(), 3, 2, 12, 1), "cow, K=3, one enhancement layer per leaf (several rounds in one layer)");
  Valid("ball_k3_l3.vdpm", Encode(vdpm::shapes::UvSphere(38, 21), 3, 3, 12, 8), "the thesis's BALL: 38 x 21 UV sphere, K=3, L=3");
  Valid("sphere_l0.vdpm", Encode(vdpm::shapes::UvSphere(16, 9), 2, 0, 12, 8), "L=0: the root is the only leaf");
  Valid("sphere_k1_l3.vdpm", Encode(vdpm::shapes::UvSphere(16, 9), 1, 3, 12, 8), "K=1: a chain of single children, one leaf (its inner nodes' bases have no face_leaf stream, errata E1)");
  Valid("sphere_k9_l1.vdpm", Encode(vdpm::shapes::UvSphere(20, 12), 9, 1, 12, 8), "large K: 9 children of the root");
  Valid("tetra_k2_l3.vdpm", Encode(tetra, 2, 3, 12, 8), "4 faces in 8 leaves: empty leaves, empty nodes without base chunks, leaves whose base is the whole leaf");
  Valid("grid_open_k2_l2.vdpm", Encode(vdpm::shapes::WavyGrid(16), 2, 2, 12, 8), "open surface: every border vertex locked");
  Valid("two_spheres_k2_l2.vdpm", Encode(vdpm::shapes::Join(vdpm::shapes::UvSphere(12, 8), vdpm::shapes::UvSphere(10, 7), 3), 2, 2, 12, 8), "two components");
  Valid("cow_q23.vdpm", Encode(cow.value(), 2, 2, 23, 8), "cow on the largest grid, qbits = 23");
  Valid("cow_q1.vdpm", Encode(cow.value(), 2, 1, 1, 8), "cow on the smallest grid, qbits = 1: every vertex on a corner of the unit cube (tie ranks throughout)");
  Valid("sphere_k64_l1.vdpm", Encode(vdpm::shapes::UvSphere(40, 24), 64, 1, 12, 8), "the largest K: 64 children of the root");
  Valid("cow_q4_ties.vdpm", Encode(cow.value(), 2, 2, 4, 8), "4-bit grid: many base vertices share a grid position (tie ranks, Draco point copies)");
  Valid("cow_k2_l2_float_bases.vdpm", WithFloatBases(Encode(cow.value(), 2, 2, 12, 8)),
        "cow, K=2, L=2, base positions as Draco floats with explicit quantization (as encoders before 2026-12-16 wrote them)");
  ValidStreams("cow_k2_l3", cow_k2_l3, "cow_k2_l3.vdpm");
  if (g_version >= 2)
    Valid("cow_k2_l3_vertex_map.vdpm", Encode(cow.value(), 2, 3, 12, 8, true),
          "the defaults with a vertex map chunk (version 2, section 20): the last chunk, which a decoder that outputs no "
          "map need not read; the meshes are those of cow_k2_l3.vdpm");
  Valid("layers_255_rounds_255.vdpm", LongestLeaf(Encode(vdpm::shapes::UvSphere(48, 30), 2, 1, 12, 8)),
        "written from the spec's syntax: leaf 0 with the most layers a leaf may have (255), layers 1-254 of one split each, "
        "layer 255 of the most rounds a layer may have (255), one split each");

  // ---- invalid files, from the small sphere file
  const Bytes good = Encode(vdpm::shapes::UvSphere(12, 8), 2, 1, 12, 3);
  Write("invalid/_source.vdpm", good);  // not a vector: the file the others are cut from
  auto with = [&](std::function<void(Bytes&)> change) {
    Bytes b = good;
    change(b);
    return b;
  };
  Parts parts = Split(good);
  const auto& hc = parts.index.chunks[0];
  Invalid("bad_magic.vdpm", with([](Bytes& b) { b[0] = 'X'; }), "bad magic", "first byte of the magic changed");
  {
    // One past this version (version 1's set has version_2.vdpm; a decoder of
    // version 2 rejects that file elsewhere: conformance/message-overrides.txt).
    const std::string next = std::to_string(g_version + 1);
    Invalid("version_" + next + ".vdpm", with([](Bytes& b) { b[4] = static_cast<uint8_t>(g_version + 1); }),
            "unsupported .vdpm version " + next, "version field " + next);
  }

  Invalid("header_flags.vdpm", with([](Bytes& b) { b[6] = 1; }), "header_flags", "reserved header_flags set");
  Invalid("truncated_header.vdpm", Bytes(good.begin(), good.begin() + 10), "too short", "file ends inside the header");
  Invalid("truncated_directory.vdpm", Bytes(good.begin(), good.begin() + 16 + parts.index.directory_size / 2),
          "directory reaches past the end", "file ends inside the directory");
  Invalid("truncated_hierarchy.vdpm", Bytes(good.begin(), good.begin() + hc.offset + hc.length / 2), "",
          "file ends inside the hierarchy chunk");
  Invalid("truncated_last_chunk.vdpm", Bytes(good.begin(), good.end() - 1), "", "last chunk one byte short");
  Invalid("trailing_byte.vdpm", with([](Bytes& b) { b.push_back(0); }), "after the last chunk", "one byte after the last chunk");
  Invalid("directory_checksum.vdpm", with([](Bytes& b) { b[12] ^= 1; }), "directory checksum mismatch",
          "directory_checksum off by one bit");
  {
    const auto& e = parts.index.chunks[EntryIndex(parts, vdpm::ChunkKind::kLayer, 1)];
    Invalid("layer_checksum.vdpm", with([&](Bytes& b) { b[e.offset + e.length / 2] ^= 0x10; }), "checksum mismatch",
            "a bit flipped inside the first layer chunk (no other chunk can stand in for it)");
  }
  {
    auto entries = parts.index.chunks;
    entries.back().length += 1000;
    Invalid("chunk_past_end.vdpm", RawContainer(entries, parts.payloads), "past the end", "last entry's length reaches 1000 bytes past the file");
  }
  Invalid("chunk_count_huge.vdpm", RawContainer(parts.index.chunks, parts.payloads, 1u << 30), "chunk_count out of range",
          "chunk_count claims 2^30 entries in a small directory");
  {
    auto entries = parts.index.chunks;
    auto payloads = parts.payloads;
    size_t i = EntryIndex(parts, vdpm::ChunkKind::kLayer, UINT32_MAX);
    entries.erase(entries.begin() + i);
    payloads.erase(payloads.begin() + i);
    Invalid("missing_layer_chunk.vdpm", RawContainer(entries, payloads), "the hierarchy declares",
            "a layer chunk the hierarchy declares is absent (the directory lists one chunk fewer)");
  }
  auto with_hierarchy = [&](std::function<void(vdpm::Hierarchy&)> change) {
    Parts p = parts;
    change(p.hierarchy);
    p.payloads[0] = vdpm::WriteHierarchy(p.hierarchy);
    return Rebuild(p);
  };
  auto with_hierarchy_bytes = [&](std::function<void(vdpm::ByteWriter&)> write) {
    Parts p = parts;
    vdpm::ByteWriter w;
    write(w);
    p.payloads[0] = w.Take();
    return Rebuild(p);
  };
  if (g_version >= 2) {
    // attribute_count follows face_count (version 2, section 8).
    Parts p = parts;
    vdpm::ByteWriter head;
    head.Varint(p.hierarchy.tree.k);
    head.Varint(p.hierarchy.tree.levels);
    head.U8(static_cast<uint8_t>(p.hierarchy.grid.bits));
    for (int i = 0; i < 4; ++i) head.F64(0);
    head.Varint(p.hierarchy.vertex_count);
    head.Varint(p.hierarchy.face_count);
    if (p.payloads[0][head.size()] != 0) Die("attribute_count is not where version 2 puts it");
    p.payloads[0][head.size()] = 5;
    Invalid("attribute_count_5.vdpm", Rebuild(p), "attribute_count",
            "the hierarchy's attribute_count is 5 (version 2: at most 4, one of each kind, section 22)");
    p = parts;
    if (p.payloads[0][head.size() + 1] != 4) Die("the flags byte is not where version 2 puts it");
    p.payloads[0][head.size() + 1] = 4 | 8;
    Invalid("hierarchy_flags_reserved.vdpm", Rebuild(p), "reserved bits",
            "the hierarchy's flags byte is 12: bit 3 is reserved (version 2: bits 3 .. 7 zero, section 8; bit 2, a "
            "visibility chunk, bit 1, a material table, and bit 0, the vertex map, are the flags' only bits)");
    {
      // Revision 10's order (section 4): the same chunks with the layers
      // listed by layer, then leaf (version 1's order) put other chunks in
      // the layers' places, which a decoder naming entries by version 2's
      // order must not decode as the layers.
      Parts v1_order = parts;
      std::vector<size_t> order(parts.index.chunks.size());
      for (size_t i = 0; i < order.size(); ++i) order[i] = i;
      auto by_layer = [&](size_t i) {
        const vdpm::ChunkEntry& e = parts.index.chunks[i];
        return std::make_tuple(vdpm::ChunkKindRank(e.kind), e.layer, e.node);
      };
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return by_layer(a) < by_layer(b); });
      for (size_t i = 0; i < order.size(); ++i) {
        v1_order.index.chunks[i] = parts.index.chunks[order[i]];
        v1_order.payloads[i] = parts.payloads[order[i]];
      }
      if (v1_order.payloads == parts.payloads) Die("the source's layers lie alike in both orders");
      for (vdpm::ChunkEntry& e : v1_order.index.chunks) e.length = v1_order.payloads[&e - v1_order.index.chunks.data()].size();
      Invalid("layers_in_version_1_order.vdpm", RawContainer(v1_order.index.chunks, v1_order.payloads), "",
              "its layer chunks listed by layer, then leaf (version 1's order), every chunk's bytes and checksum "
              "intact: named in version 2's order (leaf, then layer; section 4), the first leaf's second layer "
              "is another chunk");
    }
    // The visibility chunk (version 2, section 21), right after the
    // hierarchy: a decoder of meshes never reads it, so a file whose chunk
    // breaks section 21's rules decodes as the file does; a client deciding
    // from it must find it unusable (bench GTest VisibilityChunk.* checks
    // vdpm's reading of these files).
    if (parts.index.chunks[1].kind != vdpm::ChunkKind::kVisibility || parts.payloads[1][0] != 8)
      Die("the visibility chunk is not where version 2 puts it");
    auto unusable = [&](const std::string& name, const Parts& q, const std::string& why) {
      Valid(name, Rebuild(q), "its visibility chunk is unusable to a client deciding from it (" + why +
                                  "); its meshes decode as the file's do");
    };
    p = parts;
    p.payloads[1][0] = 7;
    unusable("visibility_resolution_7.vdpm", p, "visibility_resolution 7: even numbers only");
    {
      // The last record ends with its weights, then its extents (one each per vertex cell).
      const size_t last_cells =
          parts.hierarchy.nodes[parts.hierarchy.tree.LeafNode(parts.hierarchy.tree.leaf_count() - 1)].visibility.vertex_cells.size();
      if (last_cells == 0) Die("the last leaf has no visibility data");
      p = parts;
      p.payloads[1][p.payloads[1].size() - 1 - last_cells] = 0;  // its last weight
      unusable("visibility_weight_0.vdpm", p, "the last leaf's last weight is 0, range 1 .. 255");
      p = parts;
      p.payloads[1].back() = 0x01;  // its last extent: first quarter column 1, last 0
      unusable("visibility_extent_empty.vdpm", p, "the last leaf's last extent is 0x01, first quarter column 1 past the last, 0");
    }
    {
      Parts q = parts;
      vdpm::NodeVisibility& last = q.hierarchy.nodes[q.hierarchy.tree.LeafNode(q.hierarchy.tree.leaf_count() - 1)].visibility;
      if (last.face_cells.empty()) Die("the last leaf has no visibility data");
      last.vertex_cells.clear();
      last.vertex_weights.clear();
      last.vertex_extents.clear();
      q.payloads[1] = vdpm::WriteVisibilityChunk(q.hierarchy);
      unusable("visibility_face_cells_only.vdpm", q, "the last leaf's record has face cells but no vertex cells: both or neither");
      q = parts;
      q.payloads[1].pop_back();
      unusable("visibility_truncated.vdpm", q, "the chunk ends one byte into the last leaf's record, its last extent missing");
      q = parts;
      q.payloads[1].push_back(0);
      unusable("visibility_trailing_byte.vdpm", q, "a byte after the last leaf's record");
      // N = 6: 36 cells in 5 mask bytes, so bits 36 .. 39 are padding.
      q = parts;
      q.hierarchy.visibility_resolution = 6;
      for (uint32_t leaf = 0; leaf < q.hierarchy.tree.leaf_count(); ++leaf) {
        vdpm::NodeVisibility& v = q.hierarchy.nodes[q.hierarchy.tree.LeafNode(leaf)].visibility;
        v = vdpm::NodeVisibility();
        if (q.hierarchy.leaf_layers[leaf][0].face_count > 0) v = {{0}, {255}, {0}, {0xcc}};
      }
      q.payloads[1] = vdpm::WriteVisibilityChunk(q.hierarchy);
      q.payloads[1][1 + 4] |= 0x20;  // the first record's vertex mask bit 37
      unusable("visibility_bit_past_cells.vdpm", q, "visibility_resolution 6, 36 cells in 5 mask bytes, with the first leaf's vertex mask bit 37 set");
    }
    // Errors are bounds (version 2, section 8): non-increasing, 0 at full resolution.
    {
      Parts q = parts;
      auto& L = q.hierarchy.leaf_layers[0];
      L[1].error_q = L[0].error_q + 1;
      q.payloads[0] = vdpm::WriteHierarchy(q.hierarchy);
      Invalid("error_bound_rising.vdpm", Rebuild(q), "exceeds the coarser",
              "leaf 0's layer 1 error bound is one above its base's (version 2: bounds never increase)");
      q = parts;
      q.hierarchy.leaf_layers[0].back().error_q = 1;
      q.payloads[0] = vdpm::WriteHierarchy(q.hierarchy);
      Invalid("error_bound_full_not_0.vdpm", Rebuild(q), "not 0",
              "leaf 0's error bound at full resolution is 1 (version 2: 0)");
    }
  }
  Invalid("k_zero.vdpm", with_hierarchy_bytes([](vdpm::ByteWriter& w) { w.Varint(0); w.Varint(1); }), "k out of range", "k = 0");
  Invalid("k_65.vdpm", with_hierarchy_bytes([](vdpm::ByteWriter& w) { w.Varint(65); w.Varint(1); }), "k out of range", "k = 65");
  Invalid("too_many_leaves.vdpm", with_hierarchy_bytes([](vdpm::ByteWriter& w) { w.Varint(64); w.Varint(16); w.U8(12); }),
          "more than 65536 leaves", "k = 64, levels = 16: 2^96 leaves (must not overflow the check)");
  Invalid("qbits_24.vdpm", with_hierarchy([](vdpm::Hierarchy& h) { h.grid.bits = 24; }), "qbits out of range", "qbits = 24 (one above the largest)");
  Invalid("step_zero.vdpm", with_hierarchy([](vdpm::Hierarchy& h) { h.grid.step = 0; }), "grid origin or step", "grid step 0");
  Invalid("origin_nan.vdpm", with_hierarchy([](vdpm::Hierarchy& h) { h.grid.origin[1] = NAN; }), "grid origin or step", "grid origin y is NaN");
  Invalid("layer_adds_no_vertices.vdpm",
          with_hierarchy([](vdpm::Hierarchy& h) { h.leaf_layers[0][1].vertex_count = h.leaf_layers[0][0].vertex_count; }),
          "added_vertices out of range", "leaf 0's layer 1 record adds no vertex (a layer holds at least one split)");
  Invalid("cone_axis_zero.vdpm",
          with_hierarchy([](vdpm::Hierarchy& h) { h.nodes[0].cone_axis_q[0] = h.nodes[0].cone_axis_q[1] = h.nodes[0].cone_axis_q[2] = 0; }),
          "normal cone", "the root's normal cone axis is (0, 0, 0)");
  Invalid("sphere_center_off_grid.vdpm",
          with_hierarchy([](vdpm::Hierarchy& h) { h.nodes[1].center_q[2] = uint32_t(h.grid.max_value()) + 1; }),
          "sphere center", "node 1's bounding sphere centre is one step past the grid");
  Invalid("face_count_sum.vdpm", with_hierarchy([](vdpm::Hierarchy& h) { h.face_count += 2; }), "do not add up",
          "face_count is not the leaves' sum");
  Invalid("base_count_mismatch.vdpm",
          with_hierarchy([](vdpm::Hierarchy& h) {
            // Leaf 0 and every node above it claim one base vertex more, the
            // hierarchy staying consistent: no chunk can match it.
            for (auto& l : h.leaf_layers[0]) l.vertex_count += 1;
            for (uint32_t n = h.tree.LeafNode(0);; n = h.tree.Parent(n)) {
              h.nodes[n].base_vertex_count += 1;
              if (n == 0) break;
            }
          }),
          "disagrees with the hierarchy", "leaf 0's base vertex count is one more than any base chunk holds");
  Invalid("layer_vertex_claim_huge.vdpm",
          with_hierarchy([](vdpm::Hierarchy& h) {
            // Leaf 0 claims 1.5 billion vertices from layer 1 on, consistently.
            auto& L = h.leaf_layers[0];
            const uint32_t v = 1500000000u, f = L[0].face_count + 2 * (v - L[0].vertex_count);
            h.face_count += f - L.back().face_count;
            for (size_t l = 1; l < L.size(); ++l) L[l] = {v, f, 0};
          }),
          "",
          "leaf 0's layer records are (1499999987, 0), (0, 0), (0, 0): layers 2 and 3 add no vertex, so a decoder rejects "
          "the hierarchy (section 8) and never reaches the allocation guard of section 11 that the name suggests; " +
              std::string(g_version == 1 ? "`added-2026-12-18/invalid/layer_split_claim_huge.vdpm`"
                                         : "`layer_split_claim_huge.vdpm`") +
              " tests that guard");
  // Vertex splits written by hand against leaf 0's base (spec sections 11, 12).
  {
    const uint32_t base_vertices = parts.hierarchy.leaf_layers[0][0].vertex_count;
    const uint32_t leaf_node = parts.hierarchy.tree.LeafNode(0);
    auto with_layer = [&](const Bytes& layer, uint32_t splits) {
      Parts p = parts;
      for (size_t i = 0; i < p.index.chunks.size(); ++i)
        if (p.index.chunks[i].kind == vdpm::ChunkKind::kLayer && p.index.chunks[i].node == leaf_node &&
            p.index.chunks[i].layer == 1)
          p.payloads[i] = layer;
      // The hierarchy must agree with the new layer's split count, so that
      // only the vertex split itself is wrong.
      auto& L = p.hierarchy.leaf_layers[0];
      const int32_t delta = int32_t(base_vertices + splits) - int32_t(L[1].vertex_count);
      for (size_t l = 1; l < L.size(); ++l) {
        L[l].vertex_count += delta;
        L[l].face_count += 2 * delta;
      }
      p.hierarchy.face_count += 2 * delta;
      p.payloads[0] = vdpm::WriteHierarchy(p.hierarchy);
      return Rebuild(p);
    };
    // A split that fits: vs and vl from leaf 0's first base face (vs
    // followed by vl), so only the field under test is wrong.
    size_t base_at = parts.index.chunks.size();
    for (size_t i = 0; i < parts.index.chunks.size(); ++i)
      if (parts.index.chunks[i].kind == vdpm::ChunkKind::kBase && parts.index.chunks[i].node == leaf_node) base_at = i;
    if (base_at == parts.index.chunks.size()) Die("no leaf base");
    const auto& base_entry = parts.index.chunks[base_at];
    auto leaf_base = vdpm::DecodeBaseChunk(good.data() + base_entry.offset, base_entry.length, 1, 12,
                                           parts.hierarchy.nodes[leaf_node].base_face_count, g_version, nullptr).value();
    vdpm::LeafBase lb = vdpm::SplitBaseByLeaf(leaf_base, 1)[0];
    vdpm::LeafMesh m;
    std::vector<vdpm::GridPos> q;
    for (const auto& k : lb.vertices) q.push_back(k.q);
    if (!m.Init(q, lb.faces)) Die("leaf base with a directed edge twice");
    // The smallest vertex that starts a directed base edge, so that a second
    // flag on the last vertex comes after it.
    uint32_t vs = UINT32_MAX, vl = 0;
    for (const auto& t : lb.faces)
      for (int c = 0; c < 3; ++c)
        if (t[c] < vs) vs = t[c], vl = t[(c + 1) % 3];
    // vl's rank for a one-face wedge (spec section 11, step 5).
    vdpm::LeafMesh ranker = m;
    ranker.PrepareSplit(vs);
    const uint32_t vl_index = ranker.PreparedRankOf(vl, 1);
    std::vector<uint32_t> nb_before;
    m.SortedNeighbors(vs, &nb_before);
    if ((nb_before.size() & (nb_before.size() - 1)) == 0) Die("vs has a power-of-two neighbour count");
    auto one = [&](uint32_t vl_idx, int64_t wedge, std::array<int32_t, 3> residual) {
      HandSplit h;
      h.vs = vs;
      h.vl_rank = vl_idx;
      h.wedge = wedge;
      h.residual = residual;
      return h;
    };
    Invalid("vsplit_vl_out_of_range.vdpm",
            with_layer(LayerBytes(m, {one(static_cast<uint32_t>(nb_before.size()), 1, {0, 0, 0})}), 1),
            "neighbour that does not exist", "a vertex split whose vl_rank equals its vertex's neighbour count");
    Invalid("vsplit_wedge_too_big.vdpm", with_layer(LayerBytes(m, {one(vl_index, 200, {0, 0, 0})}), 1),
            "wedge does not fit", "a vertex split whose wedge is larger than the fan");
    Invalid("vsplit_off_grid.vdpm", with_layer(LayerBytes(m, {one(vl_index, 1, {-100000, 0, 0})}), 1),
            "outside the grid", "a new vertex's position leaves the 12-bit grid");
    Invalid("round_no_splits.vdpm", with_layer(LayerBytes(m, std::vector<std::vector<HandSplit>>{{}}), 1),
            "round with no vertex splits", "a layer whose round has no split flag set (the layer must still add a vertex)");
    Invalid("layer_fewer_splits.vdpm", with_layer(LayerBytes(m, {one(vl_index, 1, {0, 0, 0})}), 2), "",
            "the hierarchy says layer 1 adds 2 vertices, its chunk ends after 1 split");
    // Valid, written by hand: leaf 0 keeps one layer holding one split the
    // encoder never makes, of an interior vertex with its wedge one face
    // short of the whole fan (far from the coded centre) and a residual
    // that moves the new vertex to the middle of the grid (a long uint
    // prefix).
    {
      uint32_t hv = UINT32_MAX, hl = 0;
      for (uint32_t v = 0; v < base_vertices && hv == UINT32_MAX; ++v)
        if (!m.OnBaseBorder(v) && m.FaceCount(v) >= 4) hv = v;
      if (hv == UINT32_MAX) Die("no interior base vertex in leaf 0");
      for (const auto& t : lb.faces)
        for (int c = 0; c < 3; ++c)
          if (t[c] == hv) hl = t[(c + 1) % 3];
      HandSplit h;
      h.vs = hv;
      h.wedge = static_cast<int64_t>(m.FaceCount(hv)) - 1;
      vdpm::LeafMesh ranker = m;
      ranker.PrepareSplit(hv);
      h.vl_rank = ranker.PreparedRankOf(hl, static_cast<uint32_t>(h.wedge));
      h.residual = {2048 - m.positions()[hv][0], 0, -1};
      Parts p = parts;
      auto& L = p.hierarchy.leaf_layers[0];
      p.hierarchy.vertex_count -= L.back().vertex_count - (base_vertices + 1);
      p.hierarchy.face_count -= L.back().face_count - (L[0].face_count + 2);
      L.resize(2);
      L[1] = {base_vertices + 1, L[0].face_count + 2, 0};
      for (size_t i = p.index.chunks.size(); i-- > 0;) {
        const auto& e = p.index.chunks[i];
        if (e.kind != vdpm::ChunkKind::kLayer || e.node != leaf_node) continue;
        if (e.layer == 1) {
          p.payloads[i] = LayerBytes(m, {h}, 3);
        } else {
          p.index.chunks.erase(p.index.chunks.begin() + i);
          p.payloads.erase(p.payloads.begin() + i);
        }
      }
      p.payloads[0] = vdpm::WriteHierarchy(p.hierarchy);
      Valid("hand_split_k2_l1.vdpm", Rebuild(p),
            "written from the spec's syntax: one hand-made split in leaf 0 (wedge F - 1, residual of about 2000 grid steps, predictor 3), leaf 0 with 1 layer, leaf 1 with 3");
    }
  }
  // A base whose faces hold one directed edge twice (spec section 10): the
  // one-leaf sphere with one face turned over, so that it runs along its
  // neighbour's shared edge in the same direction. Counts are unchanged.
  {
    Parts p = Split(Encode(vdpm::shapes::UvSphere(16, 9), 2, 0, 12, 8));
    const size_t at = EntryIndex(p, vdpm::ChunkKind::kBase, UINT32_MAX);
    auto base = vdpm::DecodeBaseChunk(p.payloads[at].data(), p.payloads[at].size(), 1, 12,
                                      p.hierarchy.nodes[0].base_face_count, g_version, nullptr).value();
    const vdpm::Triangle first = base.faces[0];
    bool flipped = false;
    for (size_t f = 1; f < base.faces.size() && !flipped; ++f) {
      vdpm::Triangle& t = base.faces[f];
      for (int c = 0; c < 3 && !flipped; ++c)
        if (t[c] == first[1] && t[(c + 1) % 3] == first[0]) std::swap(t[c], t[(c + 1) % 3]), flipped = true;
    }
    if (!flipped) Die("no face shares the first face's first edge");
    auto bytes = vdpm::EncodeBaseChunk(base, 1, 12, g_version);
    if (!bytes.ok()) Die(bytes.status().message());
    p.payloads[at] = bytes.value();
    Invalid("base_directed_edge_twice.vdpm", Rebuild(p), "directed edge in two faces",
            "a base with two faces that both run from one vertex to another (one face turned over)");
  }
  // A base whose Draco header claims 2^30 faces (spec section 10): Draco
  // would allocate gigabytes for them before finding the data short, so a
  // decoder must compare the claim with the hierarchy first. The one-leaf
  // sphere, so that no other base chunk can stand in.
  {
    Parts p = Split(Encode(vdpm::shapes::UvSphere(16, 9), 2, 0, 12, 8));
    const size_t at = EntryIndex(p, vdpm::ChunkKind::kBase, UINT32_MAX);
    const Bytes original = p.payloads[at];
    const BaseChunkParts base = SplitBaseChunk(original);
    const uint64_t draco_size = base.draco.size();
    vdpm::ByteReader header(base.draco.data() + 12, draco_size - 12);  // 11-byte header, traversal type
    header.Varint();                                                    // num_encoded_vertices
    const size_t faces_at = 12 + header.position();
    header.Varint();  // num_faces
    const size_t faces_end = 12 + header.position();
    // The chunk with the Draco header's num_faces set to `faces`; `*size` its Draco bytes.
    auto with_faces = [&](uint64_t faces, uint64_t* size) {
      vdpm::ByteWriter count;
      count.Varint(faces);
      Bytes draco(base.draco.begin(), base.draco.begin() + faces_at);
      draco.insert(draco.end(), count.bytes().begin(), count.bytes().end());
      draco.insert(draco.end(), base.draco.begin() + faces_end, base.draco.end());
      *size = draco.size();
      return JoinBaseChunk(draco, base.rest);
    };
    uint64_t size = 0;
    p.payloads[at] = with_faces(uint64_t(1) << 30, &size);
    Invalid("draco_faces_huge.vdpm", Rebuild(p), "the hierarchy says",
            "a one-leaf file whose base Draco header claims 2^30 faces where the hierarchy says 4: rejected before Draco allocates for them");
    if (g_version >= 2) {
      // Version 2 allows 32 faces a Draco byte (section 10): a claim of one
      // face more, with the hierarchy agreeing (the leaf's layers dropped).
      p.payloads[at] = original;
      uint64_t faces = 32 * draco_size + 1;
      for (int i = 0; i < 3; ++i) {
        with_faces(faces, &size);
        faces = 32 * size + 1;
      }
      Bytes claim = with_faces(faces, &size);
      if (faces != 32 * size + 1) Die("draco_faces_33: the size did not settle");
      Parts q;
      q.hierarchy = p.hierarchy;
      auto& layers = q.hierarchy.leaf_layers[0];
      layers.resize(1);
      layers[0].face_count = static_cast<uint32_t>(faces);
      layers[0].error_q = 0;
      q.hierarchy.nodes[q.hierarchy.tree.LeafNode(0)].base_face_count = layers[0].face_count;
      q.hierarchy.face_count = faces;
      q.hierarchy.vertex_count = layers[0].vertex_count;
      for (size_t i = 0; i < p.index.chunks.size(); ++i)
        if (p.index.chunks[i].kind != vdpm::ChunkKind::kLayer) {
          q.index.chunks.push_back(p.index.chunks[i]);
          q.payloads.push_back(i == at ? claim : p.payloads[i]);
        }
      q.index.version = p.index.version;
      q.payloads[0] = vdpm::WriteHierarchy(q.hierarchy);
      Invalid("draco_faces_33_per_byte.vdpm", Rebuild(q), "more than 32 faces per byte",
              "a one-leaf file whose base Draco header claims one face more than 32 a Draco byte, the hierarchy agreeing: "
              "rejected before Draco allocates for them (version 2, section 10)");
    }
  }
  // A stream that does not start with a header packet.
  {
    auto server = vdpm::Server::Open(good).value();
    vdpm::View v;
    v.direction = vdpm::Vec3{0, 0, 1};
    vdpm::ReceiverState has_header = vdpm::ReceiverState::Empty(server->hierarchy());
    has_header.has_header = true;
    auto headless = server->Transmit(v, vdpm::ViewingMode::kStatic, vdpm::DecisionSource::kHierarchy, has_header);
    Write("invalid/no_header.vdps", headless->stream);
    g_invalid_expected << "no_header.vdps no stream header\n";
    g_invalid_readme << "| `no_header.vdps` | a stream with no stream header packet at all (a stream set that ends without "
                        "one is rejected as a whole, errata E3) | `no stream header` |\n";
  }

  if (g_version >= 2) {
    // Version 2's release set is one set: version 1's additions' cuts went in
    // with the rest (Frozen reads them from this set). It is frozen
    // (vectors/v2/FROZEN): vectors added later go in a dated set of their
    // own after it, as version 1's below.
    g_src = src;
    Additions();
    AdditionsE11();
    AdditionsE12();
    AttributeVectors();
    WedgeVectors();
    MaterialVectors();
    std::ofstream(g_out + "/valid/no_fallback.txt") << g_no_fallback.str();
    WriteSetFiles(g_out + "/",
                  "# Valid vectors (version " + version + ")\n\nVersion " + version + " was released on 2026-12-18 "
                  "(spec/vdpm-format-v2.md) and these files are frozen (`../FROZEN`). A decoder MUST decode these. `expected.txt` gives, per line, a file (or "
                  "streams joined by `+`, decoded in order), a selection (`all`, `base`, a `LEAF:LAYERS` list, or `-` for "
                  "streams: what they carry) and the canonical hash of the decoded mesh (spec section 13); a line may "
                  "want `reject`. `no_fallback.txt` gives the lines whose outcome differs without fallback.",
                  "# Invalid vectors (version " + version + ")\n\nFrozen with version " + version + "'s release (`../FROZEN`). A decoder MUST reject these (decoding the full "
                  "selection, or the streams). `expected.txt` gives each file and the text the reference CLI's error "
                  "contains (empty: any error). `_source.vdpm` is the valid file most others are cut from.");
    AdditionsE13Set();
    AdditionsRangesSet();
    return 0;
  }
  WriteSetFiles(g_out + "/",
                "# Valid vectors (version 1)\n\nA decoder MUST decode these. `expected.txt` gives, per line, a file (or "
                "streams joined by `+`, decoded in order), a selection (`all`, `base`, a `LEAF:LAYERS` list, or `-` for "
                "streams: what they carry) and the canonical hash of the decoded mesh (spec section 13).",
                "# Invalid vectors (version 1)\n\nA decoder MUST reject these (decoding the full selection, or the stream). "
                "`expected.txt` gives each file and the text the reference CLI's error contains (empty: any error). "
                "`_source.vdpm` is the valid file the others are cut from.");

  // ---- additions of 2026-12-18 (spec section 19, errata): new files beside
  // the frozen ones, closing the coverage holes of issue 18.
  g_set = std::string(kAdditions) + "/";
  g_src = src;
  Additions();
  std::ofstream(g_out + "/" + g_set + "valid/no_fallback.txt") << g_no_fallback.str();
  WriteSetFiles(g_out + "/" + g_set,
                "# Valid vectors (version 1, added 2026-12-18)\n\nAdded beside the frozen set (spec section 19, errata); "
                "the frozen files are unchanged. A decoder MUST decode these. `expected.txt` as in `../../valid/`, except "
                "that a line may want `reject`: the decoder must then exit non-zero. `no_fallback.txt` gives the lines "
                "whose outcome differs when the decoder runs without falling back from a damaged merged base to its "
                "descendants' chunks (`conformance/run --no-fallback`).",
                "# Invalid vectors (version 1, added 2026-12-18)\n\nAdded beside the frozen set (spec section 19, "
                "errata). A decoder MUST reject these (decoding the full selection, or the streams). `expected.txt` gives "
                "each file and the text the reference CLI's error contains (empty: any error).");

  // ---- additions of errata E11 (hostile input, issue 14), a set of their own
  // since a set is written once; it has no valid files.
  g_set = std::string(kAdditionsE11) + "/";
  AdditionsE11();
  WriteSetFiles(g_out + "/" + g_set, "",
                "# Invalid vectors (version 1, added 2026-12-18 with errata E11)\n\nAdded beside the frozen set (spec "
                "section 19, errata E11). A decoder MUST reject these. `expected.txt` as in `../../invalid/`.");

  AdditionsE13Set();
  AdditionsRangesSet();
  // ---- additions of errata E12 (found by the second decoder written from the
  // text alone, spec section 19), a set of their own.
  g_set = std::string(kAdditionsE12) + "/";
  AdditionsE12();
  WriteSetFiles(g_out + "/" + g_set, "",
                "# Invalid vectors (version 1, added 2026-12-18 with errata E12)\n\nAdded beside the frozen set (spec "
                "section 19, errata E12). A decoder MUST reject these. `expected.txt` as in `../../invalid/`.");
  return 0;
}
