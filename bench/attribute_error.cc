// The attribute error of each layer beside its geometric bound (issue 15):
// encodes each mesh (format 2, defaults), decodes every leaf at every
// layer, and measures the decoded normals, colours and texture coordinates
// against the leaf's full resolution (attribute_distance.h: the coarse
// surface's value at the point nearest each full-resolution corner;
// degrees, texels of a 1024 texture, 1/255 steps).
//
// Per mesh, one row per layer count l (the leaves that have more than l
// layers, each at l layers; then "full", every leaf at full resolution,
// which measures 0): leaves, vertices (summed over those leaves: a vertex
// of a joint boundary once per leaf), the geometric bound (the leaves'
// error_q, in grid steps: the largest and the mean), and per attribute the
// largest error and the RMS over all samples of those leaves. Then a
// summary over the rows below full: the mean bound over every leaf's
// layers, and the median and the largest of each attribute's per-row max
// and RMS.
//
// usage: attribute_error [--csv] [--normal-weight W] [--color-weight W]
//                        [--texcoord-weight W] [NAME=]MESH ...
//   --*-weight: SimplifyOptions' attribute weights instead of the defaults
//   --csv: mesh,layer,leaves,vertices,bound_steps,bound_mean_steps,attribute,per_corner,samples,max,rms
//          (one line per layer and attribute; layer "full" last)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "attribute_distance.h"
#include "codec/coding/encoder.h"
#include "codec/decoding/decoder.h"
#include "codec/decoding/inspect.h"
#include "codec/io/file_io.h"
#include "codec/io/mesh_io.h"

