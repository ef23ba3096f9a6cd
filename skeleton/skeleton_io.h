// The .skel text format (documented in docs/formats.md): version line, joint table with
// parents before children, and the loop bones cut to make the hierarchy a tree. Version 2 adds
// each joint's rest frame (Skeleton::rest_rotations, an engine template's) and the joint
// labels; it is written only where there is one or the other, so other rigs stay version 1.
#pragma once

#include "engine/text_file.h"
#include "skeleton/joint_labels.h"
#include "skeleton/skeleton.h"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace a3d {

constexpr int kSkeletonFormatVersion = 2;

// `labels`, when given, must have one entry per joint.
std::string format_skeleton(const Skeleton& skeleton, const JointLabels* labels = nullptr);
// Strict: a malformed file raises TextFileError naming the line. Version 1 and 2 read; the
// labels a version 2 file holds go to `labels` (nullopt where it has none).
Skeleton parse_skeleton(std::string text, const std::filesystem::path& file,
                        std::optional<JointLabels>* labels = nullptr);

void write_skeleton(const std::filesystem::path& file, const Skeleton& skeleton,
                    const JointLabels* labels = nullptr);  // atomic
Skeleton read_skeleton(const std::filesystem::path& file,
                       std::optional<JointLabels>* labels = nullptr);

}  // namespace a3d
