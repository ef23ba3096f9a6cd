#include "engine/mesh_io.h"

#include "engine/file_io.h"
#include "engine/loaded_mesh.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vector_relational.hpp>
#include <random>
#include <string>
#include <vector>

namespace a3d {
namespace {

using test::ScratchDir;
using test::test_data_dir;
using test::test_mesh;
using test::write_text;

std::filesystem::path bad_input(const std::string& name) {
  return test_data_dir() / "badinput" / name;
}

RawMesh obj(const std::string& text, MeshWarnings* warnings = nullptr) {
  MeshWarnings ignored;
  return parse_obj(text, "test.obj", warnings ? *warnings : ignored);
}

RawMesh off(const std::string& text, MeshWarnings* warnings = nullptr) {
  MeshWarnings ignored;
  return parse_off(text, "test.off", warnings ? *warnings : ignored);
}

// The MeshReadError that reading `file` raises (fails the test when it reads fine).
MeshReadError read_error(const std::filesystem::path& file) {
  MeshWarnings warnings;
  try {
    read_raw_mesh(file, warnings);
  } catch (const MeshReadError& error) {
    return error;
  }
  FAIL("reading " << file << " succeeded");
  return MeshReadError(file, 0, "");
}

template <typename Parse>
MeshReadError parse_error(Parse parse, const std::string& text) {
  try {
    parse(text);
  } catch (const MeshReadError& error) {
    return error;
  }
  FAIL("parsing succeeded:\n" << text);
  return MeshReadError("", 0, "");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool any_contains(const MeshWarnings& warnings, const std::string& part) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return contains(w, part); });
}

bool all_indices_valid(const RawMesh& mesh) {
  const auto count = static_cast<int>(mesh.positions.size());
  return std::all_of(
      mesh.triangles.begin(), mesh.triangles.end(), [&](const std::array<int, 3>& t) {
        return std::all_of(t.begin(), t.end(), [&](int i) { return i >= 0 && i < count; });
      });
}

// Twice the signed area of a polygon in the plane of two of its coordinates.
double signed_area_2d(const std::vector<glm::dvec2>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2& p = polygon[i];
    const glm::dvec2& q = polygon[(i + 1) % polygon.size()];
    twice += p.x * q.y - q.x * p.y;
  }
  return 0.5 * twice;
}

