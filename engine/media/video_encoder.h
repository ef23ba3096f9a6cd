// AVI files from RGBA frames, through FFmpeg's libavformat and libavcodec.
//
// The encoder writes to a temporary file beside the target and renames it over the target
// only in finish(), after the encoder has been flushed (no frame lost) and the index written:
// an export that fails or is cancelled leaves nothing under the chosen name, and never
// half a file. Sizes must be even (the 4:2:0 codecs need it); the caller picks them.
#pragma once

#include "engine/error.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace a3d {

class VideoError : public Error {
 public:
  explicit VideoError(const std::string& what) : Error(ErrorKind::kCannotWrite, what) {}
};

struct VideoCodecInfo {
  std::string name;         // as --codec takes it: "mpeg4", "mjpeg", "ffv1", ...
  std::string description;  // FFmpeg's long name
  bool lossless = false;
};

// The encoders this FFmpeg has that an AVI file can hold, from the ones Animate3D offers
// (MPEG-4 Part 2 first, the default).
std::vector<VideoCodecInfo> list_avi_codecs();
constexpr const char* kDefaultVideoCodec = "mpeg4";

struct VideoSettings {
  int width = 1280;
  int height = 720;
  double frame_rate = 24.0;
  std::string codec = kDefaultVideoCodec;
  int quality = 80;  // 1 (smallest) to 100 (best); lossless codecs ignore it
};

// Empty when the settings can be encoded, else what is wrong, for the user (FFmpeg's libraries
// missing included). list_avi_codecs and the encoder throw SharedLibraryError for that.
std::string check_video_settings(const VideoSettings& settings);

// Time spent per phase, in milliseconds, for the export benchmark.
struct VideoEncoderTimings {
  double conversion_ms = 0.0;  // RGBA to the codec's pixel format
  double encoding_ms = 0.0;    // the codec and the container
};

class VideoEncoder {
 public:
  // Throws VideoError (codec missing, file not creatable, bad settings).
  VideoEncoder(const std::filesystem::path& file, const VideoSettings& settings);
  ~VideoEncoder();  // without finish(): the temporary file is removed
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // One frame, rows top to bottom, 4 bytes a pixel, width x height of the settings.
  void add_frame(const std::uint8_t* rgba);
  // Flushes the encoder, writes the index and moves the file into place. Throws VideoError.
  void finish();
  // Stops and removes the temporary file (also what the destructor does if not finished).
  void abort();

  int frames_written() const;
  const VideoEncoderTimings& timings() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace a3d
