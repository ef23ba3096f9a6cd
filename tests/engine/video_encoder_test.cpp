// AVI export: what ffprobe finds in the file is what was asked for; a stopped export leaves
// nothing behind.
#include "engine/media/video_encoder.h"
#include "engine/file_io.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>

namespace a3d {
namespace {

std::string output_of(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  REQUIRE(pipe);
  std::array<char, 4096> buffer;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe.get()))
    out.append(buffer.data(), n);
  return out;
}

// A square sweeping across a gradient: every frame differs from the one before.
std::vector<std::uint8_t> test_frame(int width, int height, int index) {
  std::vector<std::uint8_t> rgba(std::size_t(width) * std::size_t(height) * 4);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
      const bool square = std::abs(x - (index * 7) % width) < 12 && std::abs(y - height / 2) < 12;
      p[0] = square ? 255 : std::uint8_t(x * 255 / width);
      p[1] = square ? 255 : std::uint8_t(y * 255 / height);
      p[2] = 90;
      p[3] = 255;
    }
  return rgba;
}

nlohmann::json probe(const std::filesystem::path& file) {
  return nlohmann::json::parse(output_of(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,avg_frame_rate,nb_read_frames:format=format_name -of json '" +
      file.string() + "'"));
}

std::size_t distinct_frames(const std::filesystem::path& file) {
  std::istringstream lines(output_of("ffmpeg -v error -i '" + file.string() + "' -f framemd5 -"));
  std::set<std::string> hashes;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#') hashes.insert(line.substr(line.rfind(',') + 1));
  return hashes.size();
}

TEST_CASE("MPEG-4 Part 2 is offered first, and every offered codec writes a valid AVI") {
  const auto codecs = list_avi_codecs();
  REQUIRE(!codecs.empty());
  CHECK(codecs.front().name == "mpeg4");
  bool has_lossless = false, has_mjpeg = false;
  for (const auto& c : codecs) {
    has_lossless |= c.lossless;
    has_mjpeg |= c.name == "mjpeg";
  }
  CHECK(has_lossless);
  CHECK(has_mjpeg);

  test::ScratchDir dir;
  for (const auto& codec : codecs) {
    CAPTURE(codec.name);
    VideoSettings settings;
    settings.width = 160;
    settings.height = 96;
    settings.frame_rate = 25.0;
    settings.codec = codec.name;
    const auto file = dir / (codec.name + ".avi");
    VideoEncoder encoder(file, settings);
    for (int i = 0; i < 30; ++i) encoder.add_frame(test_frame(160, 96, i).data());
    encoder.finish();
    const auto info = probe(file);
    CHECK(info.at("format").at("format_name") == "avi");
    const auto& stream = info.at("streams").at(0);
    CHECK(stream.at("codec_name") == (codec.name == "libx264"     ? "h264"
                                      : codec.name == "msmpeg4v2" ? "msmpeg4v2"
                                                                  : codec.name));
    CHECK(stream.at("width") == 160);
    CHECK(stream.at("height") == 96);
    CHECK(stream.at("avg_frame_rate") == "25/1");
    CHECK(stream.at("nb_read_frames") == "30");  // the encoder was flushed: no frame lost
    CHECK(distinct_frames(file) >= 25);
  }
}

TEST_CASE("quality and frame rate are what was asked") {
  test::ScratchDir dir;
  VideoSettings small, large;
  small.width = large.width = 320;
  small.height = large.height = 240;
  small.quality = 5;
  large.quality = 100;
  small.frame_rate = large.frame_rate = 29.97;
  for (auto* settings : {&small, &large}) {
    VideoEncoder encoder(dir / (settings == &small ? "small.avi" : "large.avi"), *settings);
    for (int i = 0; i < 12; ++i) encoder.add_frame(test_frame(320, 240, i).data());
    encoder.finish();
  }
  CHECK(std::filesystem::file_size(dir / "small.avi") <
        std::filesystem::file_size(dir / "large.avi"));
  CHECK(probe(dir / "small.avi").at("streams").at(0).at("avg_frame_rate") == "2997/100");
}

TEST_CASE("a stopped export leaves nothing under the name, and what was there survives") {
  test::ScratchDir dir;
  test::write_text(dir / "take.avi", "the previous take");
  VideoSettings settings;
  settings.width = 64;
  settings.height = 64;
  {
    VideoEncoder encoder(dir / "take.avi", settings);
    for (int i = 0; i < 5; ++i) encoder.add_frame(test_frame(64, 64, i).data());
    encoder.abort();
  }
  {
    VideoEncoder encoder(dir / "take.avi", settings);
    encoder.add_frame(test_frame(64, 64, 0).data());
  }  // destroyed unfinished, as when an export throws
  CHECK(read_file(dir / "take.avi") == "the previous take");
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  CHECK(files == 1);  // no temporary file left beside it
}

TEST_CASE("bad settings are refused in words") {
  VideoSettings odd;
  odd.width = 641;
  CHECK(check_video_settings(odd).find("must be even") != std::string::npos);
  VideoSettings unknown;
  unknown.codec = "vp9000";
  CHECK(check_video_settings(unknown).find("codec 'vp9000'") != std::string::npos);
  test::ScratchDir dir;
  CHECK_THROWS_AS(VideoEncoder(dir / "x.avi", odd), VideoError);
  CHECK_THROWS_AS(VideoEncoder(dir / "missing-folder" / "x.avi", VideoSettings{}), VideoError);
}

}  // namespace
}  // namespace a3d
