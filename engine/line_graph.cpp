#include "engine/line_graph.h"

#include "engine/file_io.h"
#include "engine/text_file.h"

namespace a3d {

void write_line_graph(const std::filesystem::path& file, const LineGraph& graph,
                      const std::string& comment) {
  std::string text;
  for (std::size_t start = 0; start < comment.size();) {
    const std::size_t end = std::min(comment.find('\n', start), comment.size());
    text += "# " + comment.substr(start, end - start) + '\n';
    start = end + 1;
  }
  for (const glm::dvec3& p : graph.points) {
    text += 'v';
    for (int k = 0; k < 3; ++k) {
      text += ' ';
      append_number(text, p[k]);
    }
    text += '\n';
  }
  for (const auto& [a, b] : graph.edges) {
    text += "l ";
    append_number(text, a + 1);
    text += ' ';
    append_number(text, b + 1);
    text += '\n';
  }
  write_file_atomically(file, text);
}

LineGraph read_line_graph(const std::filesystem::path& file) {
  TextLineReader reader = TextLineReader::from_file(file);
  LineGraph graph;
  struct Polyline {
    int line;
    std::vector<long> indices;  // 0-based; checked once every point is read
  };
  std::vector<Polyline> polylines;
  while (reader.next()) {
    const std::string& keyword = reader.token(0);
    if (keyword == "v") {
      if (reader.size() != 4 && reader.size() != 7)  // x y z, optionally r g b
        reader.fail("a point needs x y z (and optionally a colour), got " +
                    std::to_string(reader.size() - 1) + " values");
      graph.points.push_back({reader.number(1, "x"), reader.number(2, "y"), reader.number(3, "z")});
    } else if (keyword == "l") {
      if (reader.size() < 3) reader.fail("a line needs at least two point indices");
      Polyline polyline{reader.line(), {}};
      for (std::size_t i = 1; i < reader.size(); ++i) {
        const long index = reader.integer(i, "point index");
        if (index == 0) reader.fail("point indices start at 1");
        // Negative indices count back from the last point read so far, as in OBJ.
        polyline.indices.push_back(index < 0 ? long(graph.points.size()) + index : index - 1);
      }
      polylines.push_back(std::move(polyline));
    } else if (keyword == "o" || keyword == "g" || keyword == "s") {
      continue;  // names and smoothing groups say nothing about the graph
    } else {
      reader.fail("'" + keyword + "' records are not part of a line graph (only v and l)");
    }
  }
  const long count = long(graph.points.size());
  for (const Polyline& polyline : polylines) {
    for (long i : polyline.indices)
      if (i < 0 || i >= count)
        throw TextFileError(file, polyline.line,
                            "point " + std::to_string(i + 1) + " is out of range (the file has " +
                                std::to_string(count) + " points)");
    for (std::size_t k = 0; k + 1 < polyline.indices.size(); ++k)
      graph.edges.push_back({int(polyline.indices[k]), int(polyline.indices[k + 1])});
  }
  return graph;
}

}  // namespace a3d