// Even-odd rule: a bridge edge walked once in each direction cancels itself out.
bool inside_polygon(const std::vector<glm::dvec2>& polygon, const glm::dvec2& point) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const glm::dvec2& a = polygon[i];
    const glm::dvec2& b = polygon[j];
    if ((a.y > point.y) != (b.y > point.y) &&
        point.x < (b.x - a.x) * (point.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

struct ListedMesh {
  const char* name;
  std::size_t vertices;
  std::size_t faces;
};

// meshes/SOURCES.md
constexpr ListedMesh kSharedMeshes[] = {
    {"elephant.off", 2775, 5558},
    {"cow.off", 2904, 5804},
    {"dino.off", 3916, 7828},
    {"homer.off", 4930, 9856},
    {"man.off", 17495, 34986},
    {"armadillo.off", 26002, 52000},
    {"hand.off", 1197, 2390},
    {"femur.off", 3897, 7798},
    {"knot.off", 2080, 4160},
    {"eight.off", 315, 634},
    {"elephant-with-holes.off", 2798, 4463},
};

}  // namespace

TEST_CASE("every shared mesh loads with the vertex and face counts its source lists") {
  for (const ListedMesh& listed : kSharedMeshes) {
    CAPTURE(listed.name);
    const LoadedMesh loaded = load_mesh(test_mesh(listed.name));
    CHECK(loaded.raw.positions.size() == listed.vertices);
    CHECK(loaded.raw.triangles.size() == listed.faces);
    CHECK(all_indices_valid(loaded.raw));
    // The halfedge mesh keeps raw vertex i as vertex i and loses no triangle.
    CHECK(loaded.mesh.n_vertices() >= listed.vertices);
    CHECK(loaded.mesh.n_faces() == listed.faces);
    CHECK(loaded.mesh.has_vertex_normals());
  }
}

TEST_CASE("every shared OFF mesh reads the same whether its lines are parsed in place or not") {
  // A '+' before every unsigned number sends each line it is on through the general, token by
  // token reader (the in-place one takes no '+'); both must give the same mesh, bit for bit.
  auto with_plus_signs = [](const std::string& text) {
    std::string out;
    out.reserve(text.size() + text.size() / 4);
    bool token_start = true;
    std::size_t line = 0;
    for (char c : text) {
      // The header lines (keyword, counts) stay as written.
      if (line > 1 && token_start && (std::isdigit(static_cast<unsigned char>(c)) || c == '.'))
        out += '+';
      out += c;
      token_start = c == ' ' || c == '\t' || c == '\n' || c == '\r';
      if (c == '\n') ++line;
    }
    return out;
  };
  int meshes = 0;
  for (const ListedMesh& listed : kSharedMeshes) {
    const std::string name = listed.name;
    if (!name.ends_with(".off")) continue;
    CAPTURE(name);
    ++meshes;
    const std::string text = read_file(test_mesh(name));
    const std::string plus = with_plus_signs(text);
    REQUIRE(plus.size() > text.size() + listed.vertices);
    const RawMesh in_place = off(text);
    const RawMesh general = off(plus);
    REQUIRE(in_place.positions.size() == listed.vertices);
    REQUIRE(general.positions.size() == listed.vertices);
    CHECK(in_place.triangles == general.triangles);
    CHECK(in_place.colors == general.colors);
    bool same_bits = true;
    for (std::size_t i = 0; i < listed.vertices; ++i)
      for (int k = 0; k < 3; ++k)
        same_bits = same_bits && std::bit_cast<std::uint32_t>(in_place.positions[i][k]) ==
                                     std::bit_cast<std::uint32_t>(general.positions[i][k]);
    CHECK(same_bits);
  }
  CHECK(meshes >= 5);
}

TEST_CASE("OFF lines parsed in place and by the general reader keep the line numbers right") {
  // Plain lines (in place) between a comment, a '+', a tab, CRLF and a lone CR (general).
  const std::string good =
      "OFF\n4 3 0\n0 0 0\n# a comment\n+1 0 0\r\n0\t1 0\r0 0 1 # tip\n3 0 1 2\n"
      "3 0 +1 3\n3 0 2 3\n";
  const RawMesh mesh = off(good);
  REQUIRE(mesh.positions.size() == 4);
  CHECK(mesh.positions[1] == glm::vec3(1, 0, 0));
  CHECK(mesh.positions[2] == glm::vec3(0, 1, 0));
  CHECK(mesh.positions[3] == glm::vec3(0, 0, 1));
  CHECK(mesh.triangles == std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}});
  // The same with the last face's index out of range: line 10, counted through both paths.
  std::string bad = good;
  bad.replace(bad.rfind("3 0 2 3"), 7, "3 0 2 4");
  const MeshReadError error = parse_error([](const std::string& t) { return off(t); }, bad);
  CHECK(error.line() == 10);
  CHECK(std::string(error.what()).find("vertex index 4 is out of range") != std::string::npos);
  // A vertex line with two coordinates is refused, not read on into the next line.
  const MeshReadError short_vertex = parse_error([](const std::string& t) { return off(t); },
                                                 "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n");
  CHECK(short_vertex.line() == 4);
}

TEST_CASE("an OFF of triangles with a quad among them keeps every face in file order") {
  // Triangles are read straight into the mesh until the quad; from there every face goes
  // through the face list, the triangles before it included.
  const std::string text =
      "OFF\n5 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n3 0 1 4\n3 1 2 4\n4 0 3 2 1\n"
      "3 2 3 4\n";
  const RawMesh mesh = off(text);
  REQUIRE(mesh.triangles.size() == 5);
  CHECK(mesh.triangles[0] == std::array<int, 3>{0, 1, 4});
  CHECK(mesh.triangles[1] == std::array<int, 3>{1, 2, 4});
  CHECK(mesh.triangles[4] == std::array<int, 3>{2, 3, 4});
  std::string every_face_general = text;
  for (const char* face : {"3 0 1 4", "3 1 2 4", "4 0 3 2 1", "3 2 3 4"})
    every_face_general.insert(every_face_general.find(face), 1, '+');
  CHECK(off(every_face_general).triangles == mesh.triangles);
  // Only triangles: the same faces as the general reader gives them ('+' sends each line there).
  const RawMesh plain = off("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 2 3 9 9 9\n");
  const RawMesh general = off("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n+3 0 1 2\n+3 0 2 3 9 9 9\n");
  CHECK(plain.triangles == std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}});
  CHECK(plain.triangles == general.triangles);
}

TEST_CASE("dino.off is COFF and every vertex gets its colour in 0-1") {
  MeshWarnings warnings;
  const RawMesh dino = read_raw_mesh(test_mesh("dino.off"), warnings);
  REQUIRE(dino.colors.size() == dino.positions.size());
  CHECK(dino.colors.front().r == doctest::Approx(192.0 / 255.0));
  for (const glm::vec3& c : dino.colors) {
    CHECK(glm::all(glm::greaterThanEqual(c, glm::vec3(0.0f))));
    CHECK(glm::all(glm::lessThanEqual(c, glm::vec3(1.0f))));
  }
  const RawMesh elephant = read_raw_mesh(test_mesh("elephant.off"), warnings);
  CHECK(elephant.colors.empty());
}

