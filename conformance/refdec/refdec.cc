// refdec: a reference decoder for .vdpm files and .vdps streams, written from
// spec/vdpm-format.md (version 1) and spec/vdpm-format-v2.md (version 2,
// specified by difference; its amendments are marked "v2") section by
// section and sharing no code with the
// production decoder (codec/, bitstream/). It uses Draco only where the spec
// does: for base meshes (section 10) and their attributes (v2 section 22),
// and for symbol streams (section 5.1). Spec passages it had to read one way
// of several are in findings-*.md (issue 15).
//
// It aims at clarity, not speed: it decodes a selection and prints the
// canonical hash of the result (section 13).
//
//   refdec [--no-fallback] FILE.vdpm [all|base|LEAF:LAYERS,...]
//   refdec STREAM.vdps [STREAM.vdps ...]
//
// A leaf's base comes from the merged base of the highest node all of whose
// leaves are selected (section 13's SHOULD); when that chunk is damaged or
// rejected, from its children's chunks, unless --no-fallback is given: then
// those leaves are unavailable and the selection is rejected.
//
// Exit status: 0 with the hash on stdout; 1 with "refdec: <reason>" on
// stderr when the input is rejected.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <memory>
#include <string>
#include <vector>

#include "draco/compression/config/compression_shared.h"
#include "draco/compression/decode.h"
#include "draco/compression/entropy/symbol_decoding.h"
#include "draco/core/decoder_buffer.h"

namespace {

using Bytes = std::vector<uint8_t>;

struct Rejected {
  std::string why;
};
[[noreturn]] void Reject(const std::string& why) { throw Rejected{why}; }

// ---- Section 1: conventions -------------------------------------------------

class Reader {
 public:
  Reader(const uint8_t* p, size_t n, std::string what) : p_(p), n_(n), what_(std::move(what)) {}
  size_t pos() const { return pos_; }
  size_t left() const { return n_ - pos_; }
  bool done() const { return pos_ == n_; }
  const uint8_t* take(size_t k) {
    if (k > left()) Reject(what_ + ": truncated");
    pos_ += k;
    return p_ + pos_ - k;
  }
  uint64_t le(int bytes) {
    const uint8_t* b = take(bytes);
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= uint64_t(b[i]) << (8 * i);
    return v;
  }
  uint8_t u8() { return static_cast<uint8_t>(le(1)); }
  uint16_t u16() { return static_cast<uint16_t>(le(2)); }
  uint32_t u32() { return static_cast<uint32_t>(le(4)); }
  float f32() {
    uint32_t b = u32();
    float f;
    std::memcpy(&f, &b, 4);
    return f;
  }
  double f64() {
    uint64_t b = le(8);
    double d;
    std::memcpy(&d, &b, 8);
    return d;
  }
  // LEB128, at most 10 bytes, minimal, below 2^64.
  uint64_t varint() {
    uint64_t v = 0;
    for (int i = 0; i < 10; ++i) {
      uint8_t b = u8();
      if (i == 9 && b > 1) Reject(what_ + ": varint above 2^64");
      v |= uint64_t(b & 0x7F) << (7 * i);
      if (!(b & 0x80)) {
        if (i > 0 && b == 0) Reject(what_ + ": non-minimal varint");
        return v;
      }
    }
    Reject(what_ + ": varint longer than 10 bytes");
  }
  uint64_t varint(uint64_t lo, uint64_t hi, const char* field) {
    uint64_t v = varint();
    if (v < lo || v > hi) Reject(what_ + ": " + field + " out of range");
    return v;
  }
  // A size field whose range is lo .. the bytes that remain after it.
  uint64_t size(uint64_t lo, const char* field) {
    uint64_t v = varint();
    if (v < lo || v > left()) Reject(what_ + ": " + field + " out of range (past the end)");
    return v;
  }

 private:
  const uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;
  std::string what_;
};

uint32_t Crc32c(const uint8_t* p, size_t n) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc & 1) ? (crc >> 1) ^ 0x82F63B78u : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}


// ---- Section 5: symbol streams ---------------------------------------------

std::vector<uint32_t> SymbolStream(Reader& r, uint64_t count) {
  const uint64_t stream_length = r.varint();
  Reader s(r.take(stream_length), stream_length, "symbol stream");
  if (count == 0) {
    if (stream_length != 0) Reject("symbol stream: bytes but no symbols");
    return {};
  }
  if (stream_length == 0) Reject("symbol stream: empty but symbols expected");
  const uint64_t coded_length = s.size(1, "coded_length");
  if (count > 32768 * coded_length) Reject("symbol stream: more symbols than its bytes can hold");
  const uint8_t* coded = s.take(coded_length);
  std::vector<uint32_t> out(count);
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(coded), coded_length);
  buffer.set_bitstream_version(DRACO_BITSTREAM_VERSION(2, 2));
  if (!draco::DecodeSymbols(static_cast<uint32_t>(count), 1, &buffer, out.data())) Reject("symbol stream: bad rANS data");
  for (uint32_t& v : out) {
    if (v > 65535) Reject("symbol stream: symbol above 65535");
    if (v == 65535) v = static_cast<uint32_t>(65535 + s.varint(0, 0xFFFFFFFFull - 65535, "escape"));
  }
  if (!s.done()) Reject("symbol stream: bytes left after the escapes");
  return out;
}

// ---- Section 5.2: range-coded data -----------------------------------------

struct Prob {
  uint32_t p0 = 1024;
  uint32_t updates = 0;  // how often it has adapted
  // The shift of the next update: 2, 2, 3 x 4, 4 x 24, 5 x 96, then 6.
  int shift() const { return updates < 2 ? 2 : updates < 6 ? 3 : updates < 30 ? 4 : updates < 126 ? 5 : 6; }
};

class RangeData {
 public:
  RangeData(const uint8_t* p, size_t n) : p_(p), n_(n) {
    range_ = 0xFFFFFFFFu;
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next_byte();
  }
  uint32_t bit(Prob& m) {
    const uint32_t bound = (range_ >> 11) * m.p0;
    const int s = m.shift();
    ++m.updates;
    uint32_t b;
    if (code_ < bound) {
      range_ = bound;
      m.p0 += (2048 - m.p0) >> s;
      b = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      m.p0 -= m.p0 >> s;
      b = 1;
    }
    normalize();
    return b;
  }
  uint32_t direct(int n) {
    uint32_t v = 0;
    for (int i = 0; i < n; ++i) {
      range_ >>= 1;
      uint32_t b = 0;
      if (code_ >= range_) {
        code_ -= range_;
        b = 1;
      }
      v = 2 * v + b;
      normalize();
    }
    return v;
  }
  // End rule: every byte read, at most 4 zeros beyond.
  void end() const {
    if (overrun_) Reject("range-coded data: read beyond its end");
    if (pos_ < n_) Reject("range-coded data: bytes left over");
  }
  bool overrun() const { return overrun_; }

 private:
  uint8_t next_byte() {  // zero past the end; more than 4 past it is an overrun
    if (pos_ < n_) return p_[pos_++];
    if (++pos_ > n_ + 4) overrun_ = true;
    return 0;
  }
  void normalize() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      code_ = (code_ << 8) | next_byte();
    }
  }
  const uint8_t* p_;
  size_t n_, pos_ = 0;
  uint32_t range_ = 0, code_ = 0;
  bool overrun_ = false;
};

// ---- Section 5.3: integer codes ---------------------------------------------

struct UIntProbs {
  Prob prefix[31], first[31];
};
struct SIntProbs {
  Prob zero, sign;
  UIntProbs magnitude;
};
struct TreeProbs {
  Prob node[16];
};

uint32_t DecodeUInt(RangeData& d, UIntProbs& m) {
  int k = 0;
  while (d.bit(m.prefix[k])) {
    ++k;
    if (k == 31) Reject("range-coded data: uint prefix of 31 ones");
  }
  if (k == 0) return 0;
  const uint32_t f = d.bit(m.first[k]);
  const uint32_t r = d.direct(k - 1);
  return static_cast<uint32_t>((uint64_t(1) << k) + (uint64_t(f) << (k - 1)) + r - 1);
}

int64_t DecodeSInt(RangeData& d, SIntProbs& m) {
  if (!d.bit(m.zero)) return 0;
  const uint32_t negative = d.bit(m.sign);
  const int64_t a = int64_t(DecodeUInt(d, m.magnitude)) + 1;
  return negative ? -a : a;
}

uint32_t DecodeTree(RangeData& d, TreeProbs& m, int b) {
  uint32_t x = 1;
  for (int i = 0; i < b; ++i) x = 2 * x + d.bit(m.node[x]);
  return x - (1u << b);
}

// ---- Sections 3 and 4: header and directory --------------------------------

struct Entry {
  int kind;
  uint64_t node, layer, offset, length;
  uint32_t checksum;
};

struct Index {
  uint16_t version;  // 1 or 2 (section 3)
  std::vector<Entry> entries;
  uint64_t end;  // header + directory + every chunk
};

Index ReadIndex(const uint8_t* p, size_t n, bool whole_file) {
  Reader h(p, n, "file header");
  const uint8_t* magic = h.take(4);
  if (std::memcmp(magic, "VDPM", 4) != 0) Reject("bad magic");
  const uint16_t version = h.u16();
  if (version != 1 && version != 2) Reject("unsupported version");
  if (h.u16() != 0) Reject("nonzero header_flags");
  const uint32_t directory_size = h.u32();
  const uint32_t directory_checksum = h.u32();
  if (directory_size > h.left()) Reject("directory past the end of the data");
  const uint8_t* dir = h.take(directory_size);
  if (Crc32c(dir, directory_size) != directory_checksum) Reject("directory checksum mismatch");
  Reader d(dir, directory_size, "directory");
  const uint64_t count = d.varint(1, directory_size / 5, "chunk_count");
  Index index;
  index.version = version;
  uint64_t offset = 16 + directory_size;
  for (uint64_t i = 0; i < count; ++i) {
    Entry e;
    e.kind = i == 0 ? 1 : 0;  // the first is the hierarchy; the hierarchy names the rest
    e.node = e.layer = 0;
    e.length = d.varint(0, uint64_t(1) << 48, "length");
    e.checksum = d.u32();
    e.offset = offset;
    offset += e.length;
    index.entries.push_back(e);
  }
  if (!d.done()) Reject("directory: trailing bytes");
  index.end = offset;
  if (whole_file && offset != n) Reject("file size differs from the directory's");
  return index;
}

// ---- Section 6: node numbering ---------------------------------------------

