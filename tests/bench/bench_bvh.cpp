// Times the BVH reader on the CMU capture 01_01 (from the test data, tests/test_data.cmake) and
// on captures of a given length made from its motion lines in memory, and the evaluation of
// every joint's position at every frame. Prints a Markdown table.
// Usage: bench_bvh [test-data dir or a .bvh file]
#include "animation/bvh.h"
#include "animation/retarget.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "engine/text_file.h"
#include "skeleton/rig.h"
#include "tests/bench/bench_support.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

constexpr int kRuns = 7;

// The capture's hierarchy with `frames` motion lines, its own taken in turn (repeated from
// the first when it has fewer).
std::string capture_of_length(const std::string& text, int frames) {
  const std::size_t motion = text.find("MOTION");
  std::size_t start = motion;
  for (int line = 0; line < 3; ++line)
    start = text.find('\n', start) + 1;  // MOTION, Frames:, Frame Time:
  std::vector<std::string> lines;
  for (std::size_t at = start; at < text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    if (end > at) lines.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  const std::size_t time_line = text.find("Frame Time:", motion);
  std::string out = text.substr(0, motion) + "MOTION\nFrames: " + std::to_string(frames) + "\n" +
                    text.substr(time_line, start - time_line);
  for (int f = 0; f < frames; ++f) out += lines[std::size_t(f) % lines.size()] + '\n';
  return out;
}

void print_row(const std::string& label, const std::string& text,
               const std::filesystem::path* file) {
  const a3d::BvhMotion probe = a3d::parse_bvh(text, label);
  const double parse_ms = a3d::bench::median_ms(kRuns, [&] { a3d::parse_bvh(text, label); });
  const double read_ms = file ? a3d::bench::median_ms(kRuns, [&] { a3d::read_bvh(*file); }) : 0.0;
  const double pose_ms = a3d::bench::median_ms(kRuns, [&] {
    for (int f = 0; f < probe.frame_count; ++f) a3d::bvh_joint_positions(probe, f);
  });
  const double mb = double(text.size()) / (1024.0 * 1024.0);
  char read[32] = "-";
  if (file) std::snprintf(read, sizeof read, "%.2f", read_ms);
  std::printf("| %s | %d | %d | %zu | %.2f | %.2f | %s | %.0f | %.2f |\n", label.c_str(),
              probe.frame_count, int(probe.joints.size()), probe.values.size(), mb, parse_ms, read,
              mb / (parse_ms / 1000.0), pose_ms);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path given = argc > 1 ? argv[1] : ANIMATE3D_TEST_DATA_DIR;
  const std::filesystem::path file =
      given.extension() == ".bvh" ? given : given / "motion" / "01_01.bvh";
  std::string text;
  try {
    text = a3d::read_text_file(file);
    a3d::parse_bvh(text, file);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_bvh: %s\n", error.what());
    return 1;
  }
  std::printf("Median of %d runs, milliseconds; %s\n\n", kRuns, file.c_str());
  std::printf(
      "| capture | frames | joints (End Sites too) | numbers | MiB | parse ms | read_bvh ms | "
      "parse MiB/s | every joint at every frame ms |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  print_row(file.filename().string(), text, &file);
  for (int frames : {2000, 20000})
    print_row(std::to_string(frames) + " frames of its lines", capture_of_length(text, frames),
              nullptr);
  std::printf("\nparse: parse_bvh on the text in memory; read_bvh: the file read and parsed.\n");

  // Retargeting onto man.off's rig (rigged here at the defaults, without weights): labelling
  // both skeletons and mapping them, then the clip for a 2000-frame capture.
  const std::filesystem::path man =
      (given.extension() == ".bvh" ? std::filesystem::path(ANIMATE3D_TEST_DATA_DIR) : given) /
      "meshes" / "man.off";
  a3d::MeshWarnings warnings;
  const a3d::RawMesh mesh = a3d::read_raw_mesh(man, warnings);
  a3d::RigParams params;
  params.skin_weights = false;
  const a3d::Skeleton skeleton = a3d::RigJob{&mesh, params}.Run().skeleton;
  const a3d::BvhMotion take = a3d::parse_bvh(capture_of_length(text, 2000), "2000 frames");
  const glm::dvec3 up(0.0, 0.0, 1.0);  // man.off stands on Z
  a3d::JointLabels ours, theirs;
  a3d::RetargetMapping mapping;
  const double map_ms = a3d::bench::median_ms(kRuns, [&] {
    ours = a3d::label_joints(skeleton, {up, false});
    theirs = a3d::label_capture(take);
    mapping = a3d::map_capture(skeleton, ours, take, theirs);
  });
  const a3d::RetargetJob job{&skeleton, &ours, up, &take, &mapping};
  a3d::Clip clip;
  const double run_ms = a3d::bench::median_ms(kRuns, [&] { clip = job.Run(); });
  a3d::RetargetReport report;
  job.Run({}, &report);
  std::printf(
      "\n| retarget onto man.off (%zu joints) | frames | label and map ms | clip ms | "
      "with the report ms | mean bone angle |\n|---|---:|---:|---:|---:|---:|\n",
      skeleton.joints.size());
  const double report_ms = a3d::bench::median_ms(kRuns, [&] { job.Run({}, &report); });
  std::printf("| 2000 frames of %s | %d | %.2f | %.1f | %.1f | %.2f deg |\n",
              file.filename().c_str(), clip.frame_count(), map_ms, run_ms, report_ms,
              report.mean_bone_angle_deg);
  return 0;
}