namespace {

using vdpm::bench::AttributeError;

struct Row {
  std::string layer;  // "0", "1", ..., "full"
  uint32_t leaves = 0;
  uint64_t vertices = 0;
  double bound_steps = 0;      // the largest leaf's
  double bound_steps_sum = 0;  // over the leaves, for their mean
  std::vector<AttributeError> errors;
};

const char* Short(vdpm::AttributeKind kind) {
  return kind == vdpm::AttributeKind::kNormal ? "normal_deg" : kind == vdpm::AttributeKind::kColor ? "colour_255" : "uv_texel";
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

int Fail(const std::string& what) {
  std::fprintf(stderr, "attribute_error: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  bool csv = false;
  std::vector<std::string> inputs;
  vdpm::EncodeOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    double* weight = arg == "--normal-weight"     ? &options.simplify.normal_weight
                     : arg == "--color-weight"    ? &options.simplify.color_weight
                     : arg == "--texcoord-weight" ? &options.simplify.texcoord_weight
                                                  : nullptr;
    if (arg == "--csv") {
      csv = true;
    } else if (weight) {
      char* end = nullptr;
      if (i + 1 == argc || (*weight = std::strtod(argv[i + 1], &end), end == argv[i + 1] || *end || !(*weight >= 0)))
        return Fail(arg + " needs a number >= 0");
      ++i;
    } else if (!arg.empty() && arg[0] == '-') {
      return Fail("unknown option " + arg);
    } else {
      inputs.push_back(arg);
    }
  }
  if (inputs.empty())
    return std::fprintf(stderr, "usage: attribute_error [--csv] [--normal-weight W] [--color-weight W] [--texcoord-weight W] [NAME=]MESH ...\n"), 1;
  if (csv) std::printf("mesh,layer,leaves,vertices,bound_steps,bound_mean_steps,attribute,per_corner,samples,max,rms\n");
  for (const std::string& arg : inputs) {
    const size_t eq = arg.find('=');
    const std::string path = eq == std::string::npos ? arg : arg.substr(eq + 1);
    std::string name = eq == std::string::npos ? path.substr(path.find_last_of('/') + 1) : arg.substr(0, eq);
    auto mesh = vdpm::ReadMeshFile(path);
    if (!mesh.ok()) return Fail(path + ": " + mesh.status().message());
    vdpm::EncodeReport report;
    auto encoded = vdpm::EncodeMesh(mesh.value(), options, &report);
    if (!encoded.ok()) return Fail(path + ": " + encoded.status().message());
    const std::vector<uint8_t>& bytes = encoded.value();
    auto info = vdpm::InspectFile(bytes.data(), bytes.size());
    if (!info.ok()) return Fail(path + ": " + info.status().message());
    auto opened = vdpm::Decoder::Open(std::make_unique<vdpm::MemorySource>(bytes.data(), bytes.size()));
    if (!opened.ok()) return Fail(path + ": " + opened.status().message());
    vdpm::Decoder& dec = *opened.value();
    const vdpm::Hierarchy& h = dec.hierarchy();
    if (h.attributes.empty()) std::fprintf(stderr, "attribute_error: %s: no attributes kept\n", path.c_str());

    // Faces of zero area on the grid show nothing (attribute_distance.h).
    const double min_double_area = h.grid.step * h.grid.step / 4;
    uint32_t most_layers = 0;
    for (uint32_t leaf = 0; leaf < dec.leaf_count(); ++leaf) most_layers = std::max(most_layers, dec.layer_count(leaf));
    std::vector<Row> rows(most_layers + 1);
    for (uint32_t l = 0; l <= most_layers; ++l) {
      rows[l].layer = l == most_layers ? "full" : std::to_string(l);
      rows[l].errors.resize(h.attributes.size());
      for (size_t a = 0; a < h.attributes.size(); ++a) rows[l].errors[a].kind = h.attributes[a].kind;
    }
    std::vector<int> selection(dec.leaf_count(), vdpm::Decoder::kAbsent);
    for (uint32_t leaf = 0; leaf < dec.leaf_count(); ++leaf) {
      const uint32_t layers = dec.layer_count(leaf);
      selection[leaf] = static_cast<int>(layers);
      if (!dec.Select(selection).ok()) return Fail(path + ": leaf " + std::to_string(leaf) + " does not decode");
      const vdpm::DecodedMesh full = dec.Mesh();
      for (uint32_t l = 0; l <= layers; ++l) {
        Row& row = rows[l == layers ? most_layers : l];
        vdpm::DecodedMesh coarse;
        if (l < layers) {
          selection[leaf] = static_cast<int>(l);
          if (!dec.Select(selection).ok()) return Fail(path + ": leaf " + std::to_string(leaf) + " does not decode");
          coarse = dec.Mesh();
        }
        const std::vector<AttributeError> errors = vdpm::bench::MeasureAttributeErrors(full, l < layers ? coarse : full, h.attributes, min_double_area);
        ++row.leaves;
        row.vertices += h.leaf_layers[leaf][l].vertex_count;
        const double bound = h.leaf_layers[leaf][l].error_q / vdpm::kErrorUnitsPerStep;
        row.bound_steps = std::max(row.bound_steps, bound);
        row.bound_steps_sum += bound;
        for (size_t a = 0; a < errors.size(); ++a) row.errors[a].Add(errors[a]);
      }
      selection[leaf] = vdpm::Decoder::kAbsent;
    }

    if (csv) {
      for (const Row& r : rows)
        for (size_t a = 0; a < r.errors.size(); ++a)
          std::printf("%s,%s,%u,%llu,%.4f,%.4f,%s,%d,%zu,%.4f,%.4f\n", name.c_str(), r.layer.c_str(), r.leaves,
                      static_cast<unsigned long long>(r.vertices), r.bound_steps, r.bound_steps_sum / r.leaves, Short(r.errors[a].kind),
                      h.attributes[a].per_corner() ? 1 : 0, r.errors[a].samples, r.errors[a].max, r.errors[a].rms());
      continue;
    }
    std::printf("%s: %llu vertices, %llu faces, %u leaves, file %zu bytes, full transmission %llu bytes\n", name.c_str(),
                static_cast<unsigned long long>(report.vertices), static_cast<unsigned long long>(report.faces),
                dec.leaf_count(), bytes.size(),
                static_cast<unsigned long long>(info.value().full_transmission_bytes));
    std::printf("%6s %6s %9s %10s %10s", "layer", "leaves", "vertices", "bound_max", "bound_mean");
    for (const vdpm::AttributeInfo& a : h.attributes) {
      const std::string label = std::string(Short(a.kind)) + (a.per_corner() ? ":c" : "");
      std::printf(" %14s %14s", (label + "_max").c_str(), (label + "_rms").c_str());
    }
    std::printf("\n");
    for (const Row& r : rows) {
      std::printf("%6s %6u %9llu %10.3f %10.3f", r.layer.c_str(), r.leaves, static_cast<unsigned long long>(r.vertices),
                  r.bound_steps, r.bound_steps_sum / r.leaves);
      for (const AttributeError& e : r.errors) std::printf(" %14.3f %14.3f", e.max, e.rms());
      std::printf("\n");
    }
    // Over the rows below full.
    double bound_sum = 0;
    uint32_t bound_count = 0;
    for (uint32_t l = 0; l < most_layers; ++l) bound_sum += rows[l].bound_steps_sum, bound_count += rows[l].leaves;
    std::printf("  bound over %u leaf layers below full: mean %.3f grid steps\n", bound_count,
                bound_count ? bound_sum / bound_count : 0.0);
    for (size_t a = 0; a < h.attributes.size(); ++a) {
      std::vector<double> maxima, rms;
      for (uint32_t l = 0; l < most_layers; ++l) maxima.push_back(rows[l].errors[a].max), rms.push_back(rows[l].errors[a].rms());
      std::printf("  %s over %u layers: max median %.3f largest %.3f; rms median %.3f largest %.3f\n", Short(h.attributes[a].kind),
                  most_layers, Median(maxima), maxima.empty() ? 0 : *std::max_element(maxima.begin(), maxima.end()), Median(rms),
                  rms.empty() ? 0 : *std::max_element(rms.begin(), rms.end()));
    }
    std::printf("\n");
  }
  return 0;
}
