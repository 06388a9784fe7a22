// vdpm: encode meshes to .vdpm, decode them (any leaves, any layers), and
// report where the bytes go. Errors: one line on stderr, exit status 1, and
// no output file left behind.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "codec/decoder.h"
#include "codec/encoder.h"
#include "codec/inspect.h"
#include "codec/mesh_io.h"
#include "codec/selection.h"

namespace {

const char kUsage[] =
    "usage:\n"
    "  vdpm encode INPUT -o OUT.vdpm [--k K] [--levels L] [--qbits B] [--layers R]\n"
    "      INPUT: .obj .off .ply .stl; defaults K=2, L=3, B=12, R=8 (layers per leaf, at most)\n"
    "  vdpm decode IN.vdpm -o OUT.ply|OUT.obj [--select all|base|LEAF:LAYERS,...]\n"
    "  vdpm info IN.vdpm [--json]\n";

int Fail(const std::string& message) {
  std::fprintf(stderr, "vdpm: %s\n", message.c_str());
  return 1;
}

// Parsed command line: one positional input, and flags with or without values.
struct Args {
  std::string input;
  std::map<std::string, std::string> flags;
};

bool ParseArgs(int argc, char** argv, const std::map<std::string, bool>& known, Args* args, std::string* error) {
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 1 && a[0] == '-') {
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
      } else {
        args->flags[a] = "";
      }
    } else if (args->input.empty()) {
      args->input = a;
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

int Encode(int argc, char** argv) {
  Args args;
  std::string error;
  if (!ParseArgs(argc, argv, {{"-o", true}, {"--k", true}, {"--levels", true}, {"--qbits", true}, {"--layers", true}}, &args, &error))
    return Fail(error);
  if (!args.flags.count("-o")) return Fail("encode needs -o OUT.vdpm");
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
  vdpm::Status valid = vdpm::ValidateOptions(options);
  if (!valid.ok()) return Fail(valid.message());
  auto mesh = vdpm::ReadMeshFile(args.input);
  if (!mesh.ok()) return Fail(mesh.status().message());
  vdpm::EncodeReport report;
  auto bytes = vdpm::EncodeMesh(mesh.value(), options, &report);
  if (!bytes.ok()) return Fail(args.input + ": " + bytes.status().message());
  for (const std::string& w : report.warnings) std::fprintf(stderr, "vdpm: warning: %s\n", w.c_str());
  vdpm::Status written = vdpm::WriteFileAtomically(args.flags["-o"], bytes.value());
  if (!written.ok()) return Fail(written.message());
  std::printf("%s: %llu vertices, %llu faces -> %s: %zu bytes (%.2f bits/vertex)\n", args.input.c_str(),
              (unsigned long long)report.vertices, (unsigned long long)report.faces, args.flags["-o"].c_str(),
              bytes->size(), bytes->size() * 8.0 / report.vertices);
  return 0;
}

int Decode(int argc, char** argv) {
  Args args;
  std::string error;
  if (!ParseArgs(argc, argv, {{"-o", true}, {"--select", true}}, &args, &error)) return Fail(error);
  if (!args.flags.count("-o")) return Fail("decode needs -o OUT.ply or -o OUT.obj");
  const std::string out = args.flags["-o"];
  const std::string ext = out.size() >= 4 ? out.substr(out.size() - 4) : "";
  if (ext != ".ply" && ext != ".obj") return Fail("-o " + out + ": output must end in .ply or .obj");
  auto source = vdpm::FileSource::Open(args.input);
  if (!source.ok()) return Fail(source.status().message());
  auto decoder = vdpm::Decoder::Open(std::move(source.value()));
  if (!decoder.ok()) return Fail(args.input + ": " + decoder.status().message());
  auto selection = vdpm::ParseSelection(args.flags.count("--select") ? args.flags["--select"] : "all",
                                        decoder.value()->hierarchy());
  if (!selection.ok()) return Fail(selection.status().message());
  vdpm::Status st = decoder.value()->Select(selection.value());
  if (!st.ok()) return Fail(args.input + ": " + st.message());
  vdpm::DecodedMesh mesh = decoder.value()->Mesh();
  st = vdpm::WriteMeshFile(out, mesh.positions, mesh.indices, mesh.face_leaf);
  if (!st.ok()) return Fail(st.message());
  std::printf("%s: %zu vertices, %zu faces -> %s (%llu chunks, %llu bytes read, %llu vertex splits)\n",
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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 1;
  }
  std::string command = argv[1];
  if (command == "encode") return Encode(argc, argv);
  if (command == "decode") return Decode(argc, argv);
  if (command == "info") return Info(argc, argv);
  if (command == "-h" || command == "--help" || command == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  return Fail("unknown command '" + command + "' (expected encode, decode or info)");
}