TEST_CASE("the UTF-16 box and the box without a final line end load as cubes") {
  for (const char* name : {"box_UTF16BE.obj", "box_without_lineending.obj"}) {
    CAPTURE(name);
    const LoadedMesh box = load_mesh(bad_input(name));
    CHECK(box.raw.positions.size() == 8);
    CHECK(box.raw.triangles.size() == 12);
    CHECK(box.raw.positions[7] == glm::vec3(0.5f, 0.5f, 0.5f));
    CHECK(box.mesh.n_faces() == 12);
    // The file names a material no library defines; that is noted once.
    CHECK(std::count_if(box.warnings.begin(), box.warnings.end(),
                        [](const std::string& w) { return contains(w, "usemtl"); }) == 1);
  }
}

TEST_CASE("UTF-16 little-endian text with a byte-order mark and a UTF-8 mark are decoded") {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::string utf16 = "\xFF\xFE";
  for (char c : text) {
    utf16 += c;
    utf16 += '\0';
  }
  CHECK(obj(utf16).triangles.size() == 1);
  CHECK(obj("\xEF\xBB\xBF" + text).triangles.size() == 1);
  CHECK(off("\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").triangles.size() == 1);
}

TEST_CASE("the concave n-gon becomes n-2 triangles that exactly cover its outline") {
  MeshWarnings warnings;
  const RawMesh ring = read_raw_mesh(bad_input("concave_polygon.obj"), warnings);
  REQUIRE(ring.positions.size() == 64);
  // The one face has 66 corners: a ring cut open along a bridge walked both ways.
  REQUIRE(ring.triangles.size() == 64);
  const std::vector<int> outline{27, 23, 19, 15, 11, 5,  2,  1,  3,  6,  12, 16, 20, 24, 28, 34, 38,
                                 42, 46, 50, 54, 60, 63, 64, 62, 59, 53, 49, 45, 41, 37, 31, 32, 35,
                                 39, 43, 47, 51, 55, 57, 61, 58, 56, 52, 48, 44, 40, 36, 33, 30, 26,
                                 22, 18, 14, 10, 8,  4,  7,  9,  13, 17, 21, 25, 29, 32, 31};
  // Every vertex has x = -1.146: the polygon lies in the y-z plane.
  auto in_plane = [&](int index) {
    const glm::vec3& p = ring.positions[static_cast<std::size_t>(index)];
    return glm::dvec2(p.y, p.z);
  };
  std::vector<glm::dvec2> polygon;
  for (int corner : outline) polygon.push_back(in_plane(corner - 1));
  const double polygon_area = signed_area_2d(polygon);
  REQUIRE(std::abs(polygon_area) > 0.1);

  double covered = 0.0;
  for (const std::array<int, 3>& t : ring.triangles) {
    const std::vector<glm::dvec2> triangle{in_plane(t[0]), in_plane(t[1]), in_plane(t[2])};
    const double area = signed_area_2d(triangle);
    // Same winding as the polygon: no triangle is folded over.
    CHECK(area * polygon_area > 0.0);
    covered += std::abs(area);
    CHECK(inside_polygon(polygon, (triangle[0] + triangle[1] + triangle[2]) / 3.0));
  }
  CHECK(std::abs(covered - std::abs(polygon_area)) <= 1e-4 * std::abs(polygon_area));
  CHECK_FALSE(any_contains(warnings, "fan"));
}

TEST_CASE("invalid.off fails at its face with no corners, line 6") {
  const MeshReadError error = read_error(bad_input("invalid.off"));
  CHECK(error.line() == 6);
  CHECK(contains(error.what(), "invalid.off:6:"));
  CHECK(contains(error.problem(), "at least 3 corners"));
}

TEST_CASE("number_formats.obj fails at the first malformed number, '3.1+e2' on line 11") {
  const MeshReadError error = read_error(bad_input("number_formats.obj"));
  CHECK(error.line() == 11);
  CHECK(contains(error.what(), "number_formats.obj:11:"));
  CHECK(contains(error.what(), "'3.1+e2' is not a number"));
}

TEST_CASE("a point cloud and a file of lines are errors that say there are no faces") {
  const MeshReadError points = read_error(bad_input("point_cloud.obj"));
  CHECK(contains(points.what(), "point_cloud.obj"));
  CHECK(contains(points.what(), "no faces: 3 points only; Animate3D needs a surface"));
  const MeshReadError lines = read_error(bad_input("testline.obj"));
  CHECK(contains(lines.what(), "testline.obj"));
  CHECK(contains(lines.what(), "no faces: 6 lines only; Animate3D needs a surface"));
}

