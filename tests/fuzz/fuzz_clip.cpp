// .a3d clips (parse_clip), both kinds. A clip the reader accepts must validate, and every
// track must sample (sample_track, what playback runs) at the ends of the range and past
// them, where extrapolation holds or cycles.
#include "animation/clip_io.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const a3d::Clip clip = a3d::parse_clip(std::string(a3d::fuzz::text_of(data, size)), "fuzz.a3d");
    if (!clip.validate().empty()) a3d::fuzz::inconsistent("a clip that does not validate");
    for (const a3d::Track& track : clip.tracks)
      for (const double frame : {double(clip.first_frame), double(clip.last_frame),
                                 double(clip.last_frame) + 1.5, double(clip.first_frame) - 7.25})
        a3d::sample_track(track, clip, frame);
  } catch (const a3d::TextFileError&) {
  }
  return 0;
}
