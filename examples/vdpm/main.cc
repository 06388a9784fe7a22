// vdpm: encode meshes to .vdpm, decode them (any leaves, any layers), and
// report where the bytes go. Errors: one line on stderr, exit status 1, and
// no output file left behind (outputs: codec/io/file_io.h).
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <tuple>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "draco/core/draco_version.h"

#include "codec/decoding/canonical.h"
#include "codec/decoding/decoder.h"
#include "codec/coding/encoder.h"
#include "codec/io/file_io.h"
#include "codec/decoding/inspect.h"
#include "codec/io/mesh_io.h"
#include "codec/view/selection.h"
#include "codec/view/server.h"
#include "codec/decoding/stream_decoder.h"

namespace {

const char kUsage[] =
    "usage:\n"
    "  vdpm encode INPUT -o OUT.vdpm [--k K] [--levels L] [--qbits B] [--layers R] [--threads N] [--format V]\n"
    "              [--vertex-map] [--qnormal N] [--qcolor N] [--qtex N] [--no-attributes | --per-vertex-attributes]\n"
    "      INPUT: .obj .off .ply .stl .gltf .glb; defaults K=2, L=3, B=12, R=8 (layers per leaf, at most)\n"
    "      format 2 keeps normals, colours and texture coordinates, quantized at --qnormal 10 (octahedral),\n"
    "      --qcolor 8, --qtex 12 bits, per corner where a vertex has several values (texture seams, hard\n"
    "      edges), else per vertex; --per-vertex-attributes keeps one value a vertex (its first corner's);\n"
    "      and materials (a material table with PNG/JPEG base colour textures, and each face's material);\n"
    "      what it cannot keep is named in a warning on stderr; --no-attributes and format 1 code positions only\n"
    "      --format: 2 (the default) or 1 (for decoders that read only version 1); both are released\n"
    "      --vertex-map: add a chunk naming the input vertex of every decoded vertex (format 2)\n"
    "  vdpm decode IN.vdpm -o OUT.ply|OUT.obj|OUT.glb [--select all|base|LEAF:LAYERS,...] [--hash] [--threads N] [--no-fallback]\n"
    "              [--vertex-map MAP.txt] [--no-attributes | --attributes normals,colours,texcoords,materials]\n"
    "      --vertex-map: write the input vertex index of each output vertex, one per line (files encoded with it)\n"
    "      --no-attributes: skip the file's attribute streams (positions only, faster); --attributes: decode only\n"
    "      those listed\n"
    "      --no-fallback: a damaged merged base fails its leaves instead of giving way to its descendants' chunks\n"
    "      --threads: 0 (the default) uses every core; the output never depends on it\n"
    "  vdpm info IN.vdpm [--json]\n"
    "  vdpm plan IN.vdpm VIEW [--from X,Y,Z] [--no-merge] [--json]\n"
    "  vdpm stream IN.vdpm VIEW [--mode static|dynamic] [--have PREVIOUS.vdps]... [--no-merge] -o OUT.vdps\n"
    "  vdpm decode S1.vdps [S2.vdps ...] -o OUT.ply|OUT.obj|OUT.glb [--hash]   ('-' reads standard input)\n"
    "      --hash prints the canonical hash of the decoded mesh (spec section 13); -o is then optional\n"
    "      VIEW: --view X,Y,Z (direction toward the viewer) | --eye X,Y,Z (camera position)\n"
    "            [--fov DEG --viewport WxH --pixel-error P --target X,Y,Z] [--decision vertices|hierarchy]\n"
    "            [--visible-full] [--thesis | --theta-over visible|all --resolution layers|splits]\n"
    "      decode of streams exits 3 when packets were rejected or leaves could not be decoded (the rest is written)\n"
    "  -o: a new or regular file is replaced only when complete; a device or FIFO (/dev/stdout, a pipe) is\n"
    "      written directly; a directory, symbolic link, other special file or an input file is refused\n"
    "  vdpm --help | --version\n";

// Messages quote what files hold (material names, paths): vdpm::Printable.
int Fail(const std::string& message) {
  std::fprintf(stderr, "vdpm: %s\n", vdpm::Printable(message).c_str());
  return 1;
}

// Where a command prints its summary line: standard output, unless the
// output file is standard output (-o /dev/stdout).
std::FILE* SummaryTo(const std::string& out) { return !out.empty() && vdpm::IsStandardOutput(out) ? stderr : stdout; }

// Parsed command line: one positional input, and flags with or without values.
struct Args {
  std::string input;
  std::vector<std::string> inputs;  // every positional argument, input first
  std::map<std::string, std::string> flags;
  std::vector<std::string> have;  // every --have value
};

bool ParseArgs(int argc, char** argv, const std::map<std::string, bool>& known, Args* args, std::string* error,
               bool multiple_inputs = false) {
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'))) {
      auto it = known.find(a);
      if (it == known.end()) {
        *error = "unknown option " + a;
        return false;
      }
      if (it->second) {
        if (i + 1 >= argc) {
          *error = a + " needs a value";
          return false;
        }
        args->flags[a] = argv[++i];
        if (a == "--have") args->have.push_back(argv[i]);
      } else {
        args->flags[a] = "";
      }
    } else if (args->input.empty() || multiple_inputs) {
      if (args->input.empty()) args->input = a;
      args->inputs.push_back(a);
    } else {
      *error = "unexpected argument " + a;
      return false;
    }
  }
  if (args->input.empty()) {
    *error = "no input file given";
    return false;
  }
  return true;
}