TEST_CASE("numbers may carry a plus sign and any exponent form; malformed ones are errors") {
  const RawMesh mesh =
      obj("v +1 -2. +3.0\nv 1e2 2.e1 -3.1E2\nv +1e+2 .5 -1e-2\nv 1e-50 0 -0\nf 1 2 3 4\n");
  REQUIRE(mesh.positions.size() == 4);
  CHECK(mesh.positions[0] == glm::vec3(1.0f, -2.0f, 3.0f));
  CHECK(mesh.positions[1] == glm::vec3(100.0f, 20.0f, -310.0f));
  CHECK(mesh.positions[2] == glm::vec3(100.0f, 0.5f, -0.01f));
  CHECK(mesh.positions[3] == glm::vec3(0.0f));  // below float's range: zero

  auto parse = [](const std::string& text) { return obj(text); };
  for (const char* bad : {"abc", "3.1+e2", "1e", "+-1", "+", "1.2.3", "0x10", "1,5"}) {
    CAPTURE(bad);
    const MeshReadError error = parse_error(parse, std::string("v 0 0 0\nv 0 ") + bad + " 0\n");
    CHECK(error.line() == 2);
    // (Built by appending: GCC 12 warns falsely about "literal" + std::string here.)
    CHECK(contains(error.problem(), std::string("'").append(bad).append("' is not a number")));
  }
  for (const char* bad : {"nan", "inf", "-inf", "+inf", "infinity"}) {
    CAPTURE(bad);
    CHECK(contains(parse_error(parse, std::string("v 0 0 ") + bad + "\n").problem(),
                   "not a finite number"));
  }
  const std::vector<std::string> huge_numbers{"1e39", "-1e39", "1e400", "1e+99999",
                                              std::string(60, '9')};
  for (const std::string& huge : huge_numbers) {
    CAPTURE(huge);
    CHECK(contains(parse_error(parse, std::string("v 0 ").append(huge).append(" 0\n")).problem(),
                   "too large"));
  }
  const RawMesh tiny =
      obj("v 1e-400 -1e-99999 0.0000000000000000000000000000000000000000000000000001\n"
          "v 1 0 0\nv 0 1 0\nf 1 2 3\n");
  CHECK(tiny.positions[0] == glm::vec3(0.0f));
}

TEST_CASE("OBJ corners may be v, v/t, v//n or v/t/n, with texture and normal lines between") {
  const RawMesh mesh =
      obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
          "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
          "f 1 2 3\nf 1/1 3/3 4/2\nf 1//1 2//1 4//1\nf 2/1/1 3/2/1 4/3/1\n");
  CHECK(mesh.triangles.size() == 4);
  CHECK(mesh.triangles[1] == std::array<int, 3>{0, 2, 3});
  CHECK(mesh.triangles[3] == std::array<int, 3>{1, 2, 3});

  auto parse = [](const std::string& text) { return obj(text); };
  for (const char* bad : {"1/a", "1/1/x", "1/", "x/1", "1//"}) {
    CAPTURE(bad);
    const MeshReadError error =
        parse_error(parse, std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 ") + bad + "\n");
    CHECK(error.line() == 4);
  }
}

TEST_CASE("negative OBJ indices count back from the latest vertex") {
  const RawMesh mesh = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3 -2 -1\n");
  REQUIRE(mesh.triangles.size() == 2);
  CHECK(mesh.triangles[0] == std::array<int, 3>{0, 1, 2});
  CHECK(mesh.triangles[1] == std::array<int, 3>{1, 2, 3});
}

TEST_CASE("OBJ index 0 or beyond the vertices is an error naming its line") {
  auto parse = [](const std::string& text) { return obj(text); };
  const std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  MeshReadError zero = parse_error(parse, three + "f 0 1 2\n");
  CHECK(zero.line() == 4);
  CHECK(contains(zero.problem(), "index 0"));
  MeshReadError beyond = parse_error(parse, three + "f 1 2 3\n# fine\nf 1 2 4\nf 1 2 3\n");
  CHECK(beyond.line() == 6);
  CHECK(
      contains(beyond.problem(), "vertex index 4 is out of range (the file has 3 vertices: 1..3)"));
  // The first offending face is named, not the one with the largest index.
  CHECK(parse_error(parse, three + "f 1 2 5\nf 1 2 90\n").line() == 4);
  MeshReadError before = parse_error(parse, three + "f -4 -2 -1\n");
  CHECK(before.line() == 4);
  CHECK(contains(before.problem(), "-4"));
  CHECK(parse_error(parse, three + "f 1 2\n").line() == 4);
}

TEST_CASE("OBJ faces may use vertices defined further down the file") {
  const RawMesh mesh = obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  CHECK(mesh.triangles.size() == 1);
}

TEST_CASE("groups, objects and smoothing groups leave the surface as it is") {
  const std::string body = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  const RawMesh plain = obj(body + "f 1 2 3\nf 1 2 4\n");
  const RawMesh grouped = obj("o thing\n" + body + "g a b\ns 1\nf 1 2 3\ng c\ns off\nf 1 2 4\n");
  CHECK(grouped.positions == plain.positions);
  CHECK(grouped.triangles == plain.triangles);
}

