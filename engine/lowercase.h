// Case folding for what the program compares without case: file extensions, the words of
// scripts and commands, joint and clip names. ASCII only, whatever the locale, so the same
// name folds the same way on every machine.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace a3d {

// `text` with A-Z made a-z; every other byte kept.
std::string lowercase(std::string_view text);

// The file's last extension with its dot, in lower case (".OBJ" -> ".obj"); "" for none.
std::string lowercase_extension(const std::filesystem::path& file);

}  // namespace a3d
