// One directory's entries as the in-app file browser lists them: folders first, then the
// files whose extension the browser accepts (folder packages such as NAME.a3dproj among them,
// as files: they open as one thing), each group sorted by name, hidden entries left
// out. Unreadable directories give a message instead of throwing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace a3d {

struct DirectoryEntry {
  std::string name;
  bool is_directory = false;
  std::uintmax_t size = 0;  // bytes, files only
  bool is_package = false;  // a folder with an accepted extension, listed as a file
};

struct DirectoryListing {
  std::filesystem::path directory;
  std::vector<DirectoryEntry> entries;
  std::string problem;  // empty when the directory was read
};

// `extensions` are lower case with the dot (".off"); case is ignored when matching.
DirectoryListing list_directory(const std::filesystem::path& directory,
                                const std::vector<std::string>& extensions);

// "12.3 KB" and the like.
std::string format_file_size(std::uintmax_t bytes);

}  // namespace a3d
