#include "codec/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace vdpm {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Appends polygon `poly` as a fan of triangles after checking its indices.
Status AddPolygon(const std::vector<int64_t>& poly, size_t vertex_count, Mesh* mesh, const std::string& where) {
  if (poly.size() < 3) return Status::Error(where + ": face with " + std::to_string(poly.size()) + " vertices");
  for (int64_t i : poly)
    if (i < 0 || static_cast<uint64_t>(i) >= vertex_count)
      return Status::Error(where + ": vertex index " + std::to_string(i) + " out of range (" +
                           std::to_string(vertex_count) + " vertices)");
  for (size_t k = 1; k + 1 < poly.size(); ++k)
    mesh->triangles.push_back({static_cast<uint32_t>(poly[0]), static_cast<uint32_t>(poly[k]),
                               static_cast<uint32_t>(poly[k + 1])});
  return Status();
}

Status CheckFinite(const Vec3& p, const std::string& where) {
  for (double c : p)
    if (!std::isfinite(c)) return Status::Error(where + ": coordinate is NaN or infinite");
  return Status();
}

// Whitespace tokenizer over a text file that skips '#' comments (OFF).
class Tokens {
 public:
  explicit Tokens(const std::string& text) : text_(text) {}
  bool Next(std::string* token) {
    for (;;) {
      while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
        if (text_[pos_] == '\n') ++line_;
        ++pos_;
      }
      if (pos_ < text_.size() && text_[pos_] == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        continue;
      }
      break;
    }
    if (pos_ >= text_.size()) return false;
    size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    *token = text_.substr(start, pos_ - start);
    return true;
  }
  // Skips the rest of the current line.
  void SkipLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  int line() const { return line_; }
  std::string where() const { return "line " + std::to_string(line_); }

 private:
  const std::string& text_;
  size_t pos_ = 0;
  int line_ = 1;
};

bool ParseInt(const std::string& s, int64_t* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return *end == '\0';
}

}  // namespace

StatusOr<Mesh> ReadMeshFile(const std::string& path) {
  auto bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  std::string data(bytes->begin(), bytes->end());
  std::string ext = Lower(path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.')));
  StatusOr<Mesh> mesh = Status::Error("");
  if (ext == ".obj") mesh = ParseObj(data);
  else if (ext == ".off") mesh = ParseOff(data);
  else if (ext == ".ply") mesh = ParsePly(data);
  else if (ext == ".stl") mesh = ParseStl(data);
  else return Status::Error(path + ": unknown mesh format '" + ext + "' (expected .obj, .off, .ply or .stl)");
  if (!mesh.ok()) return mesh.status().Context(path);
  return mesh;
}

StatusOr<Mesh> ParseObj(const std::string& text) {
  Mesh mesh;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::vector<int64_t> poly;
  while (std::getline(in, line)) {
    ++line_number;
    std::string where = "line " + std::to_string(line_number);
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      Vec3 p;
      std::string t[3];
      if (!(ls >> t[0] >> t[1] >> t[2]) || !ParseDouble(t[0], &p[0]) || !ParseDouble(t[1], &p[1]) ||
          !ParseDouble(t[2], &p[2]))
        return Status::Error(where + ": malformed vertex");
      VDPM_RETURN_IF_ERROR(CheckFinite(p, where));
      mesh.positions.push_back(p);
    } else if (tag == "f") {
      poly.clear();
      std::string ref;
      while (ls >> ref) {
        int64_t i;
        if (!ParseInt(ref.substr(0, ref.find('/')), &i) || i == 0)
          return Status::Error(where + ": malformed face index '" + ref + "'");
        // OBJ indices are 1-based; negative ones count back from the last vertex.
        poly.push_back(i > 0 ? i - 1 : static_cast<int64_t>(mesh.positions.size()) + i);
      }
      VDPM_RETURN_IF_ERROR(AddPolygon(poly, mesh.positions.size(), &mesh, where));
    }
    // Other statements (vt, vn, g, o, s, usemtl, ...) carry nothing the codec keeps.
  }
  return mesh;
}

