// Graphs drawn as lines: points joined by edges, such as a Reeb graph or another tool's
// skeleton, kept for display and comparison beside the control skeleton.
//
// The file form is Wavefront OBJ with only `v x y z` and `l i j ...` records (1-based
// indices, a polyline of two or more points per `l`), which Blender and MeshLab open as
// edges. The reader is strict: any other record, a bad index or a bad number is an error
// naming the file and line.
#pragma once

#include <filesystem>
#include <glm/vec3.hpp>
#include <string>
#include <utility>
#include <vector>

namespace a3d {

struct LineGraph {
  std::vector<glm::dvec3> points;
  std::vector<std::pair<int, int>> edges;  // 0-based point indices
};

// Writes atomically; `comment` (may be several lines) goes first as `#` lines. Throws
// FileError.
void write_line_graph(const std::filesystem::path& file, const LineGraph& graph,
                      const std::string& comment = {});
// Throws TextFileError.
LineGraph read_line_graph(const std::filesystem::path& file);

}  // namespace a3d
