#include "codec/io/mtl_io.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

#include "codec/io/file_io.h"

namespace vdpm {

std::string ImageMediaType(const std::vector<uint8_t>& b) {
  if (b.size() >= 8 && std::memcmp(b.data(), "\x89PNG", 4) == 0) return "image/png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8) return "image/jpeg";
  return "";
}

namespace {

// A map statement's file: its last token (options such as `-s 1 1 1` come
// first), with Windows separators and a leading "./" dropped.
std::string MapFile(std::istringstream& ls) {
  std::string token, last;
  while (ls >> token) last = token;
  std::replace(last.begin(), last.end(), '\\', '/');
  while (last.rfind("./", 0) == 0) last = last.substr(2);
  return last;
}

// Up to n floats; one value given for a colour stands for all three.
bool ReadFloats(std::istringstream& ls, float* out, int n) {
  int read = 0;
  while (read < n && ls >> out[read]) ++read;
  if (read == 1)
    for (int i = 1; i < n; ++i) out[i] = out[0];
  return read == n || read == 1;
}

}  // namespace

void ApplyMtlLibrary(const std::string& text, const std::string& directory, Mesh* mesh, ReadReport* report,
                     std::map<std::string, int>* texture_of_path) {
  std::map<std::string, int> own_textures;
  if (!texture_of_path) texture_of_path = &own_textures;
  std::map<std::string, size_t> by_name;
  for (size_t m = 0; m < mesh->materials.size(); ++m) by_name.emplace(mesh->materials[m].name, m);
  std::set<std::string> left_out;
  Material* current = nullptr;
  bool has_alpha = false;
  std::istringstream in(text);
  std::string line;
  auto warn = [&](const std::string& w) {
    if (report) report->warnings.push_back(w);
  };
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "newmtl") {
      std::string name;
      std::getline(ls >> std::ws, name);
      while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
      auto it = by_name.find(name);
      current = it == by_name.end() ? nullptr : &mesh->materials[it->second];
      has_alpha = false;
      if (current) current->metallic = 0;  // a Phong material, not a metal
      continue;
    }
    if (!current) continue;  // a material no face uses
    float v[3] = {0, 0, 0};
    if (tag == "Kd") {
      if (ReadFloats(ls, v, 3)) std::copy(v, v + 3, current->base_color.begin());
    } else if (tag == "Ke") {
      if (ReadFloats(ls, v, 3)) std::copy(v, v + 3, current->emissive.begin());
    } else if (tag == "d" || (tag == "Tr" && !has_alpha)) {
      if (ReadFloats(ls, v, 1)) {
        current->base_color[3] = tag == "d" ? v[0] : 1 - v[0];
        has_alpha = has_alpha || tag == "d";
        current->alpha_mode = current->base_color[3] < 1 ? "BLEND" : "OPAQUE";
      }
    } else if (tag == "Pr") {
      if (ReadFloats(ls, v, 1)) current->roughness = v[0];
    } else if (tag == "Pm") {
      if (ReadFloats(ls, v, 1)) current->metallic = v[0];
    } else if (tag == "map_Kd") {
      const std::string file = MapFile(ls);
      auto resolved = ResolveFileInside(directory, file);
      if (!resolved.ok()) {
        warn("material '" + current->name + "': texture '" + file + "' not read (" + resolved.status().message() + "), left out");
        continue;
      }
      auto known = texture_of_path->find(resolved.value());
      if (known != texture_of_path->end()) {
        current->base_color_texture = known->second;
        continue;
      }
      auto bytes = ReadFileBytes(resolved.value());
      if (!bytes.ok()) {
        warn("material '" + current->name + "': texture '" + file + "' not read (" + bytes.status().message() + "), left out");
        continue;
      }
      MeshTexture t;
      t.mime_type = ImageMediaType(bytes.value());
      if (t.mime_type.empty()) {
        warn("material '" + current->name + "': texture '" + file + "' is neither PNG nor JPEG, left out");
        continue;
      }
      t.encoded = std::move(bytes.value());
      current->base_color_texture = (*texture_of_path)[resolved.value()] = static_cast<int>(mesh->textures.size());
      mesh->textures.push_back(std::move(t));
    } else if (tag == "Ks") {
      if (ReadFloats(ls, v, 3) && (v[0] > 0 || v[1] > 0 || v[2] > 0)) left_out.insert("specular colour (Ks)");
    } else if (tag.rfind("map_", 0) == 0 || tag == "bump" || tag == "norm" || tag == "disp" || tag == "refl") {
      left_out.insert(tag);
    }
  }
  if (!left_out.empty()) {
    std::string list;
    for (const std::string& s : left_out) list += (list.empty() ? "" : ", ") + s;
    warn("material library: " + list + " left out (the format keeps base colour, its texture, emissive, alpha, "
         "metallic and roughness)");
  }
}

}  // namespace vdpm
