// Animate3D2 (.a3d) animation files, in the thesis's two kinds (docs/formats.md):
//   key frames  keys only, each with the interpolation of the span after it;
//   frames      a pose for every frame of the range, every joint, in frame order.
// Text, versioned, the frame number at the left of every record, joints by name. Readers are
// strict (TextFileError naming the line); writers are atomic and exact (numbers read back bit
// for bit).
#pragma once

#include "animation/clip.h"
#include "engine/text_file.h"

#include <filesystem>
#include <string>

namespace a3d {

constexpr int kClipFormatVersion = 1;

enum class ClipFileKind { kKeyFrames, kFrames };
const char* clip_file_kind_name(ClipFileKind kind);  // "keyframes", "frames"

// kFrames writes bake_clip(clip) when the clip is not already a key at every frame.
std::string format_clip(const Clip& clip, ClipFileKind kind);
Clip parse_clip(std::string text, const std::filesystem::path& file, ClipFileKind* kind = nullptr);

void write_clip(const std::filesystem::path& file, const Clip& clip, ClipFileKind kind);
Clip read_clip(const std::filesystem::path& file, ClipFileKind* kind = nullptr);

}  // namespace a3d