struct Shape {
  uint64_t k, levels;
  uint64_t level_size(uint64_t l) const {
    uint64_t s = 1;
    for (uint64_t i = 0; i < l; ++i) s *= k;
    return s;
  }
  uint64_t first_of_level(uint64_t l) const {
    uint64_t s = 0;
    for (uint64_t i = 0; i < l; ++i) s += level_size(i);
    return s;
  }
  uint64_t nodes() const { return first_of_level(levels + 1); }
  uint64_t leaves() const { return level_size(levels); }
  uint64_t leaf_node(uint64_t leaf) const { return first_of_level(levels) + leaf; }
  uint64_t level_of(uint64_t node) const {
    uint64_t l = 0;
    while (first_of_level(l + 1) <= node) ++l;
    return l;
  }
  uint64_t leaves_under(uint64_t node) const { return level_size(levels - level_of(node)); }
  uint64_t first_leaf_under(uint64_t node) const {
    uint64_t l = level_of(node);
    return (node - first_of_level(l)) * level_size(levels - l);
  }
  uint64_t parent(uint64_t node) const { return (node - 1) / k; }
};

// ---- Section 8: hierarchy ---------------------------------------------------

struct Layer {
  uint64_t vertices, faces;
};

// v2 section 22: an attribute record of the hierarchy.
enum AttributeKind { kNormal = 1, kColour = 2, kTexCoord = 3, kMaterial = 4 };
struct Attribute {
  int kind, components, bits;
  bool per_corner = false;     // domain 1 ("wedges"): a value per face corner, not per vertex
  int64_t max;                 // largest component value: 2^bits - 2 for a normal, material_count - 1 for
                               // a material (v2 section 23), else 2^bits - 1
  float origin[2] = {0, 0};    // texture coordinates only
  float range = 0;             // texture coordinates only
};
using Value = std::array<int64_t, 4>;  // an attribute value's components (unused ones 0)

struct Hier {
  uint16_t version;
  bool vertex_map = false;  // v2: a vertex map chunk follows the layer chunks (flags bit 0)
  bool visibility = false;  // v2 (revision 9): a visibility chunk follows the hierarchy (flags bit 2)
  std::vector<Attribute> attributes;  // v2 section 22, in record order
  // v2 section 23: flags bit 1, a material table after the attribute
  // records. The records are checked, not kept: the canonical hash needs
  // only each face's material index, and refdec outputs no materials.
  bool material_table = false;
  uint64_t material_count = 0, image_count = 0;
  int material_attribute = -1;  // the index of the kind-4 record, or -1 (every face has material 0)
  Shape shape;
  int qbits;
  double origin[3], step;
  std::vector<uint64_t> base_vertices, base_faces;  // per node
  std::vector<std::vector<Layer>> layers;           // per leaf, [0] base
};

// v2 section 23: the material table, after the attribute records. Every
// record's fields are range-checked; then the material record's bits and
// max, which depend on material_count.
void ReadMaterialTable(Reader& r, Hier& h) {
  h.material_count = r.varint(1, 65536, "material_count");
  h.image_count = r.varint(0, h.material_count, "image_count (0 .. material_count)");
  // Before reading (or allocating for) the records: each is at least 3
  // bytes (name_length, present, base_color_image).
  if (h.material_count * 3 > r.left())
    Reject("hierarchy: " + std::to_string(h.material_count) + " materials cannot fit in the " + std::to_string(r.left()) +
           " bytes left");
  for (uint64_t i = 0; i < h.material_count; ++i) {
    const std::string which = "hierarchy: material " + std::to_string(i);
    const uint64_t name_length = r.varint(0, 1024, "material name_length");
    r.take(name_length);  // meant as UTF-8, not checked (section 23)
    const uint8_t present = r.u8();
    // A NaN fails every comparison, so it is outside every range.
    auto unit = [&](const char* field) {
      const float f = r.f32();
      if (!(f >= 0.0f && f <= 1.0f)) Reject(which + ": " + field + " outside 0 .. 1");
    };
    if (present & 1)
      for (const char* c : {"base_color red", "base_color green", "base_color blue", "base_color alpha"}) unit(c);
    if (present & 2) unit("metallic");
    if (present & 4) unit("roughness");
    if (present & 8)
      for (const char* c : {"emissive red", "emissive green", "emissive blue"}) unit(c);
    if (present & 16) {
      const float cutoff = r.f32();
      if (!(std::isfinite(cutoff) && cutoff >= 0.0f)) Reject(which + ": alpha_cutoff not finite and >= 0");
    }
    // Bit 5, double sided, has no field; bits 6 .. 7 are the alpha mode.
    if ((present >> 6) == 3) Reject(which + ": alpha mode 3 (0 OPAQUE, 1 MASK, 2 BLEND)");
    const uint64_t image = r.varint();
    if (image > h.image_count)
      Reject(which + ": base_color_image " + std::to_string(image) + " past the " + std::to_string(h.image_count) + " images");
  }
  if (h.material_attribute >= 0) {
    Attribute& a = h.attributes[h.material_attribute];
    if ((uint64_t(1) << a.bits) < h.material_count)
      Reject("hierarchy: material attribute of " + std::to_string(a.bits) + " bits for " + std::to_string(h.material_count) +
             " materials");
    a.max = static_cast<int64_t>(h.material_count) - 1;
  }
}

Hier ReadHierarchy(const uint8_t* p, size_t n, uint16_t version) {
  Reader r(p, n, "hierarchy");
  Hier h;
  h.version = version;
  h.shape.k = r.varint(1, 64, "k");
  h.shape.levels = r.varint(0, 64, "levels");
  // k^levels <= 65536, computed without overflow.
  uint64_t leaves = 1;
  for (uint64_t i = 0; i < h.shape.levels; ++i) {
    leaves *= h.shape.k;
    if (leaves > 65536) Reject("hierarchy: more than 65536 leaves");
  }
  h.qbits = r.u8();
  if (h.qbits < 1 || h.qbits > 23) Reject("hierarchy: qbits out of range");
  for (double& o : h.origin) o = r.f64();
  h.step = r.f64();
  if (!std::isfinite(h.origin[0]) || !std::isfinite(h.origin[1]) || !std::isfinite(h.origin[2]) ||
      !std::isfinite(h.step) || !(h.step > 0))
    Reject("hierarchy: bad grid");
  // Errata E11: both ends of the grid on every axis within binary32 range.
  for (int a = 0; a < 3; ++a) {
    const double far_end = h.origin[a] + double((1u << h.qbits) - 1) * h.step;
    if (std::fabs(h.origin[a]) > 3.4028234663852886e38 || !(std::fabs(far_end) <= 3.4028234663852886e38))
      Reject("hierarchy: grid past the binary32 range");
  }
  r.varint(0, 0xFFFFFFFFu, "vertex_count");
  const uint64_t face_count = r.varint(0, 0xFFFFFFFFu, "face_count");
  if (version >= 2) {  // v2 section 8
    const uint64_t attribute_count = r.varint(0, 4, "attribute_count");
    // v2 section 8 (revision 8): the flags byte, formerly vertex_map.
    const uint8_t flags = r.u8();
    if (flags & 0xF8) Reject("hierarchy: flags with reserved bits 3 .. 7 set (" + std::to_string(flags) + ")");
    h.vertex_map = flags & 1;
    h.material_table = flags & 2;
    h.visibility = flags & 4;
    // v2 section 22: the attribute records, after the flags.
    for (uint64_t i = 0; i < attribute_count; ++i) {
      Attribute a;
      a.kind = r.u8();
      a.components = r.u8();
      a.bits = r.u8();
      const int domain = r.u8();
      if (a.kind < kNormal || a.kind > kMaterial) Reject("hierarchy: attribute kind out of range");
      if (!h.attributes.empty() && a.kind <= h.attributes.back().kind)
        Reject("hierarchy: attribute kinds not in strictly increasing order");
      if (a.kind == kNormal && a.components != 2) Reject("hierarchy: normals with " + std::to_string(a.components) + " components (2, octahedral)");
      if (a.kind == kColour && a.components != 3 && a.components != 4) Reject("hierarchy: colours with " + std::to_string(a.components) + " components (3 or 4)");
      if (a.kind == kTexCoord && a.components != 2) Reject("hierarchy: texture coordinates with " + std::to_string(a.components) + " components (2)");
      if (a.kind == kMaterial && a.components != 1) Reject("hierarchy: materials with " + std::to_string(a.components) + " components (1)");
      if (a.bits < (a.kind == kNormal ? 2 : 1) || a.bits > 16) Reject("hierarchy: attribute bits out of range");
      if (domain > 1) Reject("hierarchy: attribute domain " + std::to_string(domain) + " (0 per vertex, 1 per corner)");
      if (a.kind == kMaterial && domain != 1) Reject("hierarchy: materials not per corner (domain " + std::to_string(domain) + ", must be 1)");
      // A material record needs the table, which follows the records.
      if (a.kind == kMaterial && !h.material_table) Reject("hierarchy: a material attribute but no material table (flags bit 1 clear)");
      if (a.kind == kMaterial) h.material_attribute = static_cast<int>(h.attributes.size());
      a.per_corner = domain == 1;
      a.max = (int64_t(1) << a.bits) - (a.kind == kNormal ? 2 : 1);
      if (a.kind == kTexCoord) {
        a.origin[0] = r.f32();
        a.origin[1] = r.f32();
        a.range = r.f32();
        // "origin[k] + range finite in binary32": the sum taken in binary32.
        if (!std::isfinite(a.origin[0]) || !std::isfinite(a.origin[1]) || !std::isfinite(a.range) || !(a.range > 0) ||
            !std::isfinite(a.origin[0] + a.range) || !std::isfinite(a.origin[1] + a.range))
          Reject("hierarchy: texture coordinate origin or range out of range");
      }
      h.attributes.push_back(a);
    }
    if (h.material_table) ReadMaterialTable(r, h);
  }
  const uint64_t nodes = h.shape.nodes();
  // Node records: center, radius, cone_axis, cone_cos, base_vertex_count.
  if (nodes * 9 > r.left()) Reject("hierarchy: truncated node records");
  h.base_faces.assign(nodes, 0);
  for (uint64_t i = 0; i < nodes; ++i) {
    for (int c = 0; c < 3; ++c) r.varint(0, (uint64_t(1) << h.qbits) - 1, "sphere center");
    r.varint(0, uint64_t(1) << 25, "sphere radius");
    int axis[3];
    for (int& a : axis) a = static_cast<int8_t>(r.u8());
    const int cone_cos = static_cast<int8_t>(r.u8());
    if (axis[0] == -128 || axis[1] == -128 || axis[2] == -128 || cone_cos == -128 || (axis[0] == 0 && axis[1] == 0 && axis[2] == 0))
      Reject("hierarchy: normal cone out of range");
    h.base_vertices.push_back(r.varint(0, 0xFFFFFFFFu, "base_vertex_count"));
  }
  // Leaf records: layer_count, base face_count and error, then per layer
  // the vertices it adds (at least one; two faces each) and its error.
  uint64_t total = 0;
  for (uint64_t leaf = 0; leaf < h.shape.leaves(); ++leaf) {
    const uint64_t count = r.varint(0, 255, "layer_count");
    if (count * 2 > r.left()) Reject("hierarchy: truncated layer records");
    std::vector<Layer> ls(1);
    ls[0].vertices = h.base_vertices[h.shape.leaf_node(leaf)];
    ls[0].faces = r.varint(0, 0xFFFFFFFFu, "base face_count");
    uint64_t error = r.varint(0, 0xFFFFFFFFu, "geometric_error");
    for (uint64_t l = 1; l <= count; ++l) {
      const uint64_t added = r.varint(1, 0xFFFFFFFFu, "added_vertices");
      const uint64_t finer = r.varint(0, 0xFFFFFFFFu, "geometric_error");
      // v2 section 8: errors are bounds, non-increasing to 0.
      if (version >= 2 && finer > error) Reject("hierarchy: an error bound above the coarser one");
      error = finer;
      Layer x{ls.back().vertices + added, ls.back().faces + 2 * added};
      if (x.vertices > 0xFFFFFFFFu || x.faces > 0xFFFFFFFFu) Reject("hierarchy: layer counts too large");
      ls.push_back(x);
    }
    if (version >= 2 && error != 0) Reject("hierarchy: error bound at full resolution not 0");
    // Errata 2026-12-18 (E8): an empty leaf has no base vertices and no layers.
    if (ls[0].faces == 0 && (count > 0 || ls[0].vertices > 0)) Reject("hierarchy: an empty leaf with layers or base vertices");
    h.base_faces[h.shape.leaf_node(leaf)] = ls[0].faces;
    total += ls.back().faces;
    h.layers.push_back(ls);
  }
  // v2 section 8 (revision 9): the chunk ends with the last leaf record;
  // the visibility data is a chunk of its own (section 21, CheckVisibility).
  if (!r.done()) Reject("hierarchy: trailing bytes");
  if (total != face_count) Reject("hierarchy: face counts do not add up");
  // An inner node's base faces are its children's (children come later).
  for (uint64_t node = h.shape.first_of_level(h.shape.levels); node-- > 0;)
    for (uint64_t c = 1; c <= h.shape.k; ++c) h.base_faces[node] += h.base_faces[node * h.shape.k + c];
  // Errata 2026-12-18 (E8): a node without base faces has no base vertices.
  for (uint64_t node = 0; node < nodes; ++node)
    if (h.base_faces[node] == 0 && h.base_vertices[node] > 0) Reject("hierarchy: an empty node with base vertices");
  return h;
}

