// Line graphs in OBJ form: exact round trip, strict reading.
#include "engine/line_graph.h"
#include "engine/text_file.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>

namespace a3d {
namespace {

TEST_CASE("a line graph survives writing and reading exactly") {
  test::ScratchDir dir;
  LineGraph graph;
  graph.points = {{0.1, 0.2, 0.3}, {1.0 / 3.0, -2.5e-7, 4}, {7, 8, 9}};
  graph.edges = {{0, 1}, {1, 2}, {2, 0}};
  write_line_graph(dir / "g.obj", graph, "made in a test\nsecond line");
  const LineGraph back = read_line_graph(dir / "g.obj");
  CHECK(back.points == graph.points);
  CHECK(back.edges == graph.edges);
}

TEST_CASE("polylines, negative indices and names are read as OBJ means them") {
  test::ScratchDir dir;
  test::write_text(dir / "p.obj", "o skeleton\nv 0 0 0\nv 1 0 0\nv 2 0 0\nl 1 2 3\nl -1 -3\n");
  const LineGraph graph = read_line_graph(dir / "p.obj");
  CHECK(graph.points.size() == 3);
  CHECK(graph.edges == std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {2, 0}});
}

TEST_CASE("bad line graphs name the file and line") {
  test::ScratchDir dir;
  auto error_of = [&](const std::string& text) {
    test::write_text(dir / "bad.obj", text);
    try {
      read_line_graph(dir / "bad.obj");
    } catch (const TextFileError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  CHECK(error_of("v 0 0 0\nv 1 1 1\nl 1 5\n").find("bad.obj:3: point 5 is out of range") !=
        std::string::npos);
  CHECK(error_of("v 0 0\n").find("bad.obj:1:") != std::string::npos);
  CHECK(error_of("v 0 0 0\nf 1 1 1\n").find("bad.obj:2: 'f' records") != std::string::npos);
  CHECK(error_of("v 0 0 0\nl 1\n").find("at least two") != std::string::npos);
  CHECK(error_of("v 0 0 x\n").find("bad.obj:1:") != std::string::npos);
  CHECK_THROWS_AS(read_line_graph(dir / "missing.obj"), TextFileError);
}

}  // namespace
}  // namespace a3d