bool ParseCount(const std::string& flag, const std::string& value, long lo, long hi, long* out, std::string* error) {
  char* end = nullptr;
  long v = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || v < lo || v > hi) {
    *error = flag + " must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + ", not '" + value + "'";
    return false;
  }
  *out = v;
  return true;
}

// --threads N: 0 (every core) unless given.
bool ParseThreads(Args& args, unsigned* threads, std::string* error) {
  if (!args.flags.count("--threads")) return true;
  long v;
  if (!ParseCount("--threads", args.flags["--threads"], 0, 1024, &v, error)) return false;
  *threads = static_cast<unsigned>(v);
  return true;
}

int Encode(int argc, char** argv) {
  Args args;
  std::string error;
  if (!ParseArgs(argc, argv,
                 {{"-o", true}, {"--k", true}, {"--levels", true}, {"--qbits", true}, {"--layers", true}, {"--threads", true},
                  {"--format", true}, {"--vertex-map", false}, {"--qnormal", true}, {"--qcolor", true}, {"--qtex", true},
                  {"--no-attributes", false}, {"--per-vertex-attributes", false}},
                 &args, &error))
    return Fail(error);
  if (!args.flags.count("-o")) return Fail("encode needs -o OUT.vdpm");
  if (args.flags.count("--no-attributes") && args.flags.count("--per-vertex-attributes"))
    return Fail("--no-attributes and --per-vertex-attributes exclude each other");
  vdpm::EncodeOptions options;
  long v;
  if (args.flags.count("--k")) {
    if (!ParseCount("--k", args.flags["--k"], 1, vdpm::kMaxK, &v, &error)) return Fail(error);
    options.k = static_cast<uint32_t>(v);
  }
  if (args.flags.count("--levels")) {
    if (!ParseCount("--levels", args.flags["--levels"], 0, 64, &v, &error)) return Fail(error);
    options.levels = static_cast<uint32_t>(v);
  }
  if (args.flags.count("--qbits")) {
    if (!ParseCount("--qbits", args.flags["--qbits"], vdpm::kMinQbits, vdpm::kMaxQbits, &v, &error)) return Fail(error);
    options.qbits = static_cast<int>(v);
  }
  if (args.flags.count("--layers")) {
    if (!ParseCount("--layers", args.flags["--layers"], 1, vdpm::kMaxLayers, &v, &error)) return Fail(error);
    options.max_layers = static_cast<uint32_t>(v);
  }
  if (args.flags.count("--format")) {
    if (!ParseCount("--format", args.flags["--format"], vdpm::kOldestFormatVersion, vdpm::kLatestFormatVersion, &v, &error))
      return Fail(error);
    options.format_version = static_cast<uint16_t>(v);
  }
  options.vertex_map = args.flags.count("--vertex-map") > 0;
  for (auto [flag, bits, lowest] : {std::tuple{"--qnormal", &options.attributes.normal_bits, 2},
                                    std::tuple{"--qcolor", &options.attributes.color_bits, 1},
                                    std::tuple{"--qtex", &options.attributes.texcoord_bits, 1}})
    if (args.flags.count(flag)) {
      if (!ParseCount(flag, args.flags[flag], lowest, vdpm::kMaxAttributeBits, &v, &error)) return Fail(error);
      *bits = static_cast<int>(v);
    }
  options.attributes.keep = !args.flags.count("--no-attributes");
  options.attributes.per_corner = !args.flags.count("--per-vertex-attributes");
  if (!ParseThreads(args, &options.threads, &error)) return Fail(error);
  vdpm::Status valid = vdpm::ValidateOptions(options);
  if (!valid.ok()) return Fail(valid.message());
  const std::string out = args.flags["-o"];
  vdpm::Status writable = vdpm::CheckOutputPath(out, {args.input});
  if (!writable.ok()) return Fail(writable.message());
  vdpm::ReadReport read_report;
  auto mesh = vdpm::ReadMeshFile(args.input, &read_report);
  if (!mesh.ok()) return Fail(mesh.status().message());
  vdpm::EncodeReport report;
  auto bytes = vdpm::EncodeMesh(mesh.value(), options, &report);
  if (!bytes.ok()) return Fail(args.input + ": " + bytes.status().message());
  // Printed once the encode succeeded, so that an error stays one line.
  for (const std::string& n : read_report.notes) std::fprintf(stderr, "vdpm: note: %s: %s\n", args.input.c_str(), vdpm::Printable(n).c_str());
  for (const std::string& w : read_report.warnings) std::fprintf(stderr, "vdpm: warning: %s: %s\n", args.input.c_str(), vdpm::Printable(w).c_str());
  if (options.format_version < 2 || !options.attributes.keep)
    for (const std::string& a : vdpm::AttributeNames(mesh.value()))
      std::fprintf(stderr, "vdpm: warning: %s: %s dropped: %s\n", args.input.c_str(), a.c_str(),
                   options.format_version < 2 ? "format 1 codes positions and faces only" : "--no-attributes");
  for (const std::string& w : report.warnings) std::fprintf(stderr, "vdpm: warning: %s: %s\n", args.input.c_str(), vdpm::Printable(w).c_str());
  vdpm::Status written = vdpm::WriteOutputFile(out, bytes.value());
  if (!written.ok()) return Fail(written.message());
  std::fprintf(SummaryTo(out), "%s: %llu vertices, %llu faces -> %s: %zu bytes (%.2f bits/vertex)\n", args.input.c_str(),
               (unsigned long long)report.vertices, (unsigned long long)report.faces, out.c_str(), bytes->size(),
               bytes->size() * 8.0 / report.vertices);
  return 0;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Writes the mesh to `out` (if given) and with `hash` prints its canonical hash.
// With `materials` (a file's table) and `images`, the faces' materials too.
int Emit(const vdpm::DecodedMesh& mesh, const std::string& out, bool hash, const vdpm::MaterialTable* materials = nullptr,
         const std::vector<vdpm::MeshTexture>* images = nullptr) {
  if (!out.empty()) {
    const bool plain = !mesh.has_attributes() && mesh.face_material.empty();
    vdpm::Status st = plain ? vdpm::WriteMeshFile(out, mesh.positions, mesh.indices, mesh.face_leaf)
                            : vdpm::WriteMesh(out, vdpm::AsMesh(mesh, materials, images), mesh.face_leaf);
    if (!st.ok()) return Fail(st.message());
  }
  if (hash) std::printf("%s\n", vdpm::CanonicalHash(mesh).c_str());
  return 0;
}
#define VDPM_RETURN_IF_FAILED(expr) \
  do {                              \
    if (int rc_ = (expr)) return rc_; \
  } while (0)

int DecodeStreams(const Args& args, const std::string& out, bool hash) {
  vdpm::StreamDecoder decoder;
  for (const std::string& path : args.inputs) {
    std::vector<uint8_t> bytes;
    if (path == "-") {
      uint8_t buf[1 << 16];
      for (size_t n; (n = std::fread(buf, 1, sizeof buf, stdin)) > 0;) decoder.Feed(buf, n);
      if (std::ferror(stdin)) return Fail(std::string("cannot read standard input: ") + std::strerror(errno));
    } else {
      auto file = vdpm::ReadFileBytes(path);
      if (!file.ok()) return Fail(file.status().message());
      decoder.Feed(file->data(), file->size());
    }
    decoder.Finish();
    if (!decoder.status().ok()) return Fail(path + ": " + decoder.status().message());
  }
  for (const std::string& p : decoder.problems()) std::fprintf(stderr, "vdpm: warning: %s\n", vdpm::Printable(p).c_str());
  if (!decoder.has_header()) return Fail("no stream header packet in the input (the first stream of a file starts with one)");
  vdpm::DecodedMesh mesh = decoder.Mesh();
  // Streams carry no image chunks: materials without their textures.
  VDPM_RETURN_IF_FAILED(Emit(mesh, out, hash, &decoder.decoder().hierarchy().materials));
  if (!hash)
    std::fprintf(SummaryTo(out), "%zu stream(s): %zu vertices, %zu faces -> %s (%zu packets rejected, %zu leaves not decodable)\n",
                 args.inputs.size(), mesh.vertex_count(), mesh.face_count(), out.c_str(), decoder.packets_rejected(),
                 decoder.leaves_failed());
  return decoder.problems().empty() ? 0 : 3;
}

int Decode(int argc, char** argv) {
  Args args;
  std::string error;
  if (!ParseArgs(argc, argv, {{"-o", true}, {"--select", true}, {"--hash", false}, {"--threads", true}, {"--no-fallback", false},
                  {"--vertex-map", true}, {"--no-attributes", false}, {"--attributes", true}},
                 &args, &error, true))
    return Fail(error);
  unsigned threads = 0;
  if (!ParseThreads(args, &threads, &error)) return Fail(error);
  const bool hash = args.flags.count("--hash") > 0;
  if (!args.flags.count("-o") && !hash) return Fail("decode needs -o OUT.ply, OUT.obj or OUT.glb (or --hash)");
  const std::string out = args.flags.count("-o") ? args.flags["-o"] : "";
  const std::string ext = out.size() >= 4 ? out.substr(out.size() - 4) : "";
  if (!out.empty() && ext != ".ply" && ext != ".obj" && ext != ".glb")
    return Fail("-o " + out + ": output must end in .ply, .obj or .glb");
  if (!out.empty()) {
    vdpm::Status writable = vdpm::CheckOutputPath(out, args.inputs);
    if (!writable.ok()) return Fail(writable.message());
  }
  const std::string map_out = args.flags.count("--vertex-map") ? args.flags["--vertex-map"] : "";
  if (!map_out.empty()) {
    if (map_out == out) return Fail("--vertex-map and -o name the same file");
    vdpm::Status writable = vdpm::CheckOutputPath(map_out, args.inputs);
    if (!writable.ok()) return Fail(writable.message());
  }
  const bool streams = args.inputs.size() > 1 || args.input == "-" || EndsWith(args.input, ".vdps");
  if (streams) {
    if (args.flags.count("--select")) return Fail("--select applies to .vdpm files; a stream decodes what it carries");
    if (args.flags.count("--no-fallback")) return Fail("--no-fallback applies to .vdpm files");
    if (!map_out.empty()) return Fail("--vertex-map applies to .vdpm files (streams do not carry the vertex map)");
    return DecodeStreams(args, out, hash);
  }
  auto source = vdpm::FileSource::Open(args.input);
  if (!source.ok()) return Fail(source.status().message());
  auto decoder = vdpm::Decoder::Open(std::move(source.value()));
  if (!decoder.ok()) return Fail(args.input + ": " + decoder.status().message());
  decoder.value()->set_threads(threads);
  decoder.value()->set_fallback(!args.flags.count("--no-fallback"));
  if (args.flags.count("--no-attributes") && args.flags.count("--attributes"))
    return Fail("--no-attributes and --attributes exclude each other");
  if (args.flags.count("--attributes")) {
    bool want[4] = {false, false, false, false};  // normals, colours, texture coordinates, materials
    std::string list = args.flags["--attributes"];
    for (size_t start = 0; start <= list.size();) {
      const size_t comma = std::min(list.find(',', start), list.size());
      const std::string name = list.substr(start, comma - start);
      if (name == "normals") want[0] = true;
      else if (name == "colours" || name == "colors") want[1] = true;
      else if (name == "texcoords") want[2] = true;
      else if (name == "materials") want[3] = true;
      else return Fail("--attributes: '" + name + "' is not normals, colours, texcoords or materials");
      start = comma + 1;
    }
    decoder.value()->set_attributes(want[0], want[1], want[2], want[3]);
  } else {
    decoder.value()->set_attributes(!args.flags.count("--no-attributes"));
  }
  auto selection = vdpm::ParseSelection(args.flags.count("--select") ? args.flags["--select"] : "all",
                                        decoder.value()->hierarchy());
  if (!selection.ok()) return Fail(selection.status().message());
  vdpm::Status st = decoder.value()->Select(selection.value());
  if (!st.ok()) return Fail(args.input + ": " + st.message());
  for (const std::string& w : decoder.value()->warnings())
    std::fprintf(stderr, "vdpm: warning: %s: %s\n", args.input.c_str(), vdpm::Printable(w).c_str());
  if (!map_out.empty()) {
    vdpm::Status loaded = decoder.value()->LoadVertexMap();
    if (!loaded.ok()) return Fail(args.input + ": " + loaded.message());
  }
  vdpm::DecodedMesh mesh = decoder.value()->Mesh();
  // Images only for a file written out with its materials (the hash needs none).
  std::vector<vdpm::MeshTexture> images;
  if (!out.empty() && !mesh.face_material.empty()) {
    std::vector<std::string> problems;
    images = decoder.value()->LoadImages(&problems);
    for (const std::string& p : problems)
      std::fprintf(stderr, "vdpm: warning: %s: %s (its material is written without the texture)\n", args.input.c_str(), vdpm::Printable(p).c_str());
  }
  VDPM_RETURN_IF_FAILED(Emit(mesh, out, hash, &decoder.value()->hierarchy().materials, &images));
  if (!map_out.empty()) {
    std::string text;
    for (uint32_t v : mesh.input_vertex) text += std::to_string(v) + "\n";
    vdpm::Status written = vdpm::WriteOutputFile(map_out, std::vector<uint8_t>(text.begin(), text.end()));
    if (!written.ok()) return Fail(written.message());
  }
  if (!hash) std::fprintf(SummaryTo(out), "%s: %zu vertices, %zu faces -> %s (%llu chunks, %llu bytes read, %llu vertex splits)\n",
              args.input.c_str(), mesh.vertex_count(), mesh.face_count(), out.c_str(),
              (unsigned long long)decoder.value()->stats().chunks_fetched,
              (unsigned long long)decoder.value()->stats().bytes_fetched,
              (unsigned long long)decoder.value()->stats().vsplits_applied);
  return 0;
}

int Info(int argc, char** argv) {
  Args args;
  std::string error;
  if (!ParseArgs(argc, argv, {{"--json", false}}, &args, &error)) return Fail(error);
  auto bytes = vdpm::ReadFileBytes(args.input);
  if (!bytes.ok()) return Fail(bytes.status().message());
  auto info = vdpm::InspectFile(bytes->data(), bytes->size());
  if (!info.ok()) return Fail(args.input + ": " + info.status().message());
  std::fputs((args.flags.count("--json") ? vdpm::FormatInfoJson(info.value()) : vdpm::FormatInfoText(info.value())).c_str(),
             stdout);
  return 0;
}


bool ParseVec3(const std::string& flag, const std::string& text, vdpm::Vec3* out, std::string* error) {
  double v[3];
  char tail;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) != 3 || !std::isfinite(v[0]) ||
      !std::isfinite(v[1]) || !std::isfinite(v[2])) {
    *error = flag + " needs X,Y,Z, not '" + text + "'";
    return false;
  }
  *out = {v[0], v[1], v[2]};
  return true;
}

