// AVI export speed: a 1280x720, 300-frame animation of man.off (rigged at the defaults, every
// joint keyed every 10 frames), recorded with the application's VideoExport, split into pose,
// render, read-back, conversion and encoding; beside it FFmpeg's own encoder on the very same
// frames (written raw, then `ffmpeg -f rawvideo ... -c:v CODEC` timed), the limit the
// encoding is measured against. It draws in `render`'s context (app/gui/render_context.h):
// GLX under X, EGL with DISPLAY unset; the first line says which.
//
//   build/bin/bench_export [meshes dir] [--frames N] [--codec NAME]
#include "animation/clip.h"
#include "app/gui/render_context.h"
#include "app/gui/video_export.h"
#include "engine/file_io.h"
#include "engine/loaded_mesh.h"
#include "engine/media/video_encoder.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/rig.h"
#include "tests/bench/bench_clips.h"
#include "tests/bench/bench_support.h"

#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

namespace a3d {
namespace {

int run(const std::string& meshes, int frames, const std::string& codec) {
  MeshWarnings warnings;
  const std::filesystem::path file = bench::meshes_dir(meshes) / "man.off";
  LoadedMesh mesh = load_mesh(file);
  const RigResult rig = RigJob{&mesh.raw, RigParams{}}.Run();
  const Clip clip = bench::random_clip(rig.skeleton, frames, 10, 25.0, 3);

  std::unique_ptr<RenderContext> context;
  try {
    context = RenderContext::open(render_platforms_for(std::getenv("DISPLAY")));
  } catch (const RenderContextError& error) {
    std::fprintf(stderr, "bench_export: %s\n", error.what());
    return 1;
  }
  std::printf("%s\n\n", context->description().c_str());

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "animate3d-bench-export";
  std::filesystem::create_directories(dir);
  VideoExportJob job;
  job.mesh = &mesh;
  job.skeleton = &rig.skeleton;
  job.weights = &rig.weights;
  job.clip = &clip;
  job.file = dir / "ours.avi";
  job.video.width = 1280;
  job.video.height = 720;
  job.video.codec = codec;
  job.first_frame = 1;
  job.last_frame = frames;
  OrbitCamera camera;
  camera.frame(compute_bounding_box(mesh.raw.positions), 1280.0f / 720.0f);
  job.camera = camera.pose();

  Stopwatch start;
  VideoExport video(job);
  video.finish();
  const double ours_s = start.elapsed_seconds();
  const VideoExportTimings t = video.timings();

  // The same frames for FFmpeg's encoder alone: rendered again into an uncompressed AVI and
  // decoded to raw RGBA, so FFmpeg reads exactly what ours encoded (from the page cache).
  {
    VideoExportJob lossless = job;
    lossless.file = dir / "frames.avi";
    lossless.video.codec = "rawvideo";
    VideoExport again(lossless);
    again.finish();
  }
  const std::string decode = "ffmpeg -v error -y -i '" + (dir / "frames.avi").string() +
                             "' -f rawvideo -pix_fmt rgba '" + (dir / "frames.rgba").string() + "'";
  if (std::system(decode.c_str()) != 0) return 1;
  // Our encoder alone on those frames, nothing else running: what to set beside FFmpeg's.
  double encoder_alone_s = 0.0;
  {
    const std::string frames_data = read_file(dir / "frames.rgba");
    const std::size_t frame_bytes = 1280u * 720u * 4u;
    start.restart();
    VideoEncoder encoder(dir / "alone.avi", job.video);
    for (std::size_t offset = 0; offset + frame_bytes <= frames_data.size(); offset += frame_bytes)
      encoder.add_frame(reinterpret_cast<const std::uint8_t*>(frames_data.data() + offset));
    encoder.finish();
    encoder_alone_s = start.elapsed_seconds();
  }
  const int qscale = 2 + 29 * (100 - job.video.quality) / 99;
  const std::string encode =
      "ffmpeg -v error -y -f rawvideo -pix_fmt rgba -s 1280x720 -r 24 -i '" +
      (dir / "frames.rgba").string() + "' -c:v " + codec +
      (codec == "mpeg4" || codec == "mjpeg" ? " -q:v " + std::to_string(qscale) : "") +
      " -threads 1 '" + (dir / "ffmpeg.avi").string() + "'";
  start.restart();
  if (std::system(encode.c_str()) != 0) return 1;
  const double ffmpeg_s = start.elapsed_seconds();
  const std::string encode_all =
      "ffmpeg -v error -y -f rawvideo -pix_fmt rgba -s 1280x720 -r 24 -i '" +
      (dir / "frames.rgba").string() + "' -c:v " + codec +
      (codec == "mpeg4" || codec == "mjpeg" ? " -q:v " + std::to_string(qscale) : "") + " '" +
      (dir / "ffmpeg.avi").string() + "'";
  start.restart();
  if (std::system(encode_all.c_str()) != 0) return 1;
  const double ffmpeg_threads_s = start.elapsed_seconds();

  const double n = frames;
  std::printf("| %s, %d frames 1280x720 | ms a frame |\n|---|---:|\n", codec.c_str(), frames);
  std::printf("| pose and skinning | %.2f |\n", t.pose_ms / n);
  std::printf("| render (llvmpipe) | %.2f |\n", t.render_ms / n);
  std::printf("| read-back | %.2f |\n", t.readback_ms / n);
  std::printf("| conversion (worker thread) | %.2f |\n", t.conversion_ms / n);
  std::printf("| encoding (worker thread) | %.2f |\n", t.encoding_ms / n);
  std::printf("\n| whole export | frames/s |\n|---|---:|\n");
  std::printf("| ours, end to end | %.1f |\n", n / ours_s);
  std::printf("| ours, conversion + encoding during the export (beside the renderer) | %.1f |\n",
              1000.0 * n / (t.conversion_ms + t.encoding_ms));
  std::printf("| ours, the encoder alone on the same frames (one thread) | %.1f |\n",
              n / encoder_alone_s);
  std::printf("| FFmpeg command line, same frames, one thread | %.1f |\n", n / ffmpeg_s);
  std::printf("| FFmpeg command line, same frames, its default threads | %.1f |\n",
              n / ffmpeg_threads_s);
  std::printf("\nsizes: ours %ju bytes, FFmpeg %ju bytes\n",
              std::uintmax_t(std::filesystem::file_size(job.file)),
              std::uintmax_t(std::filesystem::file_size(dir / "ffmpeg.avi")));
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace
}  // namespace a3d

int main(int argc, char** argv) {
  std::string meshes, codec = "mpeg4";
  int frames = 300;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--frames" && i + 1 < argc)
      frames = std::max(2, std::atoi(argv[++i]));
    else if (arg == "--codec" && i + 1 < argc)
      codec = argv[++i];
    else
      meshes = arg;
  }
  try {
    return a3d::run(meshes, frames, codec);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_export: %s\n", error.what());
    return 1;
  }
}