TEST_CASE(
    "a backslash at the end of an OBJ line continues the statement, numbered by its first line") {
  auto parse = [](const std::string& text) { return obj(text); };
  const RawMesh mesh = obj("v 0 0 \\\n 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 \\\n3 \\\n 4\n");
  CHECK(mesh.positions.size() == 4);
  CHECK(mesh.triangles.size() == 2);
  CHECK(parse_error(parse, "v 0 0 0\nv 1 \\\n 0 \\\n x\n").line() == 2);
}

TEST_CASE("LF, CRLF and lone CR line ends read the same mesh and number lines the same") {
  const std::string lf = "# a square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\nf 1 2 3 4\nf 1 2 9\n";
  auto with_line_end = [&](const std::string& end) {
    std::string text;
    for (char c : lf) text += c == '\n' ? end : std::string(1, c);
    return text;
  };
  for (const std::string end : {"\n", "\r\n", "\r"}) {
    CAPTURE(end.size());
    const std::string text = with_line_end(end);
    const std::string good = text.substr(0, text.rfind("f 1 2 9"));
    CHECK(obj(good).triangles.size() == 2);
    const MeshReadError error = parse_error([](const std::string& t) { return obj(t); }, text);
    CHECK(error.line() == 8);
  }
}

TEST_CASE("OBJ quads and convex n-gons are split into n-2 triangles covering them") {
  const RawMesh hexagon =
      obj("v 1 0 0\nv 0.5 0.866 0\nv -0.5 0.866 0\nv -1 0 0\nv -0.5 -0.866 0\nv 0.5 -0.866 0\n"
          "f 1 2 3 4 5 6\nf 1 2 3 4\n");
  REQUIRE(hexagon.triangles.size() == 6);
  double area = 0.0;
  for (std::size_t t = 0; t < 4; ++t) {
    const auto& tri = hexagon.triangles[t];
    const glm::vec3 n = glm::cross(hexagon.positions[tri[1]] - hexagon.positions[tri[0]],
                                   hexagon.positions[tri[2]] - hexagon.positions[tri[0]]);
    CHECK(n.z > 0.0f);  // the winding of the polygon is kept
    area += 0.5 * glm::length(n);
  }
  CHECK(area == doctest::Approx(6 * 0.5 * 0.866).epsilon(1e-6));
}

TEST_CASE("a concave L-shaped polygon tilted in space is split inside its outline") {
  // An L in the plane x + y + z = const, so no coordinate plane would do for the projection.
  const glm::vec3 u = glm::normalize(glm::vec3(1, -1, 0));
  const glm::vec3 v = glm::normalize(glm::vec3(1, 1, -2));
  const std::vector<glm::vec2> l{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  std::string text;
  for (const glm::vec2& p : l) {
    const glm::vec3 q = 3.0f * glm::vec3(1, 1, 1) + p.x * u + p.y * v;
    text +=
        "v " + std::to_string(q.x) + " " + std::to_string(q.y) + " " + std::to_string(q.z) + "\n";
  }
  for (int start = 0; start < 6; ++start) {  // every rotation of the corner list
    std::string face = "f";
    for (int i = 0; i < 6; ++i) face.append(" ").append(std::to_string((start + i) % 6 + 1));
    MeshWarnings warnings;
    const RawMesh mesh = obj(text + face + "\n", &warnings);
    REQUIRE(mesh.triangles.size() == 4);
    double area = 0.0;
    for (const auto& t : mesh.triangles) {
      area += 0.5 * glm::length(glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                                           mesh.positions[t[2]] - mesh.positions[t[0]]));
    }
    CAPTURE(start);
    CHECK(area == doctest::Approx(3.0).epsilon(1e-4));
    CHECK(warnings.empty());
  }
}

TEST_CASE("a polygon ear clipping cannot split falls back to a fan with a warning") {
  // A bow tie: its two halves wind opposite ways, so it has no area to orient by.
  MeshWarnings warnings;
  const RawMesh bow = obj("v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n", &warnings);
  CHECK(bow.triangles.size() == 2);
  CHECK(any_contains(warnings, "test.obj:5: 1 polygon without area"));
  // A spike doubling back along itself, crossed by the closing edge: no corner is an ear.
  warnings.clear();
  const RawMesh spike =
      obj("v 1 1 0\nv 4 4 0\nv 2 2 0\nv 0 0 0\nv 2 3 0\nf 1 2 3 4 5\n", &warnings);
  CHECK(spike.triangles.size() == 3);
  CHECK(all_indices_valid(spike));
  CHECK(any_contains(warnings, "test.obj:6: 1 polygon with a self-crossing outline"));
  // A pentagram crosses itself at every corner, yet still yields n-2 triangles.
  warnings.clear();
  std::string star;
  for (int i = 0; i < 5; ++i) {
    const double angle = 2.0 * 3.14159265358979 * (2 * i) / 5.0;
    star += "v " + std::to_string(std::cos(angle)) + " " + std::to_string(std::sin(angle)) + " 0\n";
  }
  const RawMesh pentagram = obj(star + "f 1 2 3 4 5\n", &warnings);
  CHECK(pentagram.triangles.size() == 3);
  CHECK(all_indices_valid(pentagram));
}

