// The .skel text format (documented in docs/formats.md): version line, joint table with
// parents before children, and the loop bones cut to make the hierarchy a tree.
#pragma once

#include "engine/text_file.h"
#include "skeleton/skeleton.h"

#include <filesystem>
#include <string>
#include <string_view>

namespace a3d {

constexpr int kSkeletonFormatVersion = 1;

std::string format_skeleton(const Skeleton& skeleton);
// Strict: a malformed file raises TextFileError naming the line.
Skeleton parse_skeleton(std::string text, const std::filesystem::path& file);

void write_skeleton(const std::filesystem::path& file, const Skeleton& skeleton);  // atomic
Skeleton read_skeleton(const std::filesystem::path& file);

}  // namespace a3d
