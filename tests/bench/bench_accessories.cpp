// bench_accessories: accessory weights taken from the nearest body surface (transfer_skin_weights)
// for many accessory vertices, on the bounding-box tree and, for a sample, by visiting every
// triangle as a tree-less search would; and the rest-pose collisions of a prop.
//
//   cmake --build build -j2 --target bench_accessories && ./build/bin/bench_accessories
//
// The body is man.off (17 495 vertices, 34 986 triangles) rigged at the defaults; the
// accessory vertices are points strewn over its skin, each lifted off it by 2-10 mm along
// the nearest triangle's normal, as a suit, straps and hair would lie.
#include "engine/mesh_io.h"
#include "engine/mesh_parts.h"
#include "engine/mesh_queries.h"
#include "skeleton/part_roles.h"
#include "skeleton/rig.h"
#include "tests/bench/bench_support.h"
#include "tests/synthetic_meshes.h"

#include <glm/geometric.hpp>

#include <cstdio>
#include <random>
#include <thread>

using namespace a3d;

namespace {

// A spear held off its middle: twelve sides, ends capped.
RawMesh stick_through(const glm::vec3& grip) {
  return test::make_cylinder(grip - glm::vec3(0, 0.3f, 0), grip + glm::vec3(0, 0.45f, 0), 0.007f,
                             12);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path meshes = bench::meshes_dir(argc > 1 ? argv[1] : "");
  MeshWarnings warnings;
  const RawMesh man = read_raw_mesh(meshes / "man.off", warnings);
  RigParams params;
  params.fingers = FingerMode::kOff;
  const RigResult rig = RigJob{&man, params}.Run();
  std::printf("body: man.off, %zu vertices, %zu triangles; %u hardware threads\n\n",
              man.positions.size(), man.triangles.size(), std::thread::hardware_concurrency());

  std::printf(
      "| accessory vertices | threads | tree ms | per vertex us | every triangle ms (est.) |\n");
  std::printf("|---:|---:|---:|---:|---:|\n");
  std::vector<int> surface(man.triangles.size());
  for (std::size_t t = 0; t < surface.size(); ++t) surface[t] = int(t);
  for (const std::size_t count : {std::size_t(10000), std::size_t(100000)}) {
    std::mt19937 random(20261222);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    RawMesh dressed = man;
    std::vector<int> targets;
    for (std::size_t i = 0; i < count; ++i) {
      const auto& t = man.triangles[std::size_t(random() % man.triangles.size())];
      double u = unit(random), v = unit(random);
      if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
      const glm::dvec3 a(man.positions[std::size_t(t[0])]), b(man.positions[std::size_t(t[1])]),
          c(man.positions[std::size_t(t[2])]);
      const glm::dvec3 normal = glm::normalize(glm::cross(b - a, c - a));
      const glm::dvec3 p = a + u * (b - a) + v * (c - a) + (0.002 + 0.008 * unit(random)) * normal;
      targets.push_back(int(dressed.positions.size()));
      dressed.positions.emplace_back(p);
    }
    SkinWeights weights = rig.weights;
    weights.vertices.resize(dressed.positions.size());
    for (const unsigned threads : {1u, 0u}) {
      const double ms = bench::median_ms(
          3, [&] { transfer_skin_weights(dressed, surface, targets, weights, threads); });
      // Visiting every triangle for a thousand of them, scaled: what no tree would cost.
      double brute_ms = 0.0;
      if (threads == 1) {
        const Stopwatch watch;
        double sink = 0.0;
        for (std::size_t i = 0; i < 1000; ++i)
          sink += distance_to_surface(man, glm::dvec3(dressed.positions[std::size_t(targets[i])]));
        brute_ms = watch.elapsed_ms() * double(count) / 1000.0;
        if (sink < 0.0) std::printf("?");
      }
      std::printf("| %zu | %s | %.1f | %.2f | %s |\n", count,
                  threads == 0 ? "all" : std::to_string(threads).c_str(), ms,
                  1000.0 * ms / double(count),
                  threads == 1 ? std::to_string(int(brute_ms)).c_str() : "-");
    }
  }

  // A spear through the right hand: its rest-pose collisions.
  int hand = -1;
  for (int v = 0; v < int(man.positions.size()); ++v) {
    const glm::vec3& p = man.positions[std::size_t(v)];
    if (std::abs(p.z) < 0.05f && (hand < 0 || p.x > man.positions[std::size_t(hand)].x)) hand = v;
  }
  RawMesh held = man;
  const RawMesh stick =
      stick_through(man.positions[std::size_t(hand)] - glm::vec3(0.015f, 0.0f, 0.0f));
  const int offset = int(held.positions.size());
  held.positions.insert(held.positions.end(), stick.positions.begin(), stick.positions.end());
  for (auto t : stick.triangles)
    held.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const MeshParts parts = find_mesh_parts(held);
  const int prop = parts.part_of_triangle.back();
  std::vector<int> collisions;
  const double collide_ms =
      bench::median_ms(5, [&] { collisions = find_part_collisions(held, parts, prop); });
  std::printf(
      "\nprop collisions (a spear through the hand, %zu triangles against %zu): %.1f ms, "
      "%zu part(s)\n",
      stick.triangles.size(), man.triangles.size(), collide_ms, collisions.size());
  return 0;
}