// ---- v2 section 21: the visibility chunk -----------------------------------

// Why the visibility chunk (kind 6) is unusable to a client deciding from
// it, or "" when it is usable. A decoder of meshes needs nothing from it
// (section 21: it never makes a file or a selection undecodable), so
// refdec only checks it and reports the outcome on stderr; nothing here
// rejects. The chunk: visibility_resolution N (even, 2 .. 16), then per
// leaf a vertex cell mask and a face cell mask of ceil(N^2 / 8) bytes each,
// a weight 1 .. 255 per set vertex cell, then an extent per set vertex
// cell (2-bit first <= last column, then first <= last row).
std::string CheckVisibility(const Bytes& chunk, const Hier& h) {
  size_t at = 0;
  auto left = [&] { return chunk.size() - at; };
  // An empty chunk has no visibility_resolution; the text lists no such
  // case, so it is taken as the chunk ending inside its first field.
  if (left() < 1) return "the chunk ends before visibility_resolution";
  const unsigned n = chunk[at++];
  if (n == 0 || n % 2 != 0 || n > 16)
    return "visibility_resolution " + std::to_string(n) + " (an even number 2 .. 16)";
  const uint64_t cells = uint64_t(n) * n, mask_bytes = (cells + 7) / 8;
  for (uint64_t leaf = 0; leaf < h.shape.leaves(); ++leaf) {
    const std::string which = "leaf " + std::to_string(leaf) + ": ";
    uint64_t set[2] = {0, 0};
    std::vector<uint64_t> vertex_cells;  // the set bits of the vertex mask, in increasing order
    for (int m = 0; m < 2; ++m) {
      if (left() < mask_bytes) return which + "the chunk ends inside the record";
      for (uint64_t bit = 0; bit < 8 * mask_bytes; ++bit)
        if (chunk[at + bit / 8] >> (bit % 8) & 1) {
          if (bit >= cells)
            return which + (m == 0 ? "vertex" : "face") + " cells: bit " + std::to_string(bit) + " set past the " +
                   std::to_string(cells) + " cells";
          ++set[m];
          if (m == 0) vertex_cells.push_back(bit);
        }
      at += mask_bytes;
    }
    if ((set[0] == 0) != (set[1] == 0))
      return which + (set[0] == 0 ? "face cells without vertex cells" : "vertex cells without face cells");
    if (left() < 2 * set[0]) return which + "the chunk ends inside the record";
    for (uint64_t i = 0; i < set[0]; ++i)
      if (chunk[at + i] == 0) return which + "weight 0 for vertex cell " + std::to_string(vertex_cells[i]) + " (range 1..255)";
    at += set[0];
    for (uint64_t i = 0; i < set[0]; ++i) {
      const uint8_t e = chunk[at + i];
      if ((e & 3) > (e >> 2 & 3) || (e >> 4 & 3) > (e >> 6 & 3))
        return which + "extent " + std::to_string(e) + " of vertex cell " + std::to_string(vertex_cells[i]) + " is empty";
    }
    at += set[0];
  }
  if (left() != 0) return std::to_string(left()) + " bytes after the last record";
  return "";
}

// ---- Sections 9 and 10: keys and base chunks --------------------------------

using Key = std::array<int64_t, 4>;  // qx, qy, qz, t
using Tri = std::array<uint32_t, 3>;

struct LeafBase {
  std::vector<Key> keys;  // sorted: local id = index
  std::vector<Tri> faces;
  std::vector<std::vector<Value>> values;  // v2 section 22: [attribute][local id], per-vertex attributes
  // v2 section 22, domain 1: [attribute][face] the values of the face's
  // corners, in the order of the face's vertices (per-corner attributes).
  std::vector<std::vector<std::array<Value, 3>>> corners;
};

// v2 section 22: one component of a Draco integer attribute value, of any of
// the six integer types the section allows.
int64_t IntegerComponent(const uint8_t* p, draco::DataType type) {
  switch (type) {
    case draco::DT_INT8: { int8_t v; std::memcpy(&v, p, 1); return v; }
    case draco::DT_UINT8: { uint8_t v; std::memcpy(&v, p, 1); return v; }
    case draco::DT_INT16: { int16_t v; std::memcpy(&v, p, 2); return v; }
    case draco::DT_UINT16: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    case draco::DT_INT32: { int32_t v; std::memcpy(&v, p, 4); return v; }
    case draco::DT_UINT32: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    default: Reject("base chunk: attribute of a non-integer data type");
  }
}

