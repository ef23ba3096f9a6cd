#include "tests/test_support.h"

#include <unistd.h>
#include <atomic>
#include <fstream>
#include <random>
#include <stdexcept>

namespace a3d::test {

std::filesystem::path shared_dir() {
  return ANIMATE3D_SHARED_DIR;
}
std::filesystem::path shared_mesh(const std::string& name) {
  return shared_dir() / "meshes" / name;
}
std::filesystem::path source_dir() {
  return ANIMATE3D_SOURCE_DIR;
}
std::filesystem::path assimp_model(const std::string& relative) {
  return std::filesystem::path(ANIMATE3D_ASSIMP_MODELS_DIR) / relative;
}

ScratchDir::ScratchDir() {
  static std::atomic<int> counter{0};
  std::random_device seed;
  path_ = std::filesystem::temp_directory_path() /
          ("animate3d-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
           std::to_string(seed()));
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

void write_text(const std::filesystem::path& file, const std::string& contents) {
  std::ofstream out(file, std::ios::binary);
  out << contents;
  if (!out) throw std::runtime_error("cannot write test fixture " + file.string());
}

}  // namespace a3d::test
