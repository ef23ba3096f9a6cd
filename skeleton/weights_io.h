// The .weights text format (docs/formats.md): per vertex up to four (joint, weight) pairs,
// joints named as in the skeleton, so a file stays valid for a skeleton whose joints were
// reordered and fails clearly for one that lacks them.
#pragma once

#include "engine/text_file.h"
#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

#include <filesystem>
#include <string>

namespace a3d {

constexpr int kWeightsFormatVersion = 1;

std::string format_skin_weights(const SkinWeights& weights, const Skeleton& skeleton);
// Strict: a malformed file, a joint the skeleton lacks, or weights that do not sum to 1
// raise TextFileError naming the line.
SkinWeights parse_skin_weights(std::string text, const std::filesystem::path& file,
                               const Skeleton& skeleton);

void write_skin_weights(const std::filesystem::path& file, const SkinWeights& weights,
                        const Skeleton& skeleton);  // atomic
SkinWeights read_skin_weights(const std::filesystem::path& file, const Skeleton& skeleton);

}  // namespace a3d