StatusOr<Mesh> ParseOff(const std::string& text) {
  Tokens tok(text);
  std::string t;
  if (!tok.Next(&t)) return Status::Error("empty OFF file");
  // Header: "OFF", optionally glued to the counts' first token; NOFF/COFF... carry extras we skip.
  std::string header = t;
  if (header.size() < 3 || header.substr(header.size() - 3) != "OFF") return Status::Error("missing OFF header");
  int64_t nv, nf, ne;
  std::string a, b, c;
  if (!tok.Next(&a) || !tok.Next(&b) || !tok.Next(&c) || !ParseInt(a, &nv) || !ParseInt(b, &nf) || !ParseInt(c, &ne) ||
      nv < 0 || nf < 0)
    return Status::Error(tok.where() + ": malformed OFF counts");
  // Each vertex needs at least 6 bytes of text and each face at least 8: bound
  // the counts by the file size before allocating.
  if (static_cast<uint64_t>(nv) > text.size() / 6 || static_cast<uint64_t>(nf) > text.size() / 8)
    return Status::Error("OFF header claims " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                         " faces, more than the file can hold");
  bool has_color = header.find('C') != std::string::npos;
  bool has_normal = header.find('N') != std::string::npos;
  Mesh mesh;
  mesh.positions.reserve(nv);
  for (int64_t i = 0; i < nv; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      if (!tok.Next(&t) || !ParseDouble(t, &p[k])) return Status::Error(tok.where() + ": malformed vertex " + std::to_string(i));
    }
    VDPM_RETURN_IF_ERROR(CheckFinite(p, tok.where()));
    mesh.positions.push_back(p);
    if (has_color || has_normal) tok.SkipLine();
  }
  std::vector<int64_t> poly;
  for (int64_t f = 0; f < nf; ++f) {
    int64_t n;
    if (!tok.Next(&t) || !ParseInt(t, &n) || n < 0 || n > 1000000)
      return Status::Error(tok.where() + ": malformed face " + std::to_string(f));
    poly.assign(n, 0);
    for (int64_t k = 0; k < n; ++k)
      if (!tok.Next(&t) || !ParseInt(t, &poly[k])) return Status::Error(tok.where() + ": malformed face " + std::to_string(f));
    VDPM_RETURN_IF_ERROR(AddPolygon(poly, mesh.positions.size(), &mesh, tok.where()));
    tok.SkipLine();  // optional per-face colour
  }
  return mesh;
}

namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64, kInvalid };

PlyType PlyTypeFromName(const std::string& n) {
  if (n == "char" || n == "int8") return PlyType::kInt8;
  if (n == "uchar" || n == "uint8") return PlyType::kUint8;
  if (n == "short" || n == "int16") return PlyType::kInt16;
  if (n == "ushort" || n == "uint16") return PlyType::kUint16;
  if (n == "int" || n == "int32") return PlyType::kInt32;
  if (n == "uint" || n == "uint32") return PlyType::kUint32;
  if (n == "float" || n == "float32") return PlyType::kFloat32;
  if (n == "double" || n == "float64") return PlyType::kFloat64;
  return PlyType::kInvalid;
}

size_t PlyTypeSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8: case PlyType::kUint8: return 1;
    case PlyType::kInt16: case PlyType::kUint16: return 2;
    case PlyType::kInt32: case PlyType::kUint32: case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
    default: return 0;
  }
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kInvalid;
  bool is_list = false;
  PlyType count_type = PlyType::kInvalid;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads one PLY scalar from ASCII tokens or binary bytes.
class PlyValueReader {
 public:
  PlyValueReader(const std::string& bytes, size_t pos, int format) : bytes_(bytes), pos_(pos), format_(format) {}
  bool Read(PlyType type, double* out) {
    if (format_ == 0) {
      while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
      size_t start = pos_;
      while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
      return start < pos_ && ParseDouble(bytes_.substr(start, pos_ - start), out);
    }
    size_t n = PlyTypeSize(type);
    if (bytes_.size() - pos_ < n) return false;
    uint8_t b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    if (format_ == 2) std::reverse(b, b + n);  // big endian
    switch (type) {
      case PlyType::kInt8: *out = static_cast<int8_t>(b[0]); break;
      case PlyType::kUint8: *out = b[0]; break;
      case PlyType::kInt16: { int16_t v; std::memcpy(&v, b, 2); *out = v; break; }
      case PlyType::kUint16: { uint16_t v; std::memcpy(&v, b, 2); *out = v; break; }
      case PlyType::kInt32: { int32_t v; std::memcpy(&v, b, 4); *out = v; break; }
      case PlyType::kUint32: { uint32_t v; std::memcpy(&v, b, 4); *out = v; break; }
      case PlyType::kFloat32: { float v; std::memcpy(&v, b, 4); *out = v; break; }
      case PlyType::kFloat64: { double v; std::memcpy(&v, b, 8); *out = v; break; }
      default: return false;
    }
    return true;
  }