// Decodes the base chunk of `node`, returning the bases of its leaves.
std::vector<LeafBase> ReadBase(const uint8_t* p, size_t n, const Hier& h, uint64_t node) {
  Reader r(p, n, "base chunk");
  const uint64_t draco_size = r.size(1, "draco_size");
  const uint8_t* draco_bytes = r.take(draco_size);
  {  // Section 10: the Draco header, up to its face count, before Draco allocates for it.
    Reader d(draco_bytes, draco_size, "Draco header");
    if (std::memcmp(d.take(5), "DRACO", 5) != 0) Reject("base chunk: not a Draco mesh");
    const uint8_t major = d.u8(), minor = d.u8(), geometry = d.u8(), method = d.u8();
    if (major != 2 || minor != 2 || geometry != 1 || method != 1) Reject("base chunk: not a Draco 2.2 Edgebreaker mesh");
    if (d.u16() != 0) Reject("base chunk: Draco header flags not 0");
    d.u8();  // traversal type
    const uint64_t vertices = d.varint(), faces = d.varint();
    if (faces != h.base_faces[node]) Reject("base chunk: Draco face count differs from the hierarchy's");
    if (vertices > 3 * faces) Reject("base chunk: Draco vertex count above 3 per face");
    const uint64_t per_byte = h.version >= 2 ? 32 : 256;  // v2 section 10
    if (faces > per_byte * draco_size) Reject("base chunk: too many faces per Draco byte");
  }
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(draco_bytes), draco_size);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) Reject("base chunk: Draco mesh does not decode");
  const draco::Mesh& mesh = *decoded.value();
  const draco::PointAttribute* pos = mesh.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!pos || pos->num_components() != 3) Reject("base chunk: no position");
  const uint32_t points = mesh.num_points();
  // v2 section 22: after POSITION, one Draco attribute per record, in record
  // order, of the record's Draco type, component count and an integer type.
  const size_t attribute_count = h.attributes.size();
  std::vector<std::vector<Value>> point_values(attribute_count, std::vector<Value>(points, Value{0, 0, 0, 0}));
  if (h.version >= 2) {
    if (mesh.num_attributes() != static_cast<int>(1 + attribute_count))
      Reject("base chunk: the Draco mesh has " + std::to_string(mesh.num_attributes()) + " attributes; the hierarchy says " +
             std::to_string(1 + attribute_count) + " (POSITION and " + std::to_string(attribute_count) + ")");
    if (mesh.attribute(0) != pos) Reject("base chunk: the Draco mesh's first attribute is not POSITION");
    for (size_t a = 0; a < attribute_count; ++a) {
      const Attribute& rec = h.attributes[a];
      const draco::PointAttribute* att = mesh.attribute(static_cast<int>(1 + a));
      // GENERIC for a normal and for a material (v2 section 22).
      const draco::GeometryAttribute::Type want = rec.kind == kColour     ? draco::GeometryAttribute::COLOR
                                                  : rec.kind == kTexCoord ? draco::GeometryAttribute::TEX_COORD
                                                                          : draco::GeometryAttribute::GENERIC;
      if (att->attribute_type() != want) Reject("base chunk: Draco attribute " + std::to_string(1 + a) + " of another type than its record's");
      if (att->num_components() != rec.components)
        Reject("base chunk: Draco attribute " + std::to_string(1 + a) + " with another component count than its record's");
      const draco::DataType type = att->data_type();
      if (type != draco::DT_INT8 && type != draco::DT_UINT8 && type != draco::DT_INT16 && type != draco::DT_UINT16 &&
          type != draco::DT_INT32 && type != draco::DT_UINT32)
        Reject("base chunk: Draco attribute " + std::to_string(1 + a) + " not of an integer data type");
      const size_t width = draco::DataTypeLength(type);
      for (uint32_t i = 0; i < points; ++i) {
        const uint8_t* b = att->GetAddress(att->mapped_index(draco::PointIndex(i)));
        for (int c = 0; c < rec.components; ++c) {
          const int64_t v = IntegerComponent(b + c * width, type);
          if (v < 0 || v > rec.max)
            Reject("base chunk: attribute " + std::to_string(a) + " value outside 0 .. " + std::to_string(rec.max));
          point_values[a][i][c] = v;
        }
      }
    }
  }
  std::vector<Key> key(points);
  const double max_q = std::ldexp(1.0, h.qbits) - 1;
  for (uint32_t i = 0; i < points; ++i) {
    float v[3];
    const draco::AttributeValueIndex at = pos->mapped_index(draco::PointIndex(i));
    if (pos->data_type() == draco::DT_BOOL) {  // section 10: bool components are 0 or 1
      const uint8_t* b = pos->GetAddress(at);
      for (int c = 0; c < 3; ++c) {
        if (b[c] > 1) Reject("base chunk: bool position component neither 0 nor 1");
        v[c] = b[c];
      }
    } else if (!pos->ConvertValue<float, 3>(at, v)) {
      Reject("base chunk: bad position");
    }
    for (int c = 0; c < 3; ++c) {
      if (!(v[c] >= 0 && v[c] <= max_q && v[c] == std::floor(v[c]))) Reject("base chunk: position off the grid");
      key[i][c] = static_cast<int64_t>(v[c]);
    }
    key[i][3] = 0;
  }
  const uint8_t tie_mode = r.u8();
  if (tie_mode > 1) Reject("base chunk: tie_mode above 1");
  if (tie_mode == 1) {
    std::vector<uint32_t> ranks = SymbolStream(r, points);
    for (uint32_t i = 0; i < points; ++i) key[i][3] = ranks[i];
  }
  const uint64_t leaves = h.shape.leaves_under(node);
  std::vector<uint64_t> face_leaf(mesh.num_faces(), 0);
  if (leaves > 1) {
    std::vector<uint32_t> d = SymbolStream(r, mesh.num_faces());
    uint64_t prev = 0;
    for (size_t f = 0; f < d.size(); ++f) {
      if (d[f] >= leaves) Reject("base chunk: face_leaf out of range");
      prev = (prev + d[f]) % leaves;
      face_leaf[f] = prev;
    }
  }
  if (!r.done()) Reject("base chunk: trailing bytes");
  // v2 section 22: a vertex's value; its Draco points (copies) must agree
  // for a per-vertex attribute (a per-corner one may differ: a seam).
  std::vector<std::map<Key, Value>> key_values(attribute_count);
  for (size_t a = 0; a < attribute_count; ++a)
    for (uint32_t i = 0; i < points && !h.attributes[a].per_corner; ++i) {
      auto [it, fresh] = key_values[a].insert({key[i], point_values[a][i]});
      if (!fresh && it->second != point_values[a][i]) Reject("base chunk: two Draco points of one vertex carry different attribute values");
    }
  // Distinct keys of the node; every face as three keys.
  std::vector<Key> all(key);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  if (all.size() != h.base_vertices[node] || mesh.num_faces() != h.base_faces[node])
    Reject("base chunk: counts differ from the hierarchy");
  std::vector<LeafBase> out(leaves);
  std::vector<std::vector<std::array<Key, 3>>> leaf_faces(leaves);
  // v2 section 22, per corner: each corner takes the value of the Draco
  // point that corner of the Draco face names; [leaf][attribute][face].
  std::vector<std::vector<std::vector<std::array<Value, 3>>>> leaf_corners(
      leaves, std::vector<std::vector<std::array<Value, 3>>>(attribute_count));
  for (uint32_t f = 0; f < mesh.num_faces(); ++f) {
    std::array<Key, 3> t;
    std::array<uint32_t, 3> point;
    for (int c = 0; c < 3; ++c) {
      point[c] = mesh.face(draco::FaceIndex(f))[c].value();
      if (point[c] >= points) Reject("base chunk: face names no point");
      t[c] = key[point[c]];
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) Reject("base chunk: face repeats a vertex");
    leaf_faces[face_leaf[f]].push_back(t);
    for (size_t a = 0; a < attribute_count; ++a)
      if (h.attributes[a].per_corner)
        leaf_corners[face_leaf[f]][a].push_back({point_values[a][point[0]], point_values[a][point[1]], point_values[a][point[2]]});
    // v2 section 22: every corner of a face carries the face's material.
    if (h.material_attribute >= 0) {
      const auto& v = point_values[h.material_attribute];
      if (v[point[0]] != v[point[1]] || v[point[1]] != v[point[2]])
        Reject("base chunk: face " + std::to_string(f) + " has corners of different materials");
    }
  }
  // No directed edge (a key followed by a key, cyclically) in two faces.
  std::set<std::pair<Key, Key>> directed;
  for (const auto& faces : leaf_faces)
    for (const auto& t : faces)
      for (int c = 0; c < 3; ++c)
        if (!directed.insert({t[c], t[(c + 1) % 3]}).second) Reject("base chunk: a directed edge in two faces");
  const uint64_t first = h.shape.first_leaf_under(node);
  for (uint64_t l = 0; l < leaves; ++l) {
    for (const auto& t : leaf_faces[l])
      for (const Key& k : t) out[l].keys.push_back(k);
    std::sort(out[l].keys.begin(), out[l].keys.end());
    out[l].keys.erase(std::unique(out[l].keys.begin(), out[l].keys.end()), out[l].keys.end());
    for (const auto& t : leaf_faces[l]) {
      Tri local;
      for (int c = 0; c < 3; ++c)
        local[c] = static_cast<uint32_t>(std::lower_bound(out[l].keys.begin(), out[l].keys.end(), t[c]) - out[l].keys.begin());
      out[l].faces.push_back(local);
    }
    out[l].values.resize(attribute_count);
    for (size_t a = 0; a < attribute_count; ++a)
      if (!h.attributes[a].per_corner)
        for (const Key& k : out[l].keys) out[l].values[a].push_back(key_values[a].at(k));
    out[l].corners = std::move(leaf_corners[l]);
    const Layer& want = h.layers[first + l][0];
    if (out[l].keys.size() != want.vertices || out[l].faces.size() != want.faces)
      Reject("base chunk: a leaf's counts differ from the hierarchy");
  }
  return out;
}

// ---- Sections 11 and 12: layers and the vertex split ------------------------

struct Leaf {
  std::vector<Key> keys;                   // base vertices' keys
  std::vector<std::array<int64_t, 3>> q;   // every vertex's grid position
  std::vector<Tri> faces;
  std::vector<Tri> base_faces;             // the leaf's base, for flag contexts
  // Section 11, Models: fresh for layer 1, then as the previous layer left them.
  struct Models {
    Prob flag[7];
    TreeProbs vl[5];
    SIntProbs wedge[4], tangent, normal;
  } models;
  // v2 section 22: every vertex's value of each per-vertex attribute,
  // [attribute][local id]; every face corner's value of each per-corner
  // attribute, [attribute][face] (faces as in `faces`, corners in their
  // order); and each attribute stream's models, carried from layer to layer
  // like the models above.
  std::vector<std::vector<Value>> values;
  std::vector<std::vector<std::array<Value, 3>>> corners;
  struct AttributeModels {
    SIntProbs component[4];
    Prob seam_any[2], seam[5], side[2], side_which[2];  // per-corner attributes only
  };
  std::vector<AttributeModels> attribute_models;
};

// v2 section 22, "Per-corner values in layer chunks": face phi_i of a split's
// fan as an index into Leaf::faces and the slot of vt in it; the face holds
// vt, r_i and r_(i+1) at slots rot, rot + 1 and rot + 2 (mod 3). Slots keep
// their corner values when a later split renames their vertex, so a slot
// recorded while the geometry stream is decoded names the same corner when
// the attribute stream reaches the split.
struct FanFace {
  uint32_t face;
  int rot;
};

// v2 section 22: what an attribute stream needs of split j: the split
// vertex vs, the new vertex vt, its ring b_0 = vl, b_1 .. b_w = vr (section
// 11, step 7), the ring's Newell normal on grid positions (predictor row 3
// of a normal); for per-corner attributes, the fan phi_0 .. phi_(m-1) and
// the faces S_L (holding vl -> vs) and S_R (holding vs -> vr) with vs's
// slot in them (face -1: the edge is on the leaf's border).
struct SplitRing {
  uint32_t vs, vt;
  std::vector<uint32_t> b;
  int64_t newell[3];
  std::vector<FanFace> fan;
  long left = -1, right = -1;
  int left_slot = 0, right_slot = 0;
};

