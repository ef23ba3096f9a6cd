// Skeleton plus skin weights (RigJob with stage 7) on every shared mesh, and skinning
// throughput (linear blend and dual quaternions) on the result; then, for man.off, what a
// player spends per frame: evaluating a key-frame clip of every joint at a random frame
// (a scrubbing user), the skinning transforms, and skinning. Prints Markdown.
//
//   bench_skinning [meshes dir] [--runs N]
//
// Pinocchio (Baran and Popovic 2007), the peer the weights issue names, is not packaged for
// Debian; its figures on this machine come from the issue (elephant.off 3.4 s, armadillo.off
// 6.1 s, man.off fails) and the table shows our time against them.
#include "animation/clip.h"
#include "animation/pose.h"
#include "animation/skinning.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/rig.h"
#include "tests/bench/bench_clips.h"
#include "tests/bench/bench_support.h"

#include <cstdio>
#include <map>
#include <random>
#include <string>

namespace a3d {
namespace {

const std::map<std::string, std::string> kPinocchioSeconds = {
    {"elephant.off", "3.4"}, {"armadillo.off", "6.1"}, {"man.off", "fails"}};

int run(const std::string& meshes, int runs) {
  std::printf(
      "| mesh | vertices | joints | influences | skeleton ms | weights ms | total ms | "
      "Pinocchio s | Pinocchio / ours | LBS Mvert/s | DQS Mvert/s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& file : bench::mesh_files(bench::meshes_dir(meshes))) {
    std::fprintf(stderr, "bench_skinning: %s\n", file.filename().c_str());
    MeshWarnings warnings;
    const RawMesh mesh = read_raw_mesh(file, warnings);
    std::vector<double> total, weights;
    RigResult rig;
    for (int r = 0; r < runs; ++r) {
      rig = RigJob{&mesh, RigParams{}}.Run();
      total.push_back(rig.total_ms);
      weights.push_back(rig.stage_ms[int(RigStage::kWeights)]);
    }
    // A pose with every joint turned a little, as an animation frame has.
    std::mt19937 random(7);
    std::uniform_real_distribution<double> angle(-30.0, 30.0);
    Pose pose = Pose::rest(rig.skeleton);
    for (auto& local : pose.local)
      local.rotation = rotation_from_euler_degrees({angle(random), angle(random), angle(random)});
    const auto transforms = compute_skinning_transforms(rig.skeleton, pose);
    auto throughput = [&](SkinningMethod method) {
      std::vector<double> ms;
      for (int r = 0; r < 9; ++r) {
        const Stopwatch start;
        const auto posed = skin_positions(mesh.positions, rig.weights, transforms, method);
        ms.push_back(start.elapsed_ms());
        if (posed.empty()) std::abort();
      }
      return double(mesh.positions.size()) / (bench::median(ms) * 1e3);  // million a second
    };
    const double ours_ms = bench::median(total);
    const std::string name = file.filename().string();
    const auto peer = kPinocchioSeconds.find(name);
    std::string peer_s = "-", ratio = "-";
    if (peer != kPinocchioSeconds.end()) {
      peer_s = peer->second;
      if (peer_s != "fails") {
        char text[32];
        std::snprintf(text, sizeof text, "%.0fx", std::stod(peer_s) * 1000.0 / ours_ms);
        ratio = text;
      } else {
        ratio = "ours works";
      }
    }
    std::printf("| %s | %zu | %zu | %d | %.1f | %.1f | %.1f | %s | %s | %.1f | %.1f |\n",
                name.c_str(), mesh.positions.size(), rig.skeleton.joints.size(),
                rig.weights_report.influences, ours_ms - bench::median(weights),
                bench::median(weights), ours_ms, peer_s.c_str(), ratio.c_str(),
                throughput(SkinningMethod::kLinear), throughput(SkinningMethod::kDualQuaternion));
  }
  return 0;
}

// A clip keying every joint every 6 frames over 240 frames, sampled at random frames.
int player(const std::string& meshes) {
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(bench::meshes_dir(meshes) / "man.off", warnings);
  const RigResult rig = RigJob{&mesh, RigParams{}}.Run();
  const Clip clip = bench::random_clip(rig.skeleton, 240, 6, 40.0, 11);
  std::mt19937 random(12);
  const BoundClip bound = bind_clip(clip, rig.skeleton);
  std::uniform_real_distribution<double> when(1.0, 240.0);
  Pose pose;
  std::printf(
      "\n| man.off, per frame | evaluate pose ms | transforms ms | LBS ms | DQS ms | frames/s "
      "(LBS) | frames/s (DQS) |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  std::vector<double> evaluate, transforms_ms, lbs, dqs;
  for (int r = 0; r < 200; ++r) {
    Stopwatch t0;
    evaluate_pose(bound, when(random), pose);
    evaluate.push_back(t0.elapsed_ms());
    t0.restart();
    const auto transforms = compute_skinning_transforms(rig.skeleton, pose);
    transforms_ms.push_back(t0.elapsed_ms());
    t0.restart();
    auto posed = skin_positions(mesh.positions, rig.weights, transforms, SkinningMethod::kLinear);
    lbs.push_back(t0.elapsed_ms());
    t0.restart();
    posed =
        skin_positions(mesh.positions, rig.weights, transforms, SkinningMethod::kDualQuaternion);
    dqs.push_back(t0.elapsed_ms());
  }
  const double e = bench::median(evaluate), t = bench::median(transforms_ms),
               l = bench::median(lbs), d = bench::median(dqs);
  std::printf("| %zu vertices, %zu joints, %zu keys | %.3f | %.3f | %.3f | %.3f | %.0f | %.0f |\n",
              mesh.positions.size(), rig.skeleton.joints.size(), clip.key_count(), e, t, l, d,
              1000.0 / (e + t + l), 1000.0 / (e + t + d));
  return 0;
}

}  // namespace
}  // namespace a3d

int main(int argc, char** argv) {
  std::string meshes;
  int runs = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--runs" && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else
      meshes = arg;
  }
  const int status = a3d::run(meshes, runs);
  return status != 0 ? status : a3d::player(meshes);
}
