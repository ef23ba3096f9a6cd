#include "app/document/settings.h"

#include "app/document/library_store.h"
#include "engine/error.h"
#include "engine/file_io.h"

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

namespace a3d {
namespace {
constexpr int kSettingsVersion = 1;
}

std::filesystem::path config_directory() {
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) {
    return std::filesystem::path(xdg) / "animate3d";
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return std::filesystem::path(home) / ".config" / "animate3d";
  }
  return std::filesystem::current_path() / ".animate3d";
}

std::filesystem::path settings_file_path() {
  return config_directory() / "settings.json";
}

void RecentFiles::add(const std::filesystem::path& file) {
  std::error_code ignored;
  const std::filesystem::path absolute = std::filesystem::weakly_canonical(file, ignored);
  const std::filesystem::path entry = absolute.empty() ? file : absolute;
  remove(entry);
  files_.insert(files_.begin(), entry);
  if (files_.size() > capacity_) files_.resize(capacity_);
}

void RecentFiles::remove(const std::filesystem::path& file) {
  files_.erase(std::remove(files_.begin(), files_.end(), file), files_.end());
}

RecentFiles RecentFiles::load(const std::filesystem::path& settings_file, std::string* problem) {
  RecentFiles recent;
  std::error_code exists_error;
  if (!std::filesystem::exists(settings_file, exists_error)) return recent;
  try {
    const auto doc = nlohmann::json::parse(read_file(settings_file));
    // A file written by hand may hold only what it sets (`library`, say): what it leaves out
    // keeps its default.
    const int version = doc.value("version", kSettingsVersion);
    if (version > kSettingsVersion) {
      throw Error(ErrorKind::kBadInput,
                  "written by a newer Animate3D (version " + std::to_string(version) + ")");
    }
    if (const auto files = doc.find("recent_files"); files != doc.end()) {
      if (!files->is_array())
        throw Error(ErrorKind::kBadInput, "recent_files is not a list of paths");
      for (auto it = files->rbegin(); it != files->rend(); ++it) recent.add(it->get<std::string>());
    }
  } catch (const std::exception& error) {
    if (problem) *problem = settings_file.string() + ": ignored: " + error.what();
    return RecentFiles{};
  }
  return recent;
}

void RecentFiles::save(const std::filesystem::path& settings_file) const {
  nlohmann::json files = nlohmann::json::array();
  for (const auto& file : files_) files.push_back(file.string());
  nlohmann::ordered_json doc = {{"version", kSettingsVersion}, {"recent_files", files}};
  // Settings this class does not own (autosave_minutes, ...) survive its saves.
  try {
    std::error_code missing;
    if (std::filesystem::exists(settings_file, missing)) {
      const auto old = nlohmann::ordered_json::parse(read_file(settings_file));
      for (const auto& [key, value] : old.items())
        if (!doc.contains(key)) doc[key] = value;
    }
  } catch (const std::exception&) {
    // A damaged file was already reported when it was loaded; it is replaced.
  }
  std::filesystem::create_directories(settings_file.parent_path());
  write_file_atomically(settings_file, doc.dump(2) + "\n");
}

double read_autosave_minutes(const std::filesystem::path& settings_file) {
  try {
    std::error_code missing;
    if (!std::filesystem::exists(settings_file, missing)) return kDefaultAutosaveMinutes;
    const auto doc = nlohmann::json::parse(read_file(settings_file));
    const double minutes = doc.value("autosave_minutes", kDefaultAutosaveMinutes);
    return minutes >= 0.0 ? minutes : kDefaultAutosaveMinutes;
  } catch (const std::exception&) {
    return kDefaultAutosaveMinutes;
  }
}

std::string read_library_location(const std::filesystem::path& settings_file) {
  try {
    std::error_code missing;
    if (!std::filesystem::exists(settings_file, missing)) return {};
    const auto doc = nlohmann::json::parse(read_file(settings_file));
    const auto found = doc.find("library");
    return found != doc.end() && found->is_string() ? found->get<std::string>() : std::string();
  } catch (const std::exception&) {
    return {};
  }
}

void save_library_location(const std::filesystem::path& settings_file,
                           const std::string& location) {
  nlohmann::ordered_json doc = {{"version", kSettingsVersion}};
  try {
    std::error_code missing;
    if (std::filesystem::exists(settings_file, missing)) {
      const auto old = nlohmann::ordered_json::parse(read_file(settings_file));
      if (old.is_object()) doc = old;
    }
  } catch (const std::exception&) {
    // A damaged file is replaced, as RecentFiles::save does.
  }
  if (location.empty())
    doc.erase("library");
  else
    doc["library"] = location;
  std::filesystem::create_directories(settings_file.parent_path());
  write_file_atomically(settings_file, doc.dump(2) + "\n");
}

std::string choose_library_location(const std::string& given,
                                    const std::filesystem::path& settings_file) {
  if (!given.empty()) return given;
  if (std::string saved = read_library_location(settings_file); !saved.empty()) return saved;
  return default_library_path().string();
}

}  // namespace a3d
