// SHA-256 (FIPS 180-4), for telling whether an input file changed since a batch rigged it: a
// batch's report keeps its input's digest, and an asset whose file still has it is skipped.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace a3d {

// Digests bytes given in any number of pieces; digest() may be called once, at the end.
class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes);
  std::array<std::uint8_t, 32> digest();

 private:
  void compress(const std::uint8_t* block);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> block_{};
  std::size_t filled_ = 0;
  std::uint64_t length_ = 0;  // bytes so far
};

// 64 lower-case hex digits.
std::string sha256_hex(std::string_view bytes);
// The file's digest, read in pieces (a mesh may be large). Throws FileError (kBadInput).
std::string sha256_file_hex(const std::filesystem::path& file);

}  // namespace a3d
