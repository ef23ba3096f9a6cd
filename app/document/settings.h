// What the application remembers between runs, kept in the user's config directory
// ($XDG_CONFIG_HOME/animate3d, else ~/.config/animate3d) as versioned JSON.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace a3d {

std::filesystem::path config_directory();
// config_directory()/settings.json: the file every setting below lives in.
std::filesystem::path settings_file_path();

// Most recent first, no duplicates, at most `capacity` entries.
class RecentFiles {
 public:
  explicit RecentFiles(std::size_t capacity = 10) : capacity_(capacity) {}

  void add(const std::filesystem::path& file);
  void remove(const std::filesystem::path& file);
  const std::vector<std::filesystem::path>& files() const { return files_; }

  // A missing file is an empty list; a damaged one is an empty list and a problem to report
  // (the user's settings must never stop the app from starting).
  static RecentFiles load(const std::filesystem::path& settings_file, std::string* problem);
  // Atomic; throws FileError. Other settings in the file are kept.
  void save(const std::filesystem::path& settings_file) const;

 private:
  std::size_t capacity_;
  std::vector<std::filesystem::path> files_;
};

// "autosave_minutes" from the settings file: minutes between autosaves of unsaved work, 0 for
// none; 3 when the file or the entry is missing or unreadable.
constexpr double kDefaultAutosaveMinutes = 3.0;
double read_autosave_minutes(const std::filesystem::path& settings_file);

// "library" from the settings file: where the skeleton library is (an SQLite file or a
// postgresql:// URL, as --library takes); empty when the file or the entry is missing or
// unreadable.
std::string read_library_location(const std::filesystem::path& settings_file);
// Sets "library" (empty removes it), keeping every other setting. Atomic; throws FileError.
void save_library_location(const std::filesystem::path& settings_file, const std::string& location);
// The library to use: `given` (--library) when not empty, else the settings file's, else
// default_library_path(); empty when none is known (no HOME).
std::string choose_library_location(const std::string& given,
                                    const std::filesystem::path& settings_file);

}  // namespace a3d