std::vector<uint32_t> Neighbours(const Leaf& m, uint32_t v) {
  std::vector<uint32_t> out;
  for (const Tri& t : m.faces)
    if (t[0] == v || t[1] == v || t[2] == v)
      for (uint32_t w : t)
        if (w != v) out.push_back(w);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The face (vs, a, b) with a == after, as an index, or -1.
long FaceWhereFollows(const Leaf& m, uint32_t vs, uint32_t after) {
  for (size_t f = 0; f < m.faces.size(); ++f)
    for (int c = 0; c < 3; ++c)
      if (m.faces[f][c] == vs && m.faces[f][(c + 1) % 3] == after) return static_cast<long>(f);
  return -1;
}

// Section 12, steps 1 and 2: the walk of w faces from vl, as the last
// vertices of its faces (b_1 .. b_w, b_w = vr); false if the split fails.
bool Walk(const Leaf& m, uint32_t vs, uint32_t vl, uint64_t w, std::vector<long>* faces, std::vector<uint32_t>* thirds) {
  const uint32_t n = static_cast<uint32_t>(m.q.size());
  faces->clear();
  thirds->clear();
  if (vs >= n || vl >= n || w == 0) return false;
  uint32_t next = vl;
  for (uint64_t i = 0; i < w; ++i) {
    long f = FaceWhereFollows(m, vs, next);
    if (f < 0 || std::find(faces->begin(), faces->end(), f) != faces->end()) return false;
    faces->push_back(f);
    for (int c = 0; c < 3; ++c)
      if (m.faces[f][c] == vs) next = m.faces[f][(c + 2) % 3];
    thirds->push_back(next);
  }
  return next != vl;
}

// Returns the walk's vertices b_1 .. b_w; `wedge` gets the faces f_1 .. f_w.
std::vector<uint32_t> Split(Leaf& m, uint32_t vs, uint32_t vl, uint64_t w, std::vector<long>& wedge) {
  std::vector<uint32_t> thirds;
  if (!Walk(m, vs, vl, w, &wedge, &thirds)) Reject("vsplit: the wedge does not fit");
  const uint32_t vr = thirds.back();
  const uint32_t vt = static_cast<uint32_t>(m.q.size());
  m.q.push_back({0, 0, 0});
  for (long f : wedge)
    for (uint32_t& c : m.faces[f])
      if (c == vs) c = vt;
  m.faces.push_back({vt, vs, vl});
  m.faces.push_back({vs, vt, vr});
  return thirds;
}

// Section 11, step 5: vs's neighbours by decreasing score, then id.
std::vector<uint32_t> RankedNeighbours(const Leaf& m, uint32_t vs, uint64_t w) {
  std::vector<std::pair<int64_t, uint32_t>> scored;
  std::vector<long> faces;
  std::vector<uint32_t> thirds;
  for (uint32_t u : Neighbours(m, vs)) {
    int64_t score = -1;
    if (Walk(m, vs, u, w, &faces, &thirds)) {
      score = 0;
      for (size_t i = 0; i + 1 < thirds.size(); ++i)
        for (int c = 0; c < 3; ++c) score += (m.q[thirds[i]][c] - m.q[vs][c]) * (m.q[thirds[i]][c] - m.q[vs][c]);
    }
    scored.push_back({-score, u});  // ascending -score = descending score, then id
  }
  std::sort(scored.begin(), scored.end());
  std::vector<uint32_t> out;
  for (const auto& su : scored) out.push_back(su.second);
  return out;
}

// Section 11, "Flag context": base border vertices, then face counts.
int FlagContext(const Leaf& m, uint32_t v) {
  if (v < m.keys.size()) {
    std::map<std::pair<uint32_t, uint32_t>, int> edge_faces;
    for (const Tri& t : m.base_faces)
      for (int c = 0; c < 3; ++c) ++edge_faces[std::minmax(t[c], t[(c + 1) % 3])];
    for (const auto& [edge, count] : edge_faces)
      if (count == 1 && (edge.first == v || edge.second == v)) return 0;
  }
  size_t faces = 0;
  for (const Tri& t : m.faces) faces += (t[0] == v || t[1] == v || t[2] == v);
  return faces <= 4 ? 1 : faces == 5 ? 2 : faces == 6 ? 3 : faces == 7 ? 4 : faces == 8 ? 5 : 6;
}

// Section 11: the geometry of one layer (version 1's whole layer chunk; v2
// section 22's geometry stream), recording each split's ring in `rings`.
void DecodeGeometry(const uint8_t* p, size_t n, const Hier& h, Leaf& m, const Layer& want, std::vector<SplitRing>* rings) {
  // Section 11: the hierarchy fixes the split count; at most 160 a byte.
  if (want.vertices <= m.q.size()) Reject("layer chunk: the hierarchy's layer adds no vertices");
  const uint64_t splits = want.vertices - m.q.size();
  if (splits > 160 * (n + 4)) Reject("layer chunk: more than 160 splits per byte (plus 4)");
  // Section 11, step 7: the predictor table, weights of vs, of the vertex
  // across, and of the mean of the others. The row is the data's first two
  // direct bits.
  static const int64_t kWeights[4][3] = {{4, 1, 5}, {5, 5, 0}, {5, 2, 3}, {3, 1, 6}};
  RangeData d(p, n);
  const int64_t* weight = kWeights[d.direct(2)];
  Prob* flag = m.models.flag;
  TreeProbs* vl = m.models.vl;
  SIntProbs* wedge = m.models.wedge;
  SIntProbs& tangent = m.models.tangent;
  SIntProbs& normal = m.models.normal;
  const int64_t max_q = (int64_t(1) << h.qbits) - 1;
  // On an overrun the values are meaningless: report it rather than them.
  auto reject = [&](const std::string& why) { Reject(d.overrun() ? "range-coded data: read beyond its end" : why); };
  while (m.q.size() < want.vertices) {                              // a round
    const uint32_t present = static_cast<uint32_t>(m.q.size());
    std::vector<bool> blocked(present, false);
    for (uint32_t vs = 0; vs < present && m.q.size() < want.vertices; ++vs) {
      if (blocked[vs]) continue;                                    // step 1
      if (!d.bit(flag[FlagContext(m, vs)])) continue;               // step 2
      for (const Tri& t : m.faces)                                  // step 3
        if (t[0] == vs || t[1] == vs || t[2] == vs)
          for (uint32_t w : t)
            if (w < present) blocked[w] = true;
      uint64_t faces = 0;                                           // step 4
      for (const Tri& t : m.faces) faces += (t[0] == vs || t[1] == vs || t[2] == vs);
      if (faces > 32768) reject("layer chunk: split vertex in more than 32768 faces");
      const int wedge_class = faces <= 5 ? 0 : faces == 6 ? 1 : faces == 7 ? 2 : 3;
      const int64_t w = int64_t(faces / 2) + DecodeSInt(d, wedge[wedge_class]);
      if (w < 1 || w > int64_t(faces)) reject("layer chunk: wedge out of range");
      const std::vector<uint32_t> nb = RankedNeighbours(m, vs, static_cast<uint64_t>(w));  // step 5
      int b = 0;
      while ((uint64_t(1) << b) < nb.size()) ++b;
      const uint32_t vl_rank = b <= 4 ? DecodeTree(d, vl[b], b) : d.direct(b);
      if (vl_rank >= nb.size()) reject("layer chunk: vl_rank names no neighbour");
      const uint32_t vl = nb[vl_rank];
      std::vector<long> wedge_faces;
      const std::vector<uint32_t> walk = Split(m, vs, vl, static_cast<uint64_t>(w), wedge_faces);  // step 6
      const uint32_t vt = static_cast<uint32_t>(m.q.size() - 1);
      const uint64_t half = static_cast<uint64_t>(w) / 2;          // step 7
      const uint32_t across = half == 0 ? vl : walk[half - 1];
      std::vector<uint32_t> others{vl};
      for (uint32_t x : walk) others.push_back(x);
      std::sort(others.begin(), others.end());
      others.erase(std::unique(others.begin(), others.end()), others.end());
      others.erase(std::remove(others.begin(), others.end(), vs), others.end());
      int64_t pred[3];
      for (int c = 0; c < 3; ++c) {
        int64_t sum = 0;
        for (uint32_t x : others) sum += m.q[x][c];
        const int64_t n_o = static_cast<int64_t>(others.size());
        const int64_t num = (weight[0] * m.q[vs][c] + weight[1] * m.q[across][c]) * n_o + weight[2] * sum;
        pred[c] = (num + 5 * n_o) / (10 * n_o);
      }
      // The residual in the ring's frame: ring = vs, vl, b_1 .. b_w.
      std::vector<uint32_t> ring{vs, vl};
      for (uint32_t x : walk) ring.push_back(x);
      int64_t N[3] = {0, 0, 0};
      if (ring.size() <= 32768) {
        auto q = [&](size_t i, int c) { return m.q[ring[i % ring.size()]][c] - m.q[ring[0]][c]; };
        for (size_t i = 0; i < ring.size(); ++i) {
          N[0] += (q(i, 1) - q(i + 1, 1)) * (q(i, 2) + q(i + 1, 2));
          N[1] += (q(i, 2) - q(i + 1, 2)) * (q(i, 0) + q(i + 1, 0));
          N[2] += (q(i, 0) - q(i + 1, 0)) * (q(i, 1) + q(i + 1, 1));
        }
      }
      auto floor_div = [](int64_t p, int64_t den) {  // den > 0
        int64_t r = p / den;
        return (p % den != 0 && p < 0) ? r - 1 : r;
      };
      int dom = 0;
      for (int c = 1; c < 3; ++c)
        if ((N[c] < 0 ? -N[c] : N[c]) > (N[dom] < 0 ? -N[dom] : N[dom])) dom = c;
      const int ax = dom == 0 ? 1 : 0, bx = dom == 2 ? 1 : 2;
      int64_t t = 1;
      while ((N[dom] < 0 ? -N[dom] : N[dom]) / t >= (int64_t(1) << 24)) t *= 2;
      const int64_t n_a = floor_div(N[ax], t), n_b = floor_div(N[bx], t);
      int64_t nd = floor_div(N[dom], t);
      int64_t coded[3];
      rings->push_back({vs, vt, {}, {N[0], N[1], N[2]}, {}});
      SplitRing& record = rings->back();
      record.b.assign(ring.begin() + 1, ring.end());
      // v2 section 22, the fan: phi_0 = (vt, vs, vl), the wedge (vt in vs's
      // place), phi_(m-1) = (vs, vt, vr), the last two faces added.
      const uint32_t added = static_cast<uint32_t>(m.faces.size() - 2);
      record.fan.push_back({added, 0});
      for (long f : wedge_faces) {
        int rot = 0;
        while (m.faces[f][rot] != vt) ++rot;
        record.fan.push_back({static_cast<uint32_t>(f), rot});
      }
      record.fan.push_back({added + 1, 1});
      // S_L and S_R: after the split, the only faces with vl -> vs and vs -> vr.
      record.left = FaceWhereFollows(m, vl, vs);
      record.right = FaceWhereFollows(m, vs, walk.back());
      if (record.left >= 0) record.left_slot = (std::find(m.faces[record.left].begin(), m.faces[record.left].end(), vs) - m.faces[record.left].begin());
      if (record.right >= 0) record.right_slot = (std::find(m.faces[record.right].begin(), m.faces[record.right].end(), vs) - m.faces[record.right].begin());
      for (int c = 0; c < 3; ++c) coded[c] = DecodeSInt(d, c < 2 ? tangent : normal);  // c_0, c_1, c_2
      if (m.q[vs][ax] < pred[ax]) coded[0] = -coded[0];  // oriented by where vs lies
      if (m.q[vs][bx] < pred[bx]) coded[1] = -coded[1];
      int64_t h = 0;
      if (nd != 0) {
        int64_t P = n_a * coded[0] + n_b * coded[1];
        if (nd < 0) P = -P, nd = -nd;
        h = floor_div(2 * P + nd, 2 * nd);
      }
      int64_t res[3];
      res[ax] = coded[0];
      res[bx] = coded[1];
      res[dom] = coded[2] - h;
      for (int c = 0; c < 3; ++c) {
        const int64_t v = pred[c] + res[c];
        if (v < 0 || v > max_q) reject("layer chunk: position off the grid");
        m.q[vt][c] = v;
      }
    }
    if (m.q.size() == present) reject("layer chunk: a round with no splits");
    if (d.overrun()) reject("");
  }
  d.end();
  if (m.faces.size() != want.faces) Reject("layer chunk: face count differs from the hierarchy");
}

// v2 section 22: the integer vector of an octahedral normal value (u, v),
// h = max / 2; |x| + |y| + |z| = h.
std::array<int64_t, 3> OctahedralVector(const Value& value, int64_t h) {
  const int64_t a = value[0] - h, b = value[1] - h;
  const int64_t z = h - std::llabs(a) - std::llabs(b);
  if (z >= 0) return {a, b, z};
  return {(a >= 0 ? 1 : -1) * (h - std::llabs(b)), (b >= 0 ? 1 : -1) * (h - std::llabs(a)), z};
}

// v2 section 22: the octahedral mapping of an integer vector to (u, v),
// after scaling it below 2^24: t the smallest power of two with
// |N[k]| / t < 2^24 for every k, each N[k] replaced by floor(N[k] / t).
// (Kept in 128 bits: the vector may be a Newell normal, up to about 2^63.)
Value OctahedralValue(const std::array<__int128, 3>& unscaled, int64_t h) {
  auto abs128 = [](__int128 x) { return x < 0 ? -x : x; };
  auto sgn = [](__int128 x) { return x < 0 ? -1 : 1; };  // sgn(0) = +1
  __int128 t = 1;
  while (abs128(unscaled[0]) / t >= (__int128(1) << 24) || abs128(unscaled[1]) / t >= (__int128(1) << 24) ||
         abs128(unscaled[2]) / t >= (__int128(1) << 24))
    t *= 2;
  auto floor_div = [](__int128 x, __int128 d) { return x >= 0 ? x / d : -((-x + d - 1) / d); };
  const std::array<__int128, 3> n{floor_div(unscaled[0], t), floor_div(unscaled[1], t), floor_div(unscaled[2], t)};
  const __int128 s = abs128(n[0]) + abs128(n[1]) + abs128(n[2]);
  if (s == 0) return {h, h, 0, 0};
  auto round = [&](__int128 p) { return (2 * p + s) / (2 * s); };  // p >= 0: p / s rounded, halves up
  __int128 a, b;
  if (n[2] >= 0) {
    a = sgn(n[0]) * round(abs128(n[0]) * h);
    b = sgn(n[1]) * round(abs128(n[1]) * h);
  } else {
    a = sgn(n[0]) * (h - round(abs128(n[1]) * h));
    b = sgn(n[1]) * (h - round(abs128(n[0]) * h));
  }
  return {static_cast<int64_t>(a + h), static_cast<int64_t>(b + h), 0, 0};
}

// v2 section 22: the prediction of a value from a run of ring positions
// (for a per-vertex attribute, or a per-corner attribute's whole fan: vs,
// b_0 .. b_w): `s` the value of its first position, `o` that of position
// 1 + floor((L - 2) / 2), `others` those of positions 1 .. L - 1 (n of them);
// `newell` is N for a normal's predictor row 3.
Value Predict(const Attribute& rec, int row, const Value& s, const Value& o, const std::vector<Value>& others,
              const std::array<__int128, 3>& newell) {
  static const int64_t kWeights[4][3] = {{4, 1, 5}, {5, 5, 0}, {5, 2, 3}, {3, 1, 6}};
  const int64_t A = kWeights[row][0], B = kWeights[row][1], C = kWeights[row][2];
  const int64_t count = static_cast<int64_t>(others.size());
  const int64_t half = rec.max / 2;
  Value prediction{0, 0, 0, 0};
  if (rec.kind == kNormal) {
    std::array<__int128, 3> N = newell;
    if (row != 3) {
      const auto vs = OctahedralVector(s, half), vo = OctahedralVector(o, half);
      std::array<int64_t, 3> sum{0, 0, 0};
      for (const Value& x : others) {
        const auto vx = OctahedralVector(x, half);
        for (int c = 0; c < 3; ++c) sum[c] += vx[c];
      }
      for (int c = 0; c < 3; ++c) N[c] = (A * vs[c] + B * vo[c]) * count + C * sum[c];
    }
    // "When N = 0, it is vs's value": for a run, its first position's (s).
    return (N[0] == 0 && N[1] == 0 && N[2] == 0) ? s : OctahedralValue(N, half);
  }
  for (int c = 0; c < rec.components; ++c) {
    int64_t sum = 0;
    for (const Value& x : others) sum += x[c];
    prediction[c] = ((A * s[c] + B * o[c]) * count + C * sum + 5 * count) / (10 * count);
  }
  return prediction;
}

// v2 section 22: a value, prediction + sint(component[k]) per component,
// each in 0 .. max.
Value DecodeValue(RangeData& d, const Attribute& rec, const Value& prediction, Leaf::AttributeModels& models) {
  Value value{0, 0, 0, 0};
  for (int c = 0; c < rec.components; ++c) {
    value[c] = prediction[c] + DecodeSInt(d, models.component[c]);
    if (value[c] < 0 || value[c] > rec.max) {
      if (d.overrun()) Reject("read beyond its end");
      Reject("a value outside 0 .. " + std::to_string(rec.max));
    }
  }
  return value;
}

// v2 section 22, "Per-corner values in layer chunks": steps 1 to 6 of one
// split, on the corner values of the faces as the splits before it left
// them (`corners`, [face] -> the values at the face's three slots).
void DecodeCornerSplit(RangeData& d, const Attribute& rec, int row, const SplitRing& split,
                       std::vector<std::array<Value, 3>>& corners, Leaf::AttributeModels& models, const Leaf& m) {
  const size_t fan = split.fan.size();  // m = w + 2
  const size_t w = fan - 2;
  // at(i, 0) = V(phi_i, vt), at(i, 1) = V(phi_i, r_i), at(i, 2) = V(phi_i, r_(i+1)).
  auto at = [&](size_t i, int k) -> Value& {
    const FanFace& f = split.fan[i];
    return corners[f.face][(f.rot + k) % 3];
  };
  std::vector<uint32_t> r{split.vs};  // the ring r_0 = vs, r_i = b_(i-1)
  r.insert(r.end(), split.b.begin(), split.b.end());
  // V(phi_i, vt) before, i = 1 .. w: vs's values in the wedge before the split.
  std::vector<Value> before(fan);
  for (size_t i = 1; i <= w; ++i) before[i] = at(i, 0);
  const Value a_s = before[1], b_s = before[w];
  // Step 1: the rules.
  at(0, 1) = a_s;
  at(fan - 1, 2) = b_s;
  at(0, 2) = at(1, 1);
  at(fan - 1, 1) = at(w, 2);
  // Step 2: seam contexts, from the values before the split.
  std::vector<int> context(fan);
  context[0] = a_s != b_s;
  context[1] = split.left < 0 ? 2 : corners[split.left][split.left_slot] != a_s;
  for (size_t i = 2; i + 2 <= fan; ++i) context[i] = before[i - 1] != before[i];
  context[fan - 1] = split.right < 0 ? 2 : corners[split.right][split.right_slot] != b_s;
  // Step 3: seams.
  const bool some_one = std::find(context.begin(), context.end(), 1) != context.end();
  const bool any = d.bit(models.seam_any[some_one ? 1 : 0]);
  std::vector<size_t> starts;  // the seam edges e_i, in increasing order
  if (any) {
    for (size_t i = 0; i < fan; ++i)
      if (d.bit(models.seam[i == 0 ? 3 + context[0] : context[i]])) starts.push_back(i);
    if (starts.size() < 2) {
      if (d.overrun()) Reject("read beyond its end");
      Reject("a split with " + std::to_string(starts.size()) + " seam edge (a seam needs at least two)");
    }
  }
  // Step 4: groups, each with its run of ring positions and one value.
  const bool whole = !any;
  if (whole) starts = {0};
  for (size_t g = 0; g < starts.size(); ++g) {
    const size_t a = starts[g];
    const size_t faces = whole ? fan : (starts[(g + 1) % starts.size()] + fan - a) % fan;
    const size_t length = whole ? fan : faces + 1;  // L, the run's positions
    std::vector<Value> run;
    for (size_t k = 0; k < length; ++k) {
      const size_t p = (a + k) % fan;
      const bool last = !whole && k + 1 == length;
      run.push_back(p == 1 ? at(1, 1) : p == fan - 1 ? at(w, 2) : last ? at((p + fan - 1) % fan, 2) : at(p, 1));
    }
    std::array<__int128, 3> N{0, 0, 0};
    if (rec.kind == kNormal && row == 3 && fan <= 32768) {
      const auto& t = m.q[split.vt];
      for (size_t k = 0; k < faces; ++k) {
        const auto& p = m.q[r[(a + k) % fan]];
        const auto& q = m.q[r[(a + k + 1) % fan]];
        const int64_t u[3] = {p[0] - t[0], p[1] - t[1], p[2] - t[2]}, v[3] = {q[0] - t[0], q[1] - t[1], q[2] - t[2]};
        N[0] += u[1] * v[2] - u[2] * v[1];
        N[1] += u[2] * v[0] - u[0] * v[2];
        N[2] += u[0] * v[1] - u[1] * v[0];
      }
    }
    const std::vector<Value> others(run.begin() + 1, run.end());
    const Value value = DecodeValue(d, rec, Predict(rec, row, run[0], run[1 + (length - 2) / 2], others, N), models);
    for (size_t k = 0; k < faces; ++k) at((a + k) % fan, 0) = value;
  }
  // Step 5: the sides, vl's corner of phi_0 and vr's of phi_(m-1). The
  // alternatives to D (step 1's value): X, the value across from vs in
  // S_L (vl's slot follows x's) or S_R (vr's slot follows vs's), then Y,
  // vt's own in the face; each only if it differs from those before it.
  for (int side = 0; side < 2; ++side) {
    Value& corner = side == 0 ? at(0, 2) : at(fan - 1, 1);
    const Value D = corner, own = side == 0 ? at(0, 0) : at(fan - 1, 0);
    std::vector<Value> alternatives;
    const int face = side == 0 ? split.left : split.right;
    if (face >= 0) {
      const int slot = side == 0 ? (split.left_slot + 2) % 3 : (split.right_slot + 1) % 3;
      const Value X = corners[face][slot];
      if (X != D) alternatives.push_back(X);
    }
    if (own != D && (alternatives.empty() || own != alternatives[0])) alternatives.push_back(own);
    if (alternatives.empty() || !d.bit(models.side[side])) continue;
    const size_t pick = alternatives.size() == 2 ? d.bit(models.side_which[side]) : 0;
    corner = alternatives[pick];
  }
  // Step 6: undoing the split must give vs back its values in the wedge.
  const Value a2 = at(0, 1), b2 = at(fan - 1, 2);
  size_t J = w;
  for (size_t i = 2; i <= w; ++i)
    if (at(i - 1, 0) != at(i, 0)) {
      J = i;
      break;
    }
  for (size_t i = 1; i <= w; ++i) {
    const Value& restored = (a2 == b2 || i < J) ? a2 : b2;
    if (restored != before[i]) {
      if (d.overrun()) Reject("read beyond its end");
      Reject("undoing a split would not restore vs's value in wedge face " + std::to_string(i) + " of " + std::to_string(w));
    }
  }
  // v2 section 22, materials: after steps 1 to 6 every face of the fan has
  // one material at its three corners.
  if (rec.kind == kMaterial)
    for (size_t i = 0; i < fan; ++i)
      if (at(i, 0) != at(i, 1) || at(i, 1) != at(i, 2)) {
        if (d.overrun()) Reject("read beyond its end");
        Reject("a split leaves face phi_" + std::to_string(i) + " of its fan with corners of different materials");
      }
}

// v2 section 22: one attribute stream of a layer: for each split, in the
// order the geometry stream applied them, a value for its new vertex (per
// vertex) or its fan's corners (per corner).
void DecodeAttributeStream(const uint8_t* p, size_t n, const Attribute& rec, const std::vector<SplitRing>& rings,
                           std::vector<Value>& values, std::vector<std::array<Value, 3>>& corners,
                           Leaf::AttributeModels& models, const Leaf& m) {
  RangeData d(p, n);
  const int row = static_cast<int>(d.direct(2));
  if (rec.per_corner) corners.resize(m.faces.size(), {Value{0, 0, 0, 0}, Value{0, 0, 0, 0}, Value{0, 0, 0, 0}});
  for (const SplitRing& split : rings) {
    if (rec.per_corner) {
      DecodeCornerSplit(d, rec, row, split, corners, models, m);
    } else {
      std::vector<Value> others;
      for (uint32_t x : split.b) others.push_back(values[x]);
      std::array<__int128, 3> N{split.newell[0], split.newell[1], split.newell[2]};
      const uint32_t across = split.b[(split.b.size() - 1) / 2];  // b_floor(w/2)
      values.push_back(DecodeValue(d, rec, Predict(rec, row, values[split.vs], values[across], others, N), models));
    }
    if (d.overrun()) Reject("read beyond its end");
  }
  if (!rec.per_corner && values.size() != m.q.size()) Reject("values and vertices disagree");
  d.end();
}

// Section 11 and v2 section 22: one layer chunk. Without attributes it is
// the geometry alone; with A attributes it is the geometry stream, then one
// attribute stream per record, each but the last preceded by its size.
void ApplyLayer(const uint8_t* p, size_t n, const Hier& h, Leaf& m, const Layer& want) {
  std::vector<SplitRing> rings;
  if (h.attributes.empty()) {
    DecodeGeometry(p, n, h, m, want, &rings);
    return;
  }
  Reader r(p, n, "layer chunk");
  const uint64_t geometry_size = r.size(0, "geometry_size");
  const uint8_t* geometry = r.take(geometry_size);
  std::vector<std::pair<const uint8_t*, size_t>> streams;
  for (size_t a = 0; a + 1 < h.attributes.size(); ++a) {
    const uint64_t size = r.size(0, "attribute stream size");
    streams.push_back({r.take(size), size});
  }
  const size_t rest = r.left();
  streams.push_back({r.take(rest), rest});
  try {
    DecodeGeometry(geometry, geometry_size, h, m, want, &rings);
  } catch (const Rejected& r) {
    Reject("geometry stream: " + r.why);
  }
  if (m.attribute_models.size() != h.attributes.size()) m.attribute_models.resize(h.attributes.size());
  static const char* const kKindNames[] = {"", "normal", "colour", "texture coordinate", "material"};
  for (size_t a = 0; a < h.attributes.size(); ++a) {
    try {
      DecodeAttributeStream(streams[a].first, streams[a].second, h.attributes[a], rings, m.values[a], m.corners[a],
                            m.attribute_models[a], m);
    } catch (const Rejected& r) {
      Reject(std::string(kKindNames[h.attributes[a].kind]) + " stream: " + r.why);
    }
  }
}

// ---- Section 13: canonical hash --------------------------------------------

// v2 section 22, "What values stand for": a value's binary32 components.
std::vector<float> DecodedValue(const Attribute& rec, const Value& q) {
  if (rec.kind == kNormal) {
    const auto v = OctahedralVector(q, rec.max / 2);
    const double x = double(v[0]), y = double(v[1]), z = double(v[2]);
    const double length = std::sqrt(x * x + y * y + z * z);  // squares, then their sum in x, y, z order
    return {static_cast<float>(x / length), static_cast<float>(y / length), static_cast<float>(z / length)};
  }
  std::vector<float> out;
  for (int c = 0; c < rec.components; ++c) {
    if (rec.kind == kColour) {
      out.push_back(static_cast<float>(double(q[c]) / double(rec.max)));
    } else {
      const double scaled = (double(q[c]) * double(rec.range)) / double(rec.max);
      out.push_back(static_cast<float>(scaled + double(rec.origin[c])));
    }
  }
  return out;
}

// Section 13 (v2 amended): each face a record of its leaf, then its material
// (v2 section 23: only in a file with a material table; 0 without a material
// attribute), then per corner its position's binary32 bit patterns followed
// by its attributes' (the material not among them); the
// corners rotated so that their sequence, each corner compared as a whole
// tuple, is lexicographically smallest.
std::string Hash(const Hier& h, const std::vector<Leaf>& leaves, const std::vector<int>& present) {
  using Record = std::vector<uint32_t>;
  std::vector<Record> records;
  auto bits = [](float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
  };
  for (size_t leaf = 0; leaf < leaves.size(); ++leaf) {
    if (present[leaf] < 0) continue;
    const Leaf& m = leaves[leaf];
    for (const Tri& t : m.faces) {
      std::array<std::vector<uint32_t>, 3> c;
      for (int k = 0; k < 3; ++k) {
        for (int a = 0; a < 3; ++a)
          c[k].push_back(bits(static_cast<float>(h.origin[a] + static_cast<double>(m.q[t[k]][a]) * h.step)));
        for (size_t a = 0; a < h.attributes.size(); ++a) {
          if (h.attributes[a].kind == kMaterial) continue;  // the face's, after the leaf
          // A per-corner attribute's value at this corner (face, slot k).
          const Value& value = h.attributes[a].per_corner ? m.corners[a][&t - m.faces.data()][k] : m.values[a][t[k]];
          for (float f : DecodedValue(h.attributes[a], value)) c[k].push_back(bits(f));
        }
      }
      std::array<std::vector<uint32_t>, 3> best = c;
      for (int r = 1; r < 3; ++r) best = std::min(best, {c[r], c[(r + 1) % 3], c[(r + 2) % 3]});
      Record rec{static_cast<uint32_t>(leaf)};
      if (h.material_table)
        rec.push_back(h.material_attribute < 0
                          ? 0u
                          : static_cast<uint32_t>(m.corners[h.material_attribute][&t - m.faces.data()][0][0]));
      for (int k = 0; k < 3; ++k) rec.insert(rec.end(), best[k].begin(), best[k].end());
      records.push_back(rec);
    }
  }
  std::sort(records.begin(), records.end());
  uint64_t x = 0xcbf29ce484222325ull;
  for (const Record& rec : records)
    for (uint32_t word : rec)
      for (int b = 0; b < 4; ++b) x = (x ^ ((word >> (8 * b)) & 0xFF)) * 0x100000001b3ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(x));
  return hex;
}

