// The thesis's experiment tables (Kim 2003, chapter 4) for .vdpm files of
// its models, under two readings of its rules, beside the figures it
// published (bench/thesis_published.txt):
//  * "project": this project's default rules (spec section 17): theta_A the
//    mean over all of a leaf's vertices, R counted in layers;
//  * "thesis": the thesis's text (vdpm --thesis): theta_A the mean over the
//    visible vertices, R counted in vertex splits (eqs. 3.4, 3.5).
// Each table says how it counts: "decoded" is the distinct vertices and
// faces the receiver ends with, "pieces" the thesis's count, every
// transmitted piece's own vertices (so a vertex shared by two pieces counts
// twice) and the vertex splits asked for. docs/thesis.md explains every
// deviation. Output is deterministic for a given set of files.
// usage: thesis_tables PUBLISHED.txt NAME=FILE.vdpm ...
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "codec/io/mesh_io.h"
#include "codec/view/server.h"

namespace {

using vdpm::LeafDecision;
using vdpm::Server;
using vdpm::Transmission;

struct PublishedCos {
  double cos = 0;
  bool visible = false;
};

struct Published {
  std::map<std::string, double> gain;
  std::map<std::string, std::map<uint32_t, PublishedCos>> static_cos, dynamic_cos;
  std::map<std::string, std::map<uint32_t, std::string>> diff;
  std::map<std::string, std::set<uint32_t>> more;
  std::map<std::string, std::string> table_static, table_dynamic;  // table numbers
};

bool ReadPublished(const char* path, Published* p) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string kind, model;
    s >> kind >> model;
    if (kind == "gain") {
      s >> p->gain[model];
    } else if (kind == "cos") {
      std::string table, view, yn;
      uint32_t pn;
      PublishedCos c;
      s >> table >> view >> pn >> c.cos >> yn;
      c.visible = yn == "Y";
      (view == "static" ? p->static_cos : p->dynamic_cos)[model][pn] = c;
      (view == "static" ? p->table_static : p->table_dynamic)[model] = table;
    } else if (kind == "diff") {
      uint32_t pn;
      std::string d;
      s >> pn >> d;
      p->diff[model][pn] = d;
    } else if (kind == "more") {
      uint32_t pn;
      while (s >> pn) p->more[model].insert(pn);
    } else {
      return false;
    }
  }
  return true;
}

struct Rules {
  bool theta_over_visible, resolution_in_splits;
};
constexpr Rules kProject{false, false};
constexpr Rules kThesis{true, true};

vdpm::View Direction(double x, double y, double z, const Rules& r) {
  vdpm::View v;
  v.direction = vdpm::Vec3{x, y, z};
  v.theta_over_visible = r.theta_over_visible;
  v.resolution_in_splits = r.resolution_in_splits;
  return v;
}

// What one reading of the rules sends: the static view, then a change of view.
struct Run {
  Transmission first, yang, change;
  std::pair<size_t, size_t> decoded_first, decoded_after;
  vdpm::PieceCounts pieces_first, pieces_added;
  std::vector<uint32_t> splits_held;
};

Run Experiment(Server& s, const Rules& r, const vdpm::Vec3& to) {
  const vdpm::Hierarchy& h = s.hierarchy();
  const auto empty = vdpm::ReceiverState::Empty(h);
  const auto src = vdpm::DecisionSource::kVertexNormals;
  Run run;
  run.first = s.Transmit(Direction(0, 0, 1, r), vdpm::ViewingMode::kStatic, src, empty).value();
  run.yang = s.Transmit(Direction(0, 0, 1, r), vdpm::ViewingMode::kStatic, src, empty, false).value();
  run.decoded_first = s.DecodedCounts(run.first.after).value();
  run.pieces_first = vdpm::CountTransmittedPieces(h, run.first.plan, run.first.decisions);
  for (const LeafDecision& d : run.first.decisions) run.splits_held.push_back(d.visible ? d.splits : 0);
  run.change = s.Transmit(Direction(to[0], to[1], to[2], r), vdpm::ViewingMode::kDynamic, src, run.first.after).value();
  run.decoded_after = s.DecodedCounts(run.change.after).value();
  run.pieces_added = vdpm::CountTransmittedPieces(h, run.change.plan, run.change.decisions, run.splits_held);
  return run;
}

