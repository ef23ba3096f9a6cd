// Paths and scratch space shared by the tests.
#pragma once

#include <filesystem>
#include <string>

namespace a3d::test {

// Real meshes, bad inputs and a capture, gathered from Debian packages when the build is
// configured (tests/test_data.cmake): meshes/ (CGAL's data set), badinput/, motion/.
std::filesystem::path test_data_dir();
std::filesystem::path test_mesh(const std::string& name);  // test_data_dir()/meshes/name
// A file of assimp's test models (game characters with rigs), e.g. "X/BCN_Epileptic.X".
std::filesystem::path assimp_model(const std::string& relative);
std::filesystem::path source_dir();

// A fresh empty directory for one test, removed when the object goes away.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Writes `contents` to `file` (plain, not atomic: test fixtures only).
void write_text(const std::filesystem::path& file, const std::string& contents);

}  // namespace a3d::test
