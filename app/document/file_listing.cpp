#include "app/document/file_listing.h"

#include "engine/lowercase.h"

#include <algorithm>
#include <cstdio>

namespace a3d {
namespace {}  // namespace

DirectoryListing list_directory(const std::filesystem::path& directory,
                                const std::vector<std::string>& extensions) {
  DirectoryListing listing{directory, {}, {}};
  std::error_code error;
  std::filesystem::directory_iterator it(
      directory, std::filesystem::directory_options::skip_permission_denied, error);
  if (error) {
    listing.problem = directory.string() + ": " + error.message();
    return listing;
  }
  for (; it != std::filesystem::directory_iterator(); it.increment(error)) {
    if (error) break;
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code status_error;
    const bool accepted = std::find(extensions.begin(), extensions.end(),
                                    lowercase(it->path().extension().string())) != extensions.end();
    if (it->is_directory(status_error)) {
      listing.entries.push_back({name, !accepted, 0, accepted});
    } else if (accepted) {
      listing.entries.push_back({name, false, it->file_size(status_error), false});
    }
  }
  if (error) listing.problem = directory.string() + ": " + error.message();
  std::sort(listing.entries.begin(), listing.entries.end(), [](const auto& a, const auto& b) {
    if (a.is_directory != b.is_directory) return a.is_directory;
    return lowercase(a.name) < lowercase(b.name);
  });
  return listing;
}

std::string format_file_size(std::uintmax_t bytes) {
  const char* units[] = {"B", "KB", "MB", "GB"};
  double value = double(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 3) {
    value /= 1024.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", value, units[unit]);
  return text;
}

}  // namespace a3d