double Gain(double part, double whole) { return 100.0 * (1 - part / whole); }

// R as "R/Rmax" in the rule's unit.
std::string Resolution(const vdpm::Hierarchy& h, uint32_t leaf, const LeafDecision& d, const Rules& r) {
  char buf[32];
  if (r.resolution_in_splits)
    std::snprintf(buf, sizeof buf, "%u/%u", d.splits, vdpm::SplitsInLayers(h, leaf, h.layer_count(leaf)));
  else
    std::snprintf(buf, sizeof buf, "%u/%u", d.layers, h.layer_count(leaf));
  return buf;
}

uint32_t LayersSent(const Transmission& t, uint32_t leaf, uint32_t held) {
  uint32_t top = held;
  for (const auto& [l, layer] : t.plan.layers)
    if (l == leaf) top = std::max(top, layer);
  return top - held;
}

struct Model {
  std::string name;
  std::unique_ptr<Server> server;
  Run project, thesis, project_text_view, thesis_text_view;
};

void StaticPartitions(const Model& m, const Published& pub) {
  const vdpm::Hierarchy& h = m.server->hierarchy();
  const auto& published = pub.static_cos.count(m.name) ? pub.static_cos.at(m.name) : std::map<uint32_t, PublishedCos>{};
  std::printf("%s, static viewing, view (0,0,1)    [Table %s]\n", m.name.c_str(),
              pub.table_static.count(m.name) ? pub.table_static.at(m.name).c_str() : "-");
  std::printf("  PN | project: cos   Y/N  R/Rmax(layers) | thesis: cos   Y/N  R/Rmax(splits) | published: cos  Y/N\n");
  uint32_t agree_project = 0, agree_thesis = 0;
  for (uint32_t leaf = 0; leaf < h.tree.leaf_count(); ++leaf) {
    const LeafDecision& a = m.project.first.decisions[leaf];
    const LeafDecision& b = m.thesis.first.decisions[leaf];
    std::printf("%4u |        %+6.2f  %s   %-14s |       %+6.2f  %s   %-14s |", leaf, a.cos_theta, a.visible ? "Y" : "N",
                Resolution(h, leaf, a, kProject).c_str(), b.cos_theta, b.visible ? "Y" : "N",
                Resolution(h, leaf, b, kThesis).c_str());
    auto it = published.find(leaf);
    if (it == published.end()) {
      std::printf("            -\n");
      continue;
    }
    std::printf("          %+5.2f  %s\n", it->second.cos, it->second.visible ? "Y" : "N");
    agree_project += a.visible == it->second.visible;
    agree_thesis += b.visible == it->second.visible;
  }
  if (!published.empty())
    std::printf("  visibility as published: project %u of %zu partitions, thesis %u of %zu\n", agree_project,
                published.size(), agree_thesis, published.size());
  std::printf("\n");
}