TEST_CASE("a polygon with thousands of corners is split in reasonable time") {
  // A star with 4000 points (8000 corners, half of them reflex) would take ear clipping
  // long; above its limit the reader fans it and says so.
  for (const int points : {1000, 4000}) {
    std::string text;
    for (int i = 0; i < 2 * points; ++i) {
      const double angle = 3.14159265358979 * i / points;
      const double radius = i % 2 ? 0.5 : 1.0;
      text.append("v ").append(std::to_string(radius * std::cos(angle))).append(" ");
      text.append(std::to_string(radius * std::sin(angle))).append(" 0\n");
    }
    text += "f";
    for (int i = 1; i <= 2 * points; ++i) text.append(" ").append(std::to_string(i));
    MeshWarnings warnings;
    const RawMesh star = obj(text + "\n", &warnings);
    CAPTURE(points);
    CHECK(star.triangles.size() == static_cast<std::size_t>(2 * points - 2));
    CHECK(any_contains(warnings, "more than 5000 corners") == (2 * points > 5000));
  }
}

TEST_CASE("repeated neighbouring corners are merged; a polygon that collapses is dropped") {
  MeshWarnings warnings;
  const RawMesh mesh =
      obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 2 3 4 1\nf 1 2 2 1\nf 1 1 2\n", &warnings);
  REQUIRE(mesh.triangles.size() == 3);
  // A triangle stays as written, repeated corner and all: the mesh report counts it.
  CHECK(mesh.triangles[2] == std::array<int, 3>{0, 0, 1});
  CHECK(any_contains(warnings, "test.obj:6: 1 polygon with fewer than 3 distinct corners"));
}

TEST_CASE("OBJ points, lines, materials and unknown statements are ignored with a warning each") {
  MeshWarnings warnings;
  const RawMesh mesh =
      obj("mtllib x.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\np 1\nl 1 2\nl 2 3\nusemtl red\ncurv 0 1 1 2\n"
          "f 1 2 3\n",
          &warnings);
  CHECK(mesh.triangles.size() == 1);
  CHECK(warnings.size() == 4);
  CHECK(any_contains(warnings, "test.obj:5: 1 point element"));
  CHECK(any_contains(warnings, "test.obj:6: 2 line elements"));
  CHECK(any_contains(warnings, "test.obj:1: materials"));
  CHECK(any_contains(warnings, "test.obj:9: 1 unsupported statement"));
}