const std::map<std::string, bool> kViewFlags = {
    {"--view", true},   {"--eye", true},         {"--fov", true},      {"--viewport", true},
    {"--pixel-error", true}, {"--target", true}, {"--decision", true}, {"--visible-full", false},
    {"--thesis", false},     {"--theta-over", true}, {"--resolution", true}};

// The view from --view or --eye (exactly one) and the screen-space options.
bool ParseView(Args& args, vdpm::View* view, vdpm::DecisionSource* source, std::string* error) {
  if (args.flags.count("--view") == args.flags.count("--eye")) {
    *error = "give exactly one of --view X,Y,Z and --eye X,Y,Z";
    return false;
  }
  vdpm::Vec3 v;
  if (args.flags.count("--view")) {
    if (!ParseVec3("--view", args.flags["--view"], &v, error)) return false;
    if (v[0] == 0 && v[1] == 0 && v[2] == 0) {
      *error = "--view must not be the zero vector";
      return false;
    }
    view->direction = v;
  } else {
    if (!ParseVec3("--eye", args.flags["--eye"], &v, error)) return false;
    view->eye = v;
  }
  if (args.flags.count("--target")) {
    if (!ParseVec3("--target", args.flags["--target"], &v, error)) return false;
    view->target = v;
  }
  if (args.flags.count("--fov")) {
    if (!view->eye) {
      *error = "--fov needs --eye (the screen-space criterion is for perspective views)";
      return false;
    }
    char* end = nullptr;
    double fov = std::strtod(args.flags["--fov"].c_str(), &end);
    if (*end || !(fov > 0 && fov < 180)) {
      *error = "--fov must be between 0 and 180 degrees";
      return false;
    }
    view->fov_degrees = fov;
  }
  if (args.flags.count("--viewport")) {
    int w, h;
    char tail;
    if (std::sscanf(args.flags["--viewport"].c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0) {
      *error = "--viewport needs WIDTHxHEIGHT in pixels";
      return false;
    }
    view->viewport_height = h;
    view->viewport_aspect = double(w) / h;
  }
  if (args.flags.count("--pixel-error")) {
    char* end = nullptr;
    double p = std::strtod(args.flags["--pixel-error"].c_str(), &end);
    if (*end || !(p > 0)) {
      *error = "--pixel-error must be a positive number of pixels";
      return false;
    }
    view->pixel_error = p;
  }
  view->visible_full = args.flags.count("--visible-full") > 0;
  // --thesis: the thesis's text where the default rules read it otherwise
  // (codec/view/view.h, docs/thesis.md); the two options it sets can be given alone.
  const bool thesis = args.flags.count("--thesis") > 0;
  view->theta_over_visible = view->resolution_in_splits = thesis;
  if (args.flags.count("--theta-over")) {
    const std::string& t = args.flags["--theta-over"];
    if (t != "visible" && t != "all") {
      *error = "--theta-over must be visible or all";
      return false;
    }
    view->theta_over_visible = t == "visible";
  }
  if (args.flags.count("--resolution")) {
    const std::string& r = args.flags["--resolution"];
    if (r != "splits" && r != "layers") {
      *error = "--resolution must be splits or layers";
      return false;
    }
    view->resolution_in_splits = r == "splits";
  }
  *source = vdpm::DecisionSource::kVertexNormals;
  if (args.flags.count("--decision")) {
    const std::string& d = args.flags["--decision"];
    if (d == "hierarchy") *source = vdpm::DecisionSource::kHierarchy;
    else if (d != "vertices") {
      *error = "--decision must be vertices or hierarchy";
      return false;
    }
  }
  return true;
}

std::string Nodes(const vdpm::Hierarchy& h, const std::vector<uint32_t>& nodes, bool json) {
  std::string s;
  for (uint32_t n : nodes) {
    uint32_t level = h.tree.Level(n), at = n - static_cast<uint32_t>(h.tree.FirstNodeOfLevel(level));
    if (json) s += std::string(s.empty() ? "" : ",") + "{\"node\":" + std::to_string(n) + ",\"level\":" + std::to_string(level) + ",\"index\":" + std::to_string(at) + "}";
    else s += (s.empty() ? "" : ", ") + std::to_string(at) + " at level " + std::to_string(level);
  }
  return s.empty() && !json ? "none" : s;
}

// "37.5%": what receiving `part` of `whole` saves; "-" when `whole` is 0 (a
// hierarchy may say 0 vertices).
std::string Gain(uint64_t part, uint64_t whole) {
  if (whole == 0) return "-";
  char s[32];
  std::snprintf(s, sizeof s, "%.1f%%", 100.0 * (1 - double(part) / double(whole)));
  return s;
}

int Plan(int argc, char** argv) {
  Args args;
  std::string error;
  std::map<std::string, bool> known = kViewFlags;
  known["--from"] = true;
  known["--json"] = false;
  known["--no-merge"] = false;
  if (!ParseArgs(argc, argv, known, &args, &error)) return Fail(error);
  vdpm::View view;
  vdpm::DecisionSource source;
  if (!ParseView(args, &view, &source, &error)) return Fail(error);
  auto file = vdpm::ReadFileBytes(args.input);
  if (!file.ok()) return Fail(file.status().message());
  const uint64_t file_bytes = file->size();
  auto server = vdpm::Server::Open(std::move(file.value()));
  if (!server.ok()) return Fail(args.input + ": " + server.status().message());
  for (const std::string& w : server.value()->warnings())
    std::fprintf(stderr, "vdpm: warning: %s: %s\n", args.input.c_str(), vdpm::Printable(w).c_str());
  vdpm::Server& s = *server.value();
  const vdpm::Hierarchy& h = s.hierarchy();
  vdpm::ReceiverState state = vdpm::ReceiverState::Empty(h);
  const bool dynamic = args.flags.count("--from") > 0;
  const bool merge = !args.flags.count("--no-merge");
  uint64_t before_bytes = 0;
  std::vector<uint32_t> splits_held;  // the splits the first view's decisions asked for
  if (dynamic) {
    // The receiver first got the static transmission for the earlier view.
    vdpm::View from = view;
    vdpm::Vec3 v;
    if (!ParseVec3("--from", args.flags["--from"], &v, &error)) return Fail(error);
    if (view.eye) from.eye = v; else from.direction = v;
    auto first = s.Transmit(from, vdpm::ViewingMode::kStatic, source, state, merge);
    if (!first.ok()) return Fail(args.input + ": " + first.status().message());
    state = first->after;
    before_bytes = first->stream.size();
    for (const vdpm::LeafDecision& d : first->decisions) splits_held.push_back(d.visible ? d.splits : 0);
  }
  const vdpm::ReceiverState before = state;
  auto t = s.Transmit(view, dynamic ? vdpm::ViewingMode::kDynamic : vdpm::ViewingMode::kStatic, source, state, merge);
  if (!t.ok()) return Fail(args.input + ": " + t.status().message());
  auto counts = s.DecodedCounts(t->after);
  if (!counts.ok()) return Fail(args.input + ": " + counts.status().message());
  std::vector<uint32_t> sent_layers(h.tree.leaf_count(), 0);
  for (const auto& [leaf, layer] : t->plan.layers) sent_layers[leaf] = std::max(sent_layers[leaf], layer);
  const size_t v0 = h.vertex_count, f0 = h.face_count;
  const size_t v1 = counts->first, f1 = counts->second;
  auto full = s.TransmitAll();
  if (!full.ok()) return Fail(args.input + ": " + full.status().message());
  const uint64_t bytes_full = full->stream.size();
  const vdpm::PieceCounts pieces = vdpm::CountTransmittedPieces(h, t->plan, t->decisions, splits_held);
  if (args.flags.count("--json")) {
    std::printf("{\"mode\":\"%s\",\"file_bytes\":%llu,\"bytes_full\":%llu,\"bytes_transmitted\":%zu,\"bytes_before\":%llu,"
                "\"vertices_original\":%zu,\"faces_original\":%zu,\"vertices_transmitted\":%zu,\"faces_transmitted\":%zu,"
                "\"vertices_pieces\":%llu,\"faces_pieces\":%llu,"
                "\"merged_visible\":[%s],\"merged_invisible\":[%s],\"split\":[%s],\"leaves\":[",
                dynamic ? "dynamic" : "static", (unsigned long long)file_bytes, (unsigned long long)bytes_full,
                t->stream.size(), (unsigned long long)before_bytes, v0, f0, v1, f1, (unsigned long long)pieces.vertices,
                (unsigned long long)pieces.faces, Nodes(h, t->plan.merged_visible, true).c_str(), Nodes(h, t->plan.merged_invisible, true).c_str(),
                Nodes(h, t->plan.split_nodes, true).c_str());
    for (uint32_t leaf = 0; leaf < h.tree.leaf_count(); ++leaf) {
      const vdpm::LeafDecision& d = t->decisions[leaf];
      std::printf("%s{\"id\":%u,\"R\":%u,\"cos\":%.4f,\"visible\":%s,\"rmax\":%u,\"layers_held\":%u,\"layers_sent\":%u,"
                  "\"splits\":%u,\"splits_max\":%u}",
                  leaf ? "," : "", leaf, d.layers, d.cos_theta, d.visible ? "true" : "false", h.layer_count(leaf),
                  before.layers[leaf], sent_layers[leaf] > before.layers[leaf] ? sent_layers[leaf] - before.layers[leaf] : 0,
                  d.splits, vdpm::SplitsInLayers(h, leaf, h.layer_count(leaf)));
    }
    std::printf("]}\n");
    return 0;
  }
  std::printf("%s viewing, %s %s%s%s: %u leaves (K=%u, L=%u)\n\n", dynamic ? "dynamic" : "static",
              view.eye ? "eye" : "view", args.flags.count("--view") ? args.flags["--view"].c_str() : args.flags["--eye"].c_str(),
              dynamic ? ", changed from " : "", dynamic ? args.flags["--from"].c_str() : "", h.tree.leaf_count(), h.tree.k,
              h.tree.levels);
  std::printf("  PN   cos(theta)  Y/N   R/Rmax   held  sent\n");
  for (uint32_t leaf = 0; leaf < h.tree.leaf_count(); ++leaf) {
    const vdpm::LeafDecision& d = t->decisions[leaf];
    const uint32_t sent = sent_layers[leaf] > before.layers[leaf] ? sent_layers[leaf] - before.layers[leaf] : 0;
    std::printf("%4u  %+10.2f  %3s   %2u/%-3u   %4u  %4s\n", leaf, d.cos_theta, d.visible ? "Y" : "N", d.layers,
                h.layer_count(leaf), before.layers[leaf], sent ? std::to_string(sent).c_str() : (dynamic ? "No" : "0"));
  }
  std::printf("\nmerged visible:   %s\nmerged invisible: %s\n", Nodes(h, t->plan.merged_visible, false).c_str(),
              Nodes(h, t->plan.merged_invisible, false).c_str());
  if (dynamic) std::printf("split:            %s\n", Nodes(h, t->plan.split_nodes, false).c_str());
  std::printf("\n            vertices   faces      bytes\n");
  std::printf("original    %8zu %7zu %10llu  (whole mesh at full resolution)\n", v0, f0, (unsigned long long)bytes_full);
  std::printf("received    %8zu %7zu %10llu  (%s)\n", v1, f1, (unsigned long long)(before_bytes + t->stream.size()),
              dynamic ? "both streams" : "this stream");
  if (dynamic) std::printf("added now   %8s %7s %10zu\n", "", "", t->stream.size());
  std::printf("pieces      %8llu %7llu             (the thesis's count: each piece's vertices and faces%s)\n",
              (unsigned long long)pieces.vertices, (unsigned long long)pieces.faces, dynamic ? ", added now" : "");
  std::printf("gain        %8s %7s %10s\n", Gain(v1, v0).c_str(), Gain(f1, f0).c_str(),
              Gain(before_bytes + t->stream.size(), bytes_full).c_str());
  return 0;
}

int Stream(int argc, char** argv) {
  Args args;
  std::string error;
  std::map<std::string, bool> known = kViewFlags;
  known["--mode"] = true;
  known["--have"] = true;
  known["--no-merge"] = false;
  known["-o"] = true;
  if (!ParseArgs(argc, argv, known, &args, &error)) return Fail(error);
  if (!args.flags.count("-o")) return Fail("stream needs -o OUT.vdps");
  const std::string out = args.flags["-o"];
  std::vector<std::string> inputs = args.have;
  inputs.push_back(args.input);
  vdpm::Status writable = vdpm::CheckOutputPath(out, inputs);
  if (!writable.ok()) return Fail(writable.message());
  vdpm::View view;
  vdpm::DecisionSource source;
  if (!ParseView(args, &view, &source, &error)) return Fail(error);
  vdpm::ViewingMode mode = vdpm::ViewingMode::kStatic;
  if (args.flags.count("--mode")) {
    if (args.flags["--mode"] == "dynamic") mode = vdpm::ViewingMode::kDynamic;
    else if (args.flags["--mode"] != "static") return Fail("--mode must be static or dynamic");
  }
  auto file = vdpm::ReadFileBytes(args.input);
  if (!file.ok()) return Fail(file.status().message());
  auto server = vdpm::Server::Open(std::move(file.value()));
  if (!server.ok()) return Fail(args.input + ": " + server.status().message());
  for (const std::string& w : server.value()->warnings())
    std::fprintf(stderr, "vdpm: warning: %s: %s\n", args.input.c_str(), vdpm::Printable(w).c_str());
  std::vector<std::vector<uint8_t>> have;
  for (const std::string& path : args.have) {
    auto bytes = vdpm::ReadFileBytes(path);
    if (!bytes.ok()) return Fail(bytes.status().message());
    have.push_back(std::move(bytes.value()));
  }
  auto state = server.value()->StateAfter(have);
  if (!state.ok()) {
    std::string names;
    for (const std::string& path : args.have) names += (names.empty() ? "" : ", ") + path;
    return Fail("--have " + names + ": " + state.status().message());
  }
  auto t = server.value()->Transmit(view, mode, source, state.value(), !args.flags.count("--no-merge"));
  if (!t.ok()) return Fail(args.input + ": " + t.status().message());
  vdpm::Status st = vdpm::WriteOutputFile(out, t->stream);
  if (!st.ok()) return Fail(st.message());
  std::fprintf(SummaryTo(out), "%s: %zu bytes: %s%zu base chunks, %zu layer chunks\n", out.c_str(), t->stream.size(),
               t->plan.send_header ? "header, " : "", t->plan.base_nodes.size(), t->plan.layers.size());
  return 0;
}
int Run(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 1;
  }
  std::string command = argv[1];
  if (command == "encode") return Encode(argc, argv);
  if (command == "decode") return Decode(argc, argv);
  if (command == "info") return Info(argc, argv);
  if (command == "plan") return Plan(argc, argv);
  if (command == "stream") return Stream(argc, argv);
  if (command == "-h" || command == "--help" || command == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (command == "--version" || command == "version") {
    std::string versions;
    for (unsigned v = vdpm::kOldestFormatVersion; v <= vdpm::kLatestFormatVersion; ++v)
      versions += (v == vdpm::kOldestFormatVersion ? "" : v == vdpm::kLatestFormatVersion ? " and " : ", ") +
                  std::to_string(v);
    std::printf("vdpm %s\nreads format versions %s (released), version %u written by default\nDraco %s\n",
                VDPM_VERSION, versions.c_str(), unsigned(vdpm::EncodeOptions().format_version), draco::kDracoVersion);
    return 0;
  }
  return Fail("unknown command '" + command + "' (expected encode, decode, info, plan, stream, --help or --version)");
}
}  // namespace

int main(int argc, char** argv) {
  vdpm::RemoveTemporaryFilesOnSignal();
  // The library reports errors as Status; what still throws (the allocator,
  // the standard library) ends here as one line, never as an abort. A
  // temporary output file is removed by its destructor on the way.
  try {
    return Run(argc, argv);
  } catch (const std::bad_alloc&) {
    return Fail("out of memory");
  } catch (const std::exception& e) {
    return Fail(std::string("internal error: ") + e.what());
  } catch (...) {
    return Fail("internal error: unknown exception");
  }
}