void DynamicPartitions(const Model& m, const Published& pub) {
  const vdpm::Hierarchy& h = m.server->hierarchy();
  const auto& published = pub.dynamic_cos.count(m.name) ? pub.dynamic_cos.at(m.name) : std::map<uint32_t, PublishedCos>{};
  const auto& more = pub.more.count(m.name) ? pub.more.at(m.name) : std::set<uint32_t>{};
  const auto& diff = pub.diff.count(m.name) ? pub.diff.at(m.name) : std::map<uint32_t, std::string>{};
  std::printf("%s, dynamic viewing, view changed from (0,0,1) to (1,0,-1)    [Table %s]\n", m.name.c_str(),
              pub.table_dynamic.count(m.name) ? pub.table_dynamic.at(m.name).c_str() : "-");
  std::printf("  PN | project: cos   Y/N  R (held -> now)  D | thesis: cos   Y/N  R (held -> now)  D | published: cos  Y/N  D\n");
  uint32_t agree_project = 0, agree_thesis = 0, more_project = 0, more_thesis = 0;
  for (uint32_t leaf = 0; leaf < h.tree.leaf_count(); ++leaf) {
    const LeafDecision& a = m.project.change.decisions[leaf];
    const LeafDecision& b = m.thesis.change.decisions[leaf];
    const uint32_t held_a = m.project.first.decisions[leaf].visible ? m.project.first.decisions[leaf].layers : 0;
    const uint32_t sent_a = LayersSent(m.project.change, leaf, m.project.first.after.layers[leaf]);
    const uint32_t held_b = m.thesis.splits_held[leaf];
    const uint32_t now_b = b.visible ? b.splits : 0;
    const bool more_b = now_b > held_b;
    char da[16], db[16];
    std::snprintf(da, sizeof da, sent_a ? "+%u" : "No", sent_a);
    std::snprintf(db, sizeof db, more_b ? "+%u" : "No", now_b - held_b);
    std::printf("%4u |        %+6.2f  %s   %4u -> %-4u    %-4s |       %+6.2f  %s   %4u -> %-4u    %-4s |", leaf, a.cos_theta,
                a.visible ? "Y" : "N", held_a, a.visible ? a.layers : 0, da, b.cos_theta, b.visible ? "Y" : "N", held_b,
                now_b, db);
    more_project += sent_a > 0;
    more_thesis += more_b;
    auto it = published.find(leaf);
    if (it == published.end()) {
      std::printf("            -\n");
      continue;
    }
    // The published D: the table's where its row survived, else what the
    // text says (more data or not).
    std::string d = diff.count(leaf) ? diff.at(leaf) : (more.count(leaf) ? "more" : "No*");
    std::printf("          %+5.2f  %s  %s\n", it->second.cos, it->second.visible ? "Y" : "N", d.c_str());
    const bool more_published = more.count(leaf) > 0;
    agree_project += (sent_a > 0) == more_published;
    agree_thesis += more_b == more_published;
  }
  if (!published.empty()) {
    std::printf("  partitions receiving more: project %u, thesis %u, published %zu (text of 4.3)\n", more_project, more_thesis,
                more.size());
    std::printf("  more-or-not as the text says: project %u of %zu partitions, thesis %u of %zu\n", agree_project,
                published.size(), agree_thesis, published.size());
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  Published pub;
  if (argc < 3 || !ReadPublished(argv[1], &pub))
    return std::fprintf(stderr, "usage: thesis_tables PUBLISHED.txt NAME=FILE.vdpm ...\n"), 1;
  std::vector<Model> models;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    if (eq == std::string::npos) return std::fprintf(stderr, "thesis_tables: %s: expected NAME=FILE.vdpm\n", argv[i]), 1;
    auto file = vdpm::ReadFileBytes(arg.substr(eq + 1));
    if (!file.ok()) return std::fprintf(stderr, "thesis_tables: %s\n", file.status().message().c_str()), 1;
    auto server = Server::Open(std::move(file.value()));
    if (!server.ok())
      return std::fprintf(stderr, "thesis_tables: %s: %s\n", argv[i], server.status().message().c_str()), 1;
    Model m;
    m.name = arg.substr(0, eq);
    m.server = std::move(server.value());
    // The captions of Figs. 4.7-4.9 give the new view as (1,0,-1), the text
    // of 4.3 as (1,0,1); the tables follow the captions, and both are shown.
    m.project = Experiment(*m.server, kProject, {1, 0, -1});
    m.thesis = Experiment(*m.server, kThesis, {1, 0, -1});
    m.project_text_view = Experiment(*m.server, kProject, {1, 0, 1});
    m.thesis_text_view = Experiment(*m.server, kThesis, {1, 0, 1});
    models.push_back(std::move(m));
  }

  for (const Model& m : models) StaticPartitions(m, pub);

  std::printf("Static viewing, view (0,0,1)    [Table 4.4]\n");
  std::printf("%-9s %-7s %5s %5s | %6s %6s %6s | %6s %6s %6s %6s | %6s | %9s %9s %9s %6s\n", "model", "rules", "V", "F",
              "V_dec", "F_dec", "gainV", "V_pcs", "F_pcs", "gainV", "gainF", "thesis", "bytes_full", "bytes_tx", "yang_tx",
              "merge");
  for (const Model& m : models) {
    const vdpm::Hierarchy& h = m.server->hierarchy();
    const double thesis = pub.gain.count(m.name) ? pub.gain.at(m.name) : NAN;
    const uint64_t full = m.server->TransmitAll().value().stream.size();
    for (const Run* r : {&m.project, &m.thesis}) {
      std::printf("%-9s %-7s %5llu %5llu | %6zu %6zu %5.1f%% | %6llu %6llu %5.1f%% %5.1f%% | %5.1f%% | %9llu %9zu %9zu %5.1f%%\n",
                  m.name.c_str(), r == &m.project ? "project" : "thesis", (unsigned long long)h.vertex_count,
                  (unsigned long long)h.face_count, r->decoded_first.first, r->decoded_first.second,
                  Gain(r->decoded_first.first, h.vertex_count), (unsigned long long)r->pieces_first.vertices,
                  (unsigned long long)r->pieces_first.faces, Gain(r->pieces_first.vertices, h.vertex_count),
                  Gain(r->pieces_first.faces, h.face_count), thesis, (unsigned long long)full, r->first.stream.size(),
                  r->yang.stream.size(), Gain(r->first.stream.size(), r->yang.stream.size()));
    }
  }
  std::printf("\n");

  for (const Model& m : models) DynamicPartitions(m, pub);

  std::printf("Dynamic viewing, additional data after the change of view    [Table 4.8]\n");
  std::printf("%-9s %-7s %-9s %6s %9s | %6s %6s | %9s %9s | %6s %6s\n", "model", "rules", "to", "more", "published",
              "V_add", "F_add", "bytes_add", "bytes_all", "V_dec", "F_dec");
  for (const Model& m : models) {
    const size_t published = pub.more.count(m.name) ? pub.more.at(m.name).size() : 0;
    const std::pair<const Run*, const char*> runs[] = {{&m.project, "1,0,-1"}, {&m.thesis, "1,0,-1"},
                                                       {&m.project_text_view, "1,0,1"}, {&m.thesis_text_view, "1,0,1"}};
    for (const auto& [r, to] : runs) {
      uint32_t more = 0;
      for (uint32_t leaf = 0; leaf < r->change.decisions.size(); ++leaf)
        more += r->change.decisions[leaf].visible && r->change.decisions[leaf].splits > r->splits_held[leaf];
      std::printf("%-9s %-7s %-9s %6u %9s | %6llu %6llu | %9zu %9zu | %6zu %6zu\n", m.name.c_str(),
                  (r == &m.project || r == &m.project_text_view) ? "project" : "thesis", to, more,
                  std::strcmp(to, "1,0,-1") == 0 ? std::to_string(published).c_str() : "-",
                  (unsigned long long)r->pieces_added.vertices, (unsigned long long)r->pieces_added.faces,
                  r->change.stream.size(), r->first.stream.size() + r->change.stream.size(), r->decoded_after.first,
                  r->decoded_after.second);
    }
  }

  // Each reading alone: the static vertex gain by the thesis's count.
  std::printf("\nEffect of each reading on the static vertex gain (view 0,0,1; pieces counted as the thesis does)\n");
  std::printf("%-9s %16s %16s %16s %16s %9s\n", "model", "all, layers", "visible, layers", "all, splits", "visible, splits",
              "published");
  for (const Model& m : models) {
    const vdpm::Hierarchy& h = m.server->hierarchy();
    std::printf("%-9s", m.name.c_str());
    for (const Rules r : {Rules{false, false}, Rules{true, false}, Rules{false, true}, Rules{true, true}}) {
      auto t = m.server->Transmit(Direction(0, 0, 1, r), vdpm::ViewingMode::kStatic, vdpm::DecisionSource::kVertexNormals,
                                  vdpm::ReceiverState::Empty(h)).value();
      std::printf(" %15.1f%%", Gain(vdpm::CountTransmittedPieces(h, t.plan, t.decisions).vertices, h.vertex_count));
    }
    std::printf(" %8.1f%%\n", pub.gain.count(m.name) ? pub.gain.at(m.name) : NAN);
  }
  return 0;
}