 private:
  const std::string& bytes_;
  size_t pos_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
};

}  // namespace

StatusOr<Mesh> ParsePly(const std::string& bytes) {
  if (bytes.compare(0, 3, "ply") != 0) return Status::Error("missing 'ply' magic");
  size_t header_end = bytes.find("end_header");
  if (header_end == std::string::npos) return Status::Error("PLY header has no end_header");
  size_t body = bytes.find('\n', header_end);
  if (body == std::string::npos) return Status::Error("PLY header has no end_header line end");
  ++body;
  std::istringstream header(bytes.substr(0, header_end));
  std::string line;
  int format = -1;
  std::vector<PlyElement> elements;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string f;
      ls >> f;
      format = f == "ascii" ? 0 : f == "binary_little_endian" ? 1 : f == "binary_big_endian" ? 2 : -1;
      if (format < 0) return Status::Error("unknown PLY format '" + f + "'");
    } else if (word == "element") {
      PlyElement e;
      long long count = -1;
      if (!(ls >> e.name >> count) || count < 0) return Status::Error("malformed PLY element line");
      e.count = static_cast<uint64_t>(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) return Status::Error("PLY property before any element");
      PlyProperty p;
      std::string type;
      ls >> type;
      if (type == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        p.is_list = true;
        p.count_type = PlyTypeFromName(ct);
        p.type = PlyTypeFromName(it);
        if (p.count_type == PlyType::kInvalid || p.count_type == PlyType::kFloat32 || p.count_type == PlyType::kFloat64)
          return Status::Error("bad PLY list count type '" + ct + "'");
      } else {
        p.type = PlyTypeFromName(type);
        ls >> p.name;
      }
      if (p.type == PlyType::kInvalid) return Status::Error("unknown PLY property type in '" + line + "'");
      elements.back().properties.push_back(p);
    }
  }
  if (format < 0) return Status::Error("PLY header has no format line");
  // Every element record takes at least one byte: bound counts by file size.
  size_t body_size = bytes.size() - body;
  for (const PlyElement& e : elements)
    if (e.count > body_size)
      return Status::Error("PLY header claims " + std::to_string(e.count) + " " + e.name +
                           " records, more than the file can hold");

  Mesh mesh;
  PlyValueReader reader(bytes, body, format);
  std::vector<int64_t> poly;
  for (const PlyElement& e : elements) {
    bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1};
    int list = -1;
    for (size_t i = 0; i < e.properties.size(); ++i) {
      const std::string& n = e.properties[i].name;
      if (n == "x") xyz[0] = static_cast<int>(i);
      if (n == "y") xyz[1] = static_cast<int>(i);
      if (n == "z") xyz[2] = static_cast<int>(i);
      if (e.properties[i].is_list && (n == "vertex_indices" || n == "vertex_index")) list = static_cast<int>(i);
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)) return Status::Error("PLY vertex element lacks x, y or z");
    if (is_face && list < 0) return Status::Error("PLY face element lacks vertex_indices");
    if (is_vertex) mesh.positions.reserve(e.count);
    for (uint64_t r = 0; r < e.count; ++r) {
      Vec3 p{0, 0, 0};
      std::string where = "PLY " + e.name + " " + std::to_string(r);
      for (size_t i = 0; i < e.properties.size(); ++i) {
        const PlyProperty& prop = e.properties[i];
        double v;
        if (prop.is_list) {
          double count;
          if (!reader.Read(prop.count_type, &count) || count < 0 || count > 1000000)
            return Status::Error(where + ": malformed list");
          if (static_cast<int>(i) == list) poly.assign(static_cast<size_t>(count), 0);
          for (size_t k = 0; k < static_cast<size_t>(count); ++k) {
            if (!reader.Read(prop.type, &v)) return Status::Error(where + ": truncated");
            if (static_cast<int>(i) == list) poly[k] = static_cast<int64_t>(v);
          }
        } else {
          if (!reader.Read(prop.type, &v)) return Status::Error(where + ": truncated");
          for (int k = 0; k < 3; ++k)
            if (static_cast<int>(i) == xyz[k]) p[k] = v;
        }
      }
      if (is_vertex) {
        VDPM_RETURN_IF_ERROR(CheckFinite(p, where));
        mesh.positions.push_back(p);
      }
      if (is_face) VDPM_RETURN_IF_ERROR(AddPolygon(poly, mesh.positions.size(), &mesh, where));
    }
  }
  return mesh;
}

