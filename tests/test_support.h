// Paths and scratch space shared by the tests.
#pragma once

#include <filesystem>
#include <string>

namespace a3d::test {

// ../shared beside the checkout: real meshes, bad inputs, references.
std::filesystem::path shared_dir();
std::filesystem::path shared_mesh(const std::string& name);  // shared_dir()/meshes/name
std::filesystem::path source_dir();
// A model of Debian's assimp-testmodels (/usr/share/assimp/models/relative): real game
// characters in the scene formats, installed by .ci/install-deps.
std::filesystem::path assimp_model(const std::string& relative);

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