// ---- Decoding a file (section 13) ------------------------------------------

Bytes ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Reject("cannot open " + path);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The chunks a decoder holds, by (kind, node, layer): in a file, every chunk
// whose bytes match its checksum (a damaged chunk is left out, section 4);
// in a stream, what was received and accepted.
using Chunks = std::map<std::tuple<int, uint64_t, uint64_t>, Bytes>;

struct Source {
  Index index;
  Hier h;
  Chunks chunks;
};

Source Prepare(const Index& index, const uint8_t* hierarchy, size_t length) {
  Source s;
  s.index = index;
  s.h = ReadHierarchy(hierarchy, length, index.version);
  // Section 4: the entries after the first are, in order, the base chunks
  // of the nodes with base faces by node, then the layer chunks: version 1
  // by layer and, within a layer, by leaf node; version 2 (draft revision
  // 10, amended section 4) by leaf node and, within a leaf, by layer.
  std::vector<std::tuple<int, uint64_t, uint64_t>> names;
  uint64_t most_layers = 0;
  // v2 section 4 (revision 9): the visibility chunk, when flags bit 2 says
  // so, comes first, right after the hierarchy (its rank is between 1 and 2).
  if (s.h.visibility) names.push_back({6, 0, 0});
  for (uint64_t node = 0; node < s.h.shape.nodes(); ++node)
    if (s.h.base_faces[node] > 0) names.push_back({2, node, 0});
  if (index.version == 1) {
    for (uint64_t leaf = 0; leaf < s.h.shape.leaves(); ++leaf) most_layers = std::max<uint64_t>(most_layers, s.h.layers[leaf].size() - 1);
    for (uint64_t l = 1; l <= most_layers; ++l)
      for (uint64_t leaf = 0; leaf < s.h.shape.leaves(); ++leaf)
        if (l < s.h.layers[leaf].size()) names.push_back({3, s.h.shape.leaf_node(leaf), l});
  } else {
    // Leaves are numbered in increasing node order (section 6), so by leaf
    // index is by leaf node.
    for (uint64_t leaf = 0; leaf < s.h.shape.leaves(); ++leaf)
      for (uint64_t l = 1; l < s.h.layers[leaf].size(); ++l) names.push_back({3, s.h.shape.leaf_node(leaf), l});
  }
  // v2: the vertex map chunk, after the layer chunks. A decoder that outputs no vertex map need
  // not read it (v2, "Vertex map chunk"); this one does not.
  if (s.h.vertex_map) names.push_back({4, 0, 0});
  // v2 sections 4 and 23: then the image chunks, layer i for image i. They
  // are named and checksummed as any chunk; refdec outputs no textures, so
  // it does not read them (a damaged or unusable image never makes a
  // selection undecodable).
  for (uint64_t i = 0; i < s.h.image_count; ++i) names.push_back({5, 0, i});
  if (names.size() + 1 != s.index.entries.size()) Reject("directory: chunk_count differs from the chunks the hierarchy declares");
  for (size_t i = 0; i < names.size(); ++i)
    std::tie(s.index.entries[i + 1].kind, s.index.entries[i + 1].node, s.index.entries[i + 1].layer) = names[i];
  return s;
}