StatusOr<Mesh> ParseStl(const std::string& bytes) {
  // Binary STL: 80-byte header, uint32 count, 50 bytes per triangle. A file
  // whose size matches that layout is binary even if it starts with "solid".
  if (bytes.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * n) {
      Mesh mesh;
      mesh.positions.reserve(3ull * n);
      for (uint32_t t = 0; t < n; ++t) {
        const char* rec = bytes.data() + 84 + 50ull * t + 12;  // skip the normal
        for (int c = 0; c < 3; ++c) {
          float xyz[3];
          std::memcpy(xyz, rec + 12 * c, 12);
          Vec3 p{xyz[0], xyz[1], xyz[2]};
          VDPM_RETURN_IF_ERROR(CheckFinite(p, "triangle " + std::to_string(t)));
          mesh.positions.push_back(p);
        }
        mesh.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
      }
      return mesh;
    }
  }
  if (bytes.compare(0, 5, "solid") != 0)
    return Status::Error("neither ASCII STL (no 'solid') nor binary STL (size does not match the triangle count)");
  Mesh mesh;
  Tokens tok(bytes);
  std::string t;
  size_t corners = 0;
  while (tok.Next(&t)) {
    if (t == "vertex") {
      Vec3 p;
      std::string c[3];
      if (!tok.Next(&c[0]) || !tok.Next(&c[1]) || !tok.Next(&c[2]) || !ParseDouble(c[0], &p[0]) ||
          !ParseDouble(c[1], &p[1]) || !ParseDouble(c[2], &p[2]))
        return Status::Error(tok.where() + ": malformed vertex");
      VDPM_RETURN_IF_ERROR(CheckFinite(p, tok.where()));
      mesh.positions.push_back(p);
      ++corners;
    } else if (t == "endfacet") {
      if (corners != 3) return Status::Error(tok.where() + ": facet with " + std::to_string(corners) + " vertices");
      uint32_t b = static_cast<uint32_t>(mesh.positions.size() - 3);
      mesh.triangles.push_back({b, b + 1, b + 2});
      corners = 0;
    }
  }
  return mesh;
}

Status WriteMeshFile(const std::string& path, const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                     const std::vector<uint32_t>& face_leaf) {
  std::string ext = Lower(path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.')));
  size_t nv = positions.size() / 3, nf = indices.size() / 3;
  std::string out;
  if (ext == ".ply") {
    out = "ply\nformat binary_little_endian 1.0\ncomment written by vdpm\nelement vertex " + std::to_string(nv) +
          "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(nf) +
          "\nproperty list uchar int vertex_indices\nproperty int leaf\nend_header\n";
    out.append(reinterpret_cast<const char*>(positions.data()), positions.size() * sizeof(float));
    for (size_t f = 0; f < nf; ++f) {
      out.push_back(3);
      out.append(reinterpret_cast<const char*>(&indices[3 * f]), 12);
      int32_t leaf = static_cast<int32_t>(face_leaf[f]);
      out.append(reinterpret_cast<const char*>(&leaf), 4);
    }
  } else if (ext == ".obj") {
    std::ostringstream s;
    s.precision(9);
    s << "# written by vdpm\n";
    for (size_t v = 0; v < nv; ++v) s << "v " << positions[3 * v] << ' ' << positions[3 * v + 1] << ' ' << positions[3 * v + 2] << '\n';
    std::vector<size_t> order(nf);
    for (size_t f = 0; f < nf; ++f) order[f] = f;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return face_leaf[a] < face_leaf[b]; });
    int64_t group = -1;
    for (size_t f : order) {
      if (face_leaf[f] != group) {
        group = face_leaf[f];
        s << "g leaf_" << group << '\n';
      }
      s << "f " << indices[3 * f] + 1 << ' ' << indices[3 * f + 1] + 1 << ' ' << indices[3 * f + 2] + 1 << '\n';
    }
    out = s.str();
  } else {
    return Status::Error(path + ": unknown output format '" + ext + "' (expected .ply or .obj)");
  }
  return WriteOutputFile(path, std::vector<uint8_t>(out.begin(), out.end()));
}

}  // namespace vdpm
