// Damaged files: whatever a file holds, reading it either gives a usable mesh or a
// MeshReadError that names the file. Nothing else (no crash, no other exception, no
// out-of-range index, no NaN) may come out.
#include "engine/mesh_io.h"

#include "engine/file_io.h"
#include "engine/loaded_mesh.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <cmath>
#include <glm/vector_relational.hpp>
#include <random>
#include <string>
#include <vector>

namespace a3d {
namespace {

// Small inputs, so that hundreds of variants of each stay fast under the sanitizers, but
// between them every parser path: OFF with and without colours, comments, n-gons; OBJ
// with corners of every form, negative indices, continuation lines, CRLF, UTF-16.
const char* const kColouredOff =
    "COFF\n# a coloured square pyramid\n5 5 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
    "1 1 0 0 0 255 255\n0 1 0 9 9 9 255\n0.5 0.5 1 1 1 1 255\n4 3 2 1 0\n3 0 1 4\n"
    "3 1 2 4 200 0 0\n3 2 3 4\n3 3 0 4\n";
const char* const kFeatureObj =
    "# every corner form\r\nmtllib a.mtl\r\no pyramid\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\n"
    "v 0 1 0\r\nv 0.5 0.5 1 1 0 0\r\nvt 0 0\r\nvt 1 1\r\nvn 0 0 1\r\ng base\r\n"
    "f 4/1/1 3/2/1 2/1/1 \\\r\n 1/2/1\r\ng sides\r\nf 1//1 2//1 5//1\r\nf -4/1 -3/2 -1/1\r\n"
    "f 3 4 5\r\nf -2 -5 -1\r\nl 1 2\r\n";

std::vector<std::pair<std::string, std::string>> samples() {
  std::vector<std::pair<std::string, std::string>> files{
      {"coloured.off", kColouredOff},
      {"features.obj", kFeatureObj},
      {"eight.off", read_file(test::test_mesh("eight.off"))},
  };
  for (const char* name :
       {"box_UTF16BE.obj", "box_without_lineending.obj", "concave_polygon.obj", "invalid.off",
        "number_formats.obj", "point_cloud.obj", "testline.obj"}) {
    files.emplace_back(name, read_file(test::test_data_dir() / "badinput" / name));
  }
  return files;
}

// Loads one variant and checks that it is one of the two allowed outcomes.
void check_outcome(const std::filesystem::path& file, const std::string& contents) {
  test::write_text(file, contents);
  try {
    const LoadedMesh loaded = load_mesh(file);
    const RawMesh& raw = loaded.raw;
    const auto vertices = static_cast<int>(raw.positions.size());
    bool indices_valid = !raw.triangles.empty();
    for (const auto& t : raw.triangles) {
      for (int i : t) indices_valid = indices_valid && i >= 0 && i < vertices;
    }
    bool finite = true;
    for (const glm::vec3& p : raw.positions) {
      finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    }
    bool colours_valid = raw.colors.empty() || raw.colors.size() == raw.positions.size();
    for (const glm::vec3& c : raw.colors) {
      colours_valid = colours_valid && glm::all(glm::greaterThanEqual(c, glm::vec3(0.0f))) &&
                      glm::all(glm::lessThanEqual(c, glm::vec3(1.0f)));
    }
    CHECK(indices_valid);
    CHECK(finite);
    CHECK(colours_valid);
    CHECK(loaded.mesh.n_faces() <= raw.triangles.size());
  } catch (const MeshReadError& error) {
    CHECK(std::string(error.what()).find(file.filename().string()) != std::string::npos);
  }
  // Any other exception escapes to doctest, which fails the test case and names it.
}

}  // namespace

TEST_CASE("every truncated mesh file loads cleanly or fails with a MeshReadError naming it") {
  test::ScratchDir dir;
  for (const auto& sample : samples()) {
    // References, not a structured binding: CAPTURE's lambda cannot see those in Clang 14.
    const std::string& name = sample.first;
    const std::string& contents = sample.second;
    const std::filesystem::path file = dir / name;
    constexpr std::size_t kCuts = 40;
    for (std::size_t k = 0; k <= kCuts; ++k) {
      const std::size_t length = contents.size() * k / kCuts;
      CAPTURE(name);
      CAPTURE(length);
      check_outcome(file, contents.substr(0, length));
    }
  }
}

TEST_CASE("every mesh file with random bytes overwritten loads cleanly or fails naming it") {
  test::ScratchDir dir;
  std::mt19937 random(0xA3D);
  // A third of the damage is arbitrary bytes, a third plausible text (signs, separators,
  // keywords), which gets further into the parsers, and a third digits for digits, which
  // mostly still loads: changed counts, indices and coordinates.
  const std::string plausible = "0123456789-+.eE \t\n\r#/\\fvOFC";
  const std::string digits = "0123456789";
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> how_many(1, 8);
  for (const auto& sample : samples()) {
    // References, not a structured binding: CAPTURE's lambda cannot see those in Clang 14.
    const std::string& name = sample.first;
    const std::string& contents = sample.second;
    const std::filesystem::path file = dir / name;
    std::uniform_int_distribution<std::size_t> where(0, contents.size() - 1);
    std::uniform_int_distribution<std::size_t> pick(0, plausible.size() - 1);
    std::uniform_int_distribution<std::size_t> digit(0, digits.size() - 1);
    constexpr int kVariants = 200;
    for (int variant = 0; variant < kVariants; ++variant) {
      std::string damaged = contents;
      const int changes = how_many(random);
      for (int c = 0; c < changes; ++c) {
        char& target = damaged[where(random)];
        switch (variant % 3) {
          case 0:
            target = static_cast<char>(byte(random));
            break;
          case 1:
            target = plausible[pick(random)];
            break;
          default:
            if (target >= '0' && target <= '9') target = digits[digit(random)];
            break;
        }
      }
      CAPTURE(name);
      CAPTURE(variant);
      check_outcome(file, damaged);
    }
  }
}

}  // namespace a3d