// Installs the bases `node`'s chunk holds for the selected leaves under it
// that have none yet; false if the chunk is missing or rejected.
bool InstallBases(const Source& s, uint64_t node, const std::vector<int>& selection, std::vector<Leaf>& leaves,
                  std::vector<bool>& has, std::string* why) {
  auto it = s.chunks.find({2, node, 0});
  if (it == s.chunks.end()) {
    *why = "base chunk of node " + std::to_string(node) + " damaged or missing";
    return false;
  }
  std::vector<LeafBase> bases;
  try {
    bases = ReadBase(it->second.data(), it->second.size(), s.h, node);
  } catch (const Rejected& r) {
    *why = r.why + " (node " + std::to_string(node) + ")";
    return false;
  }
  const uint64_t first = s.h.shape.first_leaf_under(node);
  for (uint64_t i = 0; i < bases.size(); ++i) {
    if (selection[first + i] < 0 || has[first + i]) continue;
    Leaf& m = leaves[first + i];
    m.keys = bases[i].keys;
    for (const Key& k : bases[i].keys) m.q.push_back({k[0], k[1], k[2]});
    m.faces = bases[i].faces;
    m.base_faces = bases[i].faces;
    m.values = bases[i].values;
    m.corners = bases[i].corners;
    has[first + i] = true;
  }
  return true;
}