TEST_CASE("OBJ vertex colours are kept when every vertex has one") {
  const RawMesh colored = obj("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n");
  REQUIRE(colored.colors.size() == 3);
  CHECK(colored.colors[2] == glm::vec3(0.0f, 0.0f, 0.5f));
  MeshWarnings warnings;
  const RawMesh partly = obj("v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &warnings);
  CHECK(partly.colors.empty());
  CHECK(any_contains(warnings, "colours ignored"));
}

TEST_CASE("OFF header variants are read with their extra vertex values") {
  const std::string faces = "3 0 1 2\n";
  CHECK(off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n" + faces).triangles.size() == 1);
  CHECK(off("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n" + faces).triangles.size() == 1);
  CHECK(off("OFF 3 1\n0 0 0\n1 0 0\n0 1 0\n" + faces).triangles.size() == 1);
  const RawMesh normals = off("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n" + faces);
  CHECK(normals.positions[1] == glm::vec3(1, 0, 0));
  CHECK(normals.colors.empty());
  const RawMesh both =
      off("CNOFF\n3 1 0\n0 0 0 0 0 1 1 0 0 1\n1 0 0 0 0 1 0 1 0 1\n0 1 0 0 0 1 0 0 1 1\n" + faces);
  REQUIRE(both.colors.size() == 3);
  CHECK(both.colors[1] == glm::vec3(0, 1, 0));
  const RawMesh textured = off("STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n" + faces);
  CHECK(textured.positions[2] == glm::vec3(0, 1, 0));
  const RawMesh bytes =
      off("COFF\n3 1 0\n0 0 0 255 0 0\n1 0 0 0 255 0 255\n0 1 0 0 0 51\n" + faces);
  CHECK(bytes.colors[0] == glm::vec3(1, 0, 0));
  CHECK(bytes.colors[2].b == doctest::Approx(0.2));
  const RawMesh floats = off("COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 0 0.5 0\n0 1 0 0 0 1\n" + faces);
  CHECK(floats.colors[1] == glm::vec3(0, 0.5f, 0));
}

TEST_CASE("4OFF, nOFF, binary OFF and non-OFF headers are refused with a clear reason") {
  auto parse = [](const std::string& text) { return off(text); };
  CHECK(contains(parse_error(parse, "4OFF\n3 1 0\n0 0 0 1\n").problem(), "4-dimensional"));
  CHECK(contains(parse_error(parse, "nOFF\n3\n").problem(), "n-dimensional"));
  const MeshReadError binary = parse_error(parse, "# header\nOFF BINARY\n\x01\x02");
  CHECK(binary.line() == 2);
  CHECK(contains(binary.problem(), "binary OFF is not supported"));
  CHECK(contains(parse_error(parse, "PLY\n3 1 0\n").problem(), "not an OFF file"));
  CHECK(contains(parse_error(parse, "XOFF\n3 1 0\n").problem(), "unknown OFF variant"));
}

TEST_CASE("OFF comments and blank lines may come anywhere") {
  const RawMesh mesh =
      off("# made by hand\nOFF # the header\n\n# counts next\n3 1 0 # three vertices\n"
          "0 0 0\n# between vertices\n1 0 0 # trailing\n\n0 1 0\n#\n3 0 1 2 # a face\n# end\n");
  CHECK(mesh.positions.size() == 3);
  CHECK(mesh.triangles.size() == 1);
}

TEST_CASE("a truncated OFF says how far it got, on the file's last line") {
  const std::string elephant = read_file(test_mesh("elephant.off"));
  // "OFF", the counts and a blank line come before the first vertex on line 4.
  std::size_t cut = 0;
  for (int line = 0; line < 3 + 120; ++line) cut = elephant.find('\n', cut) + 1;
  auto parse = [](const std::string& text) { return off(text); };
  const MeshReadError vertices = parse_error(parse, elephant.substr(0, cut));
  CHECK(contains(vertices.problem(), "file ends after 120 of 2775 vertices"));
  CHECK(vertices.line() == 123);
  const std::size_t last_faces = elephant.rfind('\n', elephant.size() - 100) + 1;
  const MeshReadError faces = parse_error(parse, elephant.substr(0, last_faces));
  CHECK(contains(faces.problem(), "of 5558 faces"));
  CHECK(parse_error(parse, "OFF\n").problem() == "file ends before the vertex and face counts");
}

TEST_CASE("OFF faces with too few corners or an index out of range are errors") {
  auto parse = [](const std::string& text) { return off(text); };
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  const MeshReadError range = parse_error(parse, head + "3 0 1 3\n");
  CHECK(range.line() == 6);
  CHECK(
      contains(range.problem(), "vertex index 3 is out of range (the file has 3 vertices: 0..2)"));
  CHECK(contains(parse_error(parse, head + "3 0 -1 2\n").problem(), "index -1"));
  CHECK(contains(parse_error(parse, head + "2 0 1\n").problem(), "at least 3 corners"));
  CHECK(contains(parse_error(parse, head + "4 0 1 2\n").problem(), "lists 3 of its 4"));
  CHECK(contains(parse_error(parse, "OFF\n3 1 0\n0 0 0\n1 0\n").problem(), "2 of 3 coordinates"));
  CHECK(contains(parse_error(parse, "OFF\n-3 1 0\n").problem(), "vertex count '-3'"));
  // The header counts two vertices, the file has three.
  const MeshReadError undercount =
      parse_error(parse, "OFF\n2 1 0\n0 0 0\n1 0 0\n0.5 1 0\n3 0 1 2\n");
  CHECK(undercount.line() == 5);
  CHECK(contains(undercount.problem(),
                 "expected a face (a corner count) after the 2 vertices the header announces, "
                 "found '0.5'"));
  CHECK(contains(parse_error(parse, "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n").problem(), "no faces"));
}

TEST_CASE("colour values after OFF face indices are ignored, and so is text after the faces") {
  MeshWarnings warnings;
  const RawMesh mesh =
      off("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2 255 0 0\n3 1 3 2 0.5 0.5 0.5 1\n"
          "3 0 1 3\n",
          &warnings);
  CHECK(mesh.triangles.size() == 2);
  CHECK(any_contains(warnings, "test.off:9: text after the last of the 2 faces"));
}

TEST_CASE("an empty file, a missing file and a directory are MeshReadErrors without a line") {
  ScratchDir dir;
  write_text(dir / "empty.off", "");
  write_text(dir / "blank.obj", " \n\r\n\t\n");
  for (const char* name : {"empty.off", "blank.obj"}) {
    const MeshReadError error = read_error(dir / name);
    CHECK(error.line() == 0);
    CHECK(error.problem() == "the file is empty");
    CHECK(contains(error.what(), name));
  }
  const MeshReadError missing = read_error(dir / "missing.off");
  CHECK(missing.line() == 0);
  CHECK(contains(missing.what(), "missing.off: cannot open: No such file or directory"));
  std::filesystem::create_directory(dir / "folder.obj");
  const MeshReadError folder = read_error(dir / "folder.obj");
  CHECK(folder.line() == 0);
  CHECK(contains(folder.what(), "Is a directory"));
}

TEST_CASE("the file type is chosen by extension, in any case, and others are refused") {
  ScratchDir dir;
  write_text(dir / "UPPER.OFF", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  write_text(dir / "Mixed.Obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  MeshWarnings warnings;
  CHECK(read_raw_mesh(dir / "UPPER.OFF", warnings).triangles.size() == 1);
  CHECK(read_raw_mesh(dir / "Mixed.Obj", warnings).triangles.size() == 1);
  write_text(dir / "cube.xyz", "v 0 0 0\n");
  const MeshReadError error = read_error(dir / "cube.xyz");
  CHECK(error.line() == 0);
  CHECK(contains(error.what(), "unsupported file type '.xyz' (Animate3D reads .off .obj .glb"));
  CHECK(contains(error.what(), ".fbx"));
  CHECK_THROWS_AS(write_mesh(dir / "cube.stl", RawMesh{}), FileError);
}

TEST_CASE("MeshReadError's message is file:line: problem, or file: problem without a line") {
  CHECK(std::string(MeshReadError("a/b.off", 12, "bad").what()) == "a/b.off:12: bad");
  CHECK(std::string(MeshReadError("a/b.off", 0, "bad").what()) == "a/b.off: bad");
}

TEST_CASE("a mesh written as OFF or OBJ reads back bit for bit") {
  std::mt19937 random(20240611);
  RawMesh mesh;
  // Arbitrary float bit patterns (finite ones) stress the shortest round-trip formatting,
  // subnormals and signed zero included.
  std::uniform_int_distribution<std::uint32_t> bits;
  auto any_finite = [&] {
    while (true) {
      const float f = std::bit_cast<float>(bits(random));
      if (std::isfinite(f)) return f;
    }
  };
  for (int i = 0; i < 500; ++i)
    mesh.positions.emplace_back(any_finite(), any_finite(), any_finite());
  mesh.positions.emplace_back(-0.0f, 1e-45f, 3.4028235e38f);
  mesh.positions.emplace_back(0.1f, 1.0f / 3.0f, -123456.789f);
  std::uniform_int_distribution<int> corner(0, static_cast<int>(mesh.positions.size()) - 1);
  for (int i = 0; i < 300; ++i)
    mesh.triangles.push_back({corner(random), corner(random), corner(random)});
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    mesh.colors.emplace_back(unit(random), unit(random), unit(random));
  }

  ScratchDir dir;
  for (const char* name : {"round.off", "round.obj"}) {
    CAPTURE(name);
    write_mesh(dir / name, mesh);
    MeshWarnings warnings;
    const RawMesh back = read_raw_mesh(dir / name, warnings);
    REQUIRE(back.positions.size() == mesh.positions.size());
    bool identical = true;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      for (int axis = 0; axis < 3; ++axis) {
        identical = identical && std::bit_cast<std::uint32_t>(back.positions[i][axis]) ==
                                     std::bit_cast<std::uint32_t>(mesh.positions[i][axis]);
      }
    }
    CHECK(identical);
    CHECK(back.triangles == mesh.triangles);
    CHECK(back.colors == mesh.colors);
    CHECK(warnings.empty());
  }
}

TEST_CASE("write_mesh refuses coordinates that could not be read back") {
  ScratchDir dir;
  RawMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, std::nanf(""), 0}};
  mesh.triangles = {{0, 1, 2}};
  CHECK_THROWS_AS(write_mesh(dir / "nan.off", mesh), FileError);
  CHECK_FALSE(std::filesystem::exists(dir / "nan.off"));
}

TEST_CASE("load_mesh reports triangles it had to give their own corners") {
  ScratchDir dir;
  // Three triangles on one edge: the third cannot join the halfedge mesh.
  write_text(dir / "fin.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  const LoadedMesh loaded = load_mesh(dir / "fin.obj");
  CHECK(loaded.mesh.n_faces() == 3);
  CHECK(loaded.mesh.n_vertices() == 5 + 3);
  CHECK(any_contains(loaded.warnings, "1 triangle would make an edge or vertex non-manifold"));
  CHECK(loaded.file == dir / "fin.obj");
}

}  // namespace a3d
