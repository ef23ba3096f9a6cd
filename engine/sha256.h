// SHA-256 digests (OpenSSL's), for telling whether an input file changed since a batch rigged
// it: a batch's report keeps its input's digest, and an asset whose file still has it is
// skipped.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace a3d {

// 64 lower-case hex digits.
std::string sha256_hex(std::string_view bytes);
// The file's digest, read in pieces (a mesh may be large). Throws FileError (kBadInput).
std::string sha256_file_hex(const std::filesystem::path& file);

}  // namespace a3d