// Section 13: the bases of the selected leaves under `node`. A node all of
// whose leaves are selected gives them its merged base (the SHOULD of
// section 13); a leaf node gives its own. When that chunk is missing or
// rejected, `fallback` takes the bases from the node's children instead
// (and, for a leaf, from an ancestor: DecodeSelection); without it (refdec
// --no-fallback) the leaves under the node are unavailable and the
// selection is rejected. A partly selected node always defers to its
// children.
void TakeBases(const Source& s, uint64_t node, const std::vector<int>& selection, bool fallback, std::vector<Leaf>& leaves,
               std::vector<bool>& has, std::vector<std::string>& why_not) {
  const uint64_t first = s.h.shape.first_leaf_under(node), count = s.h.shape.leaves_under(node);
  uint64_t selected = 0;
  for (uint64_t l = first; l < first + count; ++l) selected += selection[l] >= 0;
  if (selected == 0) return;
  const bool is_leaf = s.h.shape.level_of(node) == s.h.shape.levels;
  if (selected == count || is_leaf) {
    if (s.h.base_faces[node] == 0) return;  // every leaf under it is empty: nothing to read
    std::string why;
    if (InstallBases(s, node, selection, leaves, has, &why)) return;
    if (!fallback) Reject("no base for leaf " + std::to_string(first) + ": " + why);
    if (is_leaf) {  // an ancestor may stand in (DecodeSelection)
      why_not[first] = why;
      return;
    }
  }
  for (uint64_t c = 1; c <= s.h.shape.k; ++c) TakeBases(s, node * s.h.shape.k + c, selection, fallback, leaves, has, why_not);
}

// Builds the selected leaves' bases (TakeBases), then applies their layers.
std::string DecodeSelection(const Source& s, const std::vector<int>& selection, bool fallback) {
  std::vector<Leaf> leaves(s.h.shape.leaves());
  std::vector<bool> has(leaves.size());
  for (uint64_t leaf = 0; leaf < leaves.size(); ++leaf) has[leaf] = s.h.layers[leaf][0].faces == 0;
  std::vector<std::string> why_not(leaves.size());
  TakeBases(s, 0, selection, fallback, leaves, has, why_not);
  // A selected leaf still without a base (its own chunk damaged or missing)
  // takes it from the nearest ancestor whose merged base is intact.
  for (uint64_t leaf = 0; leaf < leaves.size(); ++leaf) {
    if (selection[leaf] < 0 || has[leaf]) continue;
    const std::string why = why_not[leaf].empty() ? "base chunk damaged or missing" : why_not[leaf];
    for (uint64_t node = s.h.shape.leaf_node(leaf); node > 0 && !has[leaf];) {
      node = s.h.shape.parent(node);
      std::string ignored;
      InstallBases(s, node, selection, leaves, has, &ignored);
    }
    if (!has[leaf]) Reject("no base for leaf " + std::to_string(leaf) + ": " + why);
  }
  for (uint64_t leaf = 0; leaf < leaves.size(); ++leaf) {
    for (int l = 1; l <= selection[leaf]; ++l) {
      auto it = s.chunks.find({3, s.h.shape.leaf_node(leaf), static_cast<uint64_t>(l)});
      if (it == s.chunks.end())
        Reject("layer " + std::to_string(l) + " of leaf " + std::to_string(leaf) + " damaged or missing");
      try {
        ApplyLayer(it->second.data(), it->second.size(), s.h, leaves[leaf], s.h.layers[leaf][l]);
      } catch (const Rejected& r) {
        Reject(r.why + " (layer " + std::to_string(l) + " of leaf " + std::to_string(leaf) + ")");
      }
    }
  }
  return Hash(s.h, leaves, selection);
}

// A decimal number of at most 9 digits, or -1.
long long Number(const std::string& t) {
  if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoll(t);
}

std::string DecodeFile(const std::string& path, const std::string& select, bool fallback) {
  Bytes file = ReadFile(path);
  Index index = ReadIndex(file.data(), file.size(), true);
  const Entry& he = index.entries[0];
  if (Crc32c(file.data() + he.offset, he.length) != he.checksum) Reject("hierarchy checksum mismatch");
  Source s = Prepare(index, file.data() + he.offset, he.length);
  for (const Entry& e : s.index.entries) {  // named by the hierarchy
    if (e.kind == 1) continue;
    // Section 4: a damaged chunk is not decoded; what depends on it is unavailable.
    if (Crc32c(file.data() + e.offset, e.length) != e.checksum) continue;
    s.chunks[{e.kind, e.node, e.layer}] = Bytes(file.begin() + e.offset, file.begin() + e.offset + e.length);
  }
  // v2 section 21: the visibility chunk is checked and reported, never a
  // reason to reject (a mesh decoder needs nothing from it).
  if (s.h.visibility) {
    auto it = s.chunks.find({6, 0, 0});
    const std::string why = it == s.chunks.end() ? "checksum mismatch" : CheckVisibility(it->second, s.h);
    if (!why.empty()) std::fprintf(stderr, "refdec: note: visibility chunk unusable (%s); the meshes do not depend on it\n", why.c_str());
  }
  // Section 13, Selections: all, base, or LEAF:LAYERS entries, each leaf
  // (a leaf index) at most once; leaves not named are absent.
  std::vector<int> selection(s.h.shape.leaves(), -1);
  if (select == "all" || select == "base") {
    for (uint64_t l = 0; l < selection.size(); ++l)
      selection[l] = select == "all" ? static_cast<int>(s.h.layers[l].size() - 1) : 0;
  } else {
    size_t at = 0;
    for (;;) {
      size_t comma = select.find(',', at);
      std::string item = select.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      size_t colon = item.find(':');
      if (colon == std::string::npos) Reject("bad selection " + item);
      const long long leaf = Number(item.substr(0, colon)), layers = Number(item.substr(colon + 1));
      if (leaf < 0 || layers < 0 || static_cast<uint64_t>(leaf) >= selection.size()) Reject("bad selection " + item);
      if (selection[leaf] >= 0) Reject("selection names leaf " + std::to_string(leaf) + " twice");
      if (layers >= static_cast<long long>(s.h.layers[leaf].size())) Reject("bad selection " + item);
      selection[leaf] = static_cast<int>(layers);
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
  }
  return DecodeSelection(s, selection, fallback);
}

// ---- Section 16: streams ---------------------------------------------------

std::string DecodeStreams(const std::vector<std::string>& paths) {
  std::unique_ptr<Source> s;
  Bytes header;
  // Packets of types 2 and 3 that came before the stream header, in order,
  // every copy: judged against the directory when the header arrives.
  std::vector<std::pair<std::tuple<int, uint64_t, uint64_t>, Bytes>> early;
  // Keeps a chunk packet if the directory has its chunk with its length and
  // checksum and no copy is held yet; otherwise the packet is refused.
  auto judge = [&](int type, uint64_t node, uint64_t layer, const Bytes& bytes) {
    if (s->chunks.count({type, node, layer})) return;
    for (const Entry& e : s->index.entries)
      if (e.kind == type && e.node == node && e.layer == layer && e.length == bytes.size() &&
          Crc32c(bytes.data(), bytes.size()) == e.checksum)
        s->chunks[{type, node, layer}] = bytes;
  };
  for (const std::string& path : paths) {
    Bytes b = ReadFile(path);
    size_t at = 0;
    while (at < b.size()) {
      // Find a sync; try to read a packet there; on failure move one byte on.
      if (b.size() - at < 2 || b[at] != 'V' || b[at + 1] != 'P') {
        ++at;
        continue;
      }
      int type = 0;
      uint64_t node = 0, layer = 0;
      Bytes bytes;
      try {  // an unreadable packet (bad field, checksum, truncated) is skipped a byte at a time
        Reader r(b.data() + at, b.size() - at, "packet");
        r.take(2);
        type = r.u8();
        node = r.varint(0, 0xFFFFFFFFu, "node");
        layer = r.varint(0, 0xFFFFFFFFu, "layer");
        const uint64_t length = r.varint(0, uint64_t(1) << 32, "length");
        if (type < 1 || type > 3) Reject("packet type");
        const uint8_t* payload = r.take(length);
        const size_t crc_at = r.pos();
        if (Crc32c(b.data() + at, crc_at) != r.u32()) Reject("packet checksum");
        bytes.assign(payload, payload + length);
        at += r.pos();
      } catch (const Rejected&) {
        ++at;
        continue;
      }
      // A packet that checks out but is refused is dropped whole.
      if (type == 1) {
        if (node != 0 || layer != 0) continue;  // errata E3: a stream header names node 0, layer 0
        if (s && bytes == header) continue;   // a repeat
        std::unique_ptr<Source> opened;
        try {
          Index index = ReadIndex(bytes.data(), bytes.size(), false);
          const Entry& he = index.entries[0];
          if (he.offset + he.length != bytes.size()) Reject("header packet does not end with the hierarchy");
          if (Crc32c(bytes.data() + he.offset, he.length) != he.checksum) Reject("hierarchy checksum mismatch");
          opened = std::make_unique<Source>(Prepare(index, bytes.data() + he.offset, he.length));
        } catch (const Rejected&) {
          continue;  // refused, before or after the accepted one (errata E3, E13); a later header may still come
        }
        // Errata E3: another file's header (one that would be accepted) rejects the whole stream set.
        if (s) Reject("stream header from a different file");
        s = std::move(opened);
        header = bytes;
        for (const auto& [key, value] : early) judge(std::get<0>(key), std::get<1>(key), std::get<2>(key), value);
        early.clear();
      } else if (s) {
        judge(type, node, layer, bytes);
      } else {
        early.push_back({{type, node, layer}, bytes});
      }
    }
  }
  if (!s) Reject("no stream header packet");
  // What was received: a leaf with a base from any chunk, at its contiguous layers.
  std::vector<int> selection(s->h.shape.leaves(), -1);
  for (uint64_t leaf = 0; leaf < selection.size(); ++leaf) {
    bool base = s->h.layers[leaf][0].faces == 0;
    for (uint64_t node = s->h.shape.leaf_node(leaf);; node = s->h.shape.parent(node)) {
      base = base || s->chunks.count({2, node, 0});
      if (node == 0) break;
    }
    if (!base) continue;
    int layers = 0;
    while (layers + 1 < static_cast<int>(s->h.layers[leaf].size()) &&
           s->chunks.count({3, s->h.shape.leaf_node(leaf), static_cast<uint64_t>(layers + 1)}))
      ++layers;
    selection[leaf] = layers;
  }
  return DecodeSelection(*s, selection, true);
}

bool EndsWith(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  // --no-fallback: a leaf's base comes from the merged base of the highest
  // node all of whose leaves are selected, and nowhere else (files only).
  const bool fallback = args.empty() || args[0] != "--no-fallback";
  if (!fallback) args.erase(args.begin());
  if (args.empty()) {
    std::fprintf(stderr, "usage: refdec [--no-fallback] FILE.vdpm [all|base|LEAF:LAYERS,...] | refdec STREAM.vdps...\n");
    return 2;
  }
  try {
    std::string hash = EndsWith(args[0], ".vdps") ? DecodeStreams(args)
                                                  : DecodeFile(args[0], args.size() > 1 ? args[1] : "all", fallback);
    std::printf("%s\n", hash.c_str());
    return 0;
  } catch (const Rejected& r) {
    std::fprintf(stderr, "refdec: %s\n", r.why.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "refdec: %s\n", e.what());
    return 1;
  }
}
