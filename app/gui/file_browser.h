// The in-app file browser (Debian ships no native dialog library): a window listing one
// directory, folders first, filtered by extension. Double-click a folder to enter it, a file
// to choose it.
#pragma once

#include "app/document/file_listing.h"
#include "engine/mesh_io.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace a3d {

struct FileBrowser {
  bool open = false;
  std::string title = "Open Mesh or Project";
  // Every mesh format the readers take, and projects.
  std::vector<std::string> extensions = [] {
    std::vector<std::string> all = mesh_file_extensions();
    all.push_back(".a3dproj");
    return all;
  }();
  std::filesystem::path directory;
  std::string directory_text;  // the editable path field
  std::string file_name;       // the selected or typed name
  DirectoryListing listing;
  bool listing_stale = true;
};

// Shows the browser at `directory` (the current one if empty).
void open_file_browser(FileBrowser& browser, const std::filesystem::path& directory);

// Draws the browser while it is open; returns the chosen file once, when the user picks one.
std::optional<std::filesystem::path> draw_file_browser(FileBrowser& browser);

}  // namespace a3d
