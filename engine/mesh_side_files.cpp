#include "engine/mesh_side_files.h"

#include "engine/lowercase.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>

namespace a3d {
namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f';
}

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && (is_blank(text.front()) || text.front() == '\r')) text.remove_prefix(1);
  while (!text.empty() && (is_blank(text.back()) || text.back() == '\r')) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> words_of(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_blank(text[i])) ++i;
    std::size_t end = i;
    while (end < text.size() && !is_blank(text[end])) ++end;
    if (end > i) words.push_back(text.substr(i, end - i));
    i = end;
  }
  return words;
}

// Each line of `text` (comments cut) with its first word and the rest.
template <typename Visit>
void for_each_statement(std::string_view text, Visit visit) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = pos;
    while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    line = trimmed(line);
    std::size_t split = 0;
    while (split < line.size() && !is_blank(line[split])) ++split;
    if (split == 0) continue;
    visit(line.substr(0, split), trimmed(line.substr(split)));
  }
}

std::string normalised(std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  return std::filesystem::path(name).lexically_normal().generic_string();
}

void add_once(std::vector<std::string>& names, std::string name) {
  if (name.empty()) return;
  if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(std::move(name));
}

bool is_mtl_map(std::string_view keyword) {
  return keyword.starts_with("map_") || keyword == "bump" || keyword == "disp" ||
         keyword == "decal" || keyword == "refl" || keyword == "norm";
}

std::vector<std::string> obj_side_files(std::string_view text, const SideFileReader& side_files) {
  std::vector<std::string> names;
  std::vector<std::string> libraries;
  for_each_statement(text, [&](std::string_view keyword, std::string_view rest) {
    if (keyword != "mtllib") return;
    for (std::string_view word : words_of(rest)) add_once(libraries, normalised(std::string(word)));
  });
  for (const std::string& library : libraries) {
    add_once(names, library);
    const std::optional<std::string> mtl = side_files(library);
    if (!mtl) continue;
    const std::filesystem::path folder = std::filesystem::path(library).parent_path();
    for_each_statement(*mtl, [&](std::string_view keyword, std::string_view rest) {
      if (!is_mtl_map(keyword)) return;
      const std::string image = mtl_map_file_name(rest);
      if (!image.empty()) add_once(names, normalised((folder / normalised(image)).string()));
    });
  }
  return names;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// glTF URIs are percent-encoded (RFC 3986); files on disk are not.
std::string uri_to_name(const std::string& uri) {
  std::string name;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex_digit(uri[i + 1]) >= 0 &&
        hex_digit(uri[i + 2]) >= 0) {
      name += char(hex_digit(uri[i + 1]) * 16 + hex_digit(uri[i + 2]));
      i += 2;
    } else {
      name += uri[i];
    }
  }
  return normalised(name);
}

std::vector<std::string> gltf_side_files(std::string_view json_text) {
  std::vector<std::string> names;
  const nlohmann::json gltf = nlohmann::json::parse(json_text, nullptr, false);
  if (gltf.is_discarded() || !gltf.is_object()) return names;
  for (const char* array : {"buffers", "images"}) {
    const auto found = gltf.find(array);
    if (found == gltf.end() || !found->is_array()) continue;
    for (const nlohmann::json& entry : *found) {
      if (!entry.is_object()) continue;
      const auto uri = entry.find("uri");
      if (uri == entry.end() || !uri->is_string()) continue;
      const std::string text = uri->get<std::string>();
      if (text.rfind("data:", 0) == 0 || text.find("://") != std::string::npos) continue;
      add_once(names, uri_to_name(text));
    }
  }
  return names;
}

// A .glb's JSON chunk: after the 12-byte header, a chunk of length and type "JSON".
std::string_view glb_json(std::string_view bytes) {
  if (bytes.size() < 20 || !bytes.starts_with("glTF")) return {};
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  if (bytes.substr(16, 4) != "JSON" || length > bytes.size() - 20) return {};
  return bytes.substr(20, length);
}

}  // namespace

std::string mtl_map_file_name(std::string_view arguments) {
  const std::vector<std::string_view> words = words_of(arguments);
  std::size_t i = 0;
  while (i < words.size() && words[i].size() > 1 && words[i][0] == '-') {
    ++i;
    // An option's values: numbers, or on/off; a file name is neither. The last word is
    // always the name.
    while (i + 1 < words.size()) {
      std::string_view w = words[i];
      if (w.size() > 1 && w[0] == '+') w.remove_prefix(1);
      double number = 0.0;
      const bool numeric =
          !w.empty() &&
          std::from_chars(w.data(), w.data() + w.size(), number).ptr == w.data() + w.size();
      if (!numeric && w != "on" && w != "off") break;
      ++i;
    }
  }
  if (i >= words.size()) return "";
  // The name runs from its first word to the end, blanks inside it kept.
  const char* begin = words[i].data();
  const char* end = words.back().data() + words.back().size();
  return std::string(begin, std::size_t(end - begin));
}

bool is_inside_name(const std::string& name) {
  const std::filesystem::path path(name);
  if (name.empty() || path.is_absolute() || path.has_root_name() || path.has_root_directory())
    return false;
  for (const auto& part : path.lexically_normal())
    if (part == "..") return false;
  return true;
}

std::vector<std::string> mesh_side_file_names(std::string_view bytes,
                                              const std::filesystem::path& file,
                                              const SideFileReader& side_files) {
  const std::string extension = lowercase_extension(file);
  if (extension == ".obj") return obj_side_files(bytes, side_files);
  if (extension == ".gltf") return gltf_side_files(bytes);
  if (extension == ".glb") return gltf_side_files(glb_json(bytes));
  return {};
}

}  // namespace a3d
