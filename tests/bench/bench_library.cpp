// bench_library: how long the skeleton library takes to answer against 1000 stored models,
// next to the full pipeline on the same mesh.
//
// The library is made from the shared meshes (elephant, cow, man, hand, dino, homer,
// armadillo), each rigged once, under random rotations, translations and scales, stretched
// 2-5% along random axes and every vertex nudged by up to 0.1% of the size, so no entry is an
// exact copy. Per query mesh it times: the descriptor, loading every entry from SQLite, the
// ranking and decision (plan_from_library, the inside check included), and RigJob with skin
// weights at the default resolution. Usage: bench_library [MESHES_DIR] [ENTRIES]
#include "app/document/skeleton_library_store.h"
#include "bench_support.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_library.h"

#include <unistd.h>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <random>

using namespace a3d;
namespace {

glm::mat4 random_variant(std::mt19937& rng, float size) {
  std::normal_distribution<float> normal;
  const glm::quat q = glm::normalize(glm::quat(normal(rng), normal(rng), normal(rng), normal(rng)));
  std::uniform_real_distribution<float> shift(-5.0f * size, 5.0f * size), log_scale(-1.0f, 1.0f),
      stretch(1.02f, 1.05f);
  return glm::translate(glm::mat4(1.0f), glm::vec3(shift(rng), shift(rng), shift(rng))) *
         glm::scale(glm::mat4(1.0f), glm::vec3(std::pow(10.0f, log_scale(rng)))) *
         glm::mat4_cast(q) *
         glm::scale(glm::mat4(1.0f), glm::vec3(stretch(rng), stretch(rng), stretch(rng)));
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = bench::meshes_dir(argc > 1 ? argv[1] : "");
  const int count = argc > 2 ? std::atoi(argv[2]) : 1000;
  const std::vector<std::string> names{"elephant", "cow",   "man",      "hand",
                                       "dino",     "homer", "armadillo"};
  std::vector<RawMesh> meshes;
  std::vector<Skeleton> skeletons;
  std::vector<double> pipeline_ms;
  for (const auto& name : names) {
    MeshWarnings warnings;
    meshes.push_back(read_raw_mesh(dir / (name + ".off"), warnings));
    const RigResult rigged = RigJob{&meshes.back(), RigParams{}}.Run();
    skeletons.push_back(rigged.skeleton);
    pipeline_ms.push_back(rigged.total_ms);
  }

  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("bench_library_" + std::to_string(getpid()) + ".sqlite");
  std::filesystem::remove(file);
  std::mt19937 rng(2009);
  const a3d::Stopwatch build_start;
  {
    SkeletonLibraryStore store(file);
    for (int i = 0; i < count; ++i) {
      const std::size_t k = std::size_t(i) % meshes.size();
      RawMesh variant = meshes[k];
      const float size = compute_bounding_box(variant.positions).diagonal();
      const glm::mat4 t = random_variant(rng, size);
      std::uniform_real_distribution<float> nudge(-1e-3f, 1e-3f);
      for (auto& p : variant.positions)
        p = glm::vec3(t *
                      glm::vec4(p + size * glm::vec3(nudge(rng), nudge(rng), nudge(rng)), 1.0f));
      Skeleton skeleton = skeletons[k];
      for (Joint& joint : skeleton.joints)
        joint.position = glm::dvec3(t * glm::vec4(glm::vec3(joint.position), 1.0f));
      const ShapeDescriptor d = compute_shape_descriptor(variant);
      store.add(names[k] + "_" + std::to_string(i), names[k] + ".off", d,
                normalize_skeleton(skeleton, d), int(variant.positions.size()),
                int(variant.triangles.size()));
    }
  }
  const double build_s = build_start.elapsed_ms() / 1000.0;
  std::printf("library: %d entries in %s (%.1f MB), built in %.1f s\n", count, file.c_str(),
              double(std::filesystem::file_size(file)) / 1e6, build_s);
  std::printf(
      "| mesh | faces | descriptor ms | load %d ms | rank + decide ms | decision (best) | pipeline "
      "ms | pipeline / library |\n",
      count);
  std::printf("|---|---:|---:|---:|---:|---|---:|---:|\n");
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    std::vector<double> descriptor_ms, load_ms, plan_ms;
    LibraryPlan plan;
    std::vector<LibraryEntry> entries;
    for (int repeat = 0; repeat < 3; ++repeat) {
      a3d::Stopwatch t;
      const ShapeDescriptor d = compute_shape_descriptor(meshes[k]);
      descriptor_ms.push_back(t.elapsed_ms());
      t.restart();
      SkeletonLibraryStore store(file);
      entries = store.load_entries();
      load_ms.push_back(t.elapsed_ms());
      t.restart();
      plan = plan_from_library(d, entries, {}, &meshes[k]);
      plan_ms.push_back(t.elapsed_ms());
    }
    const double library_ms =
        bench::median(descriptor_ms) + bench::median(load_ms) + bench::median(plan_ms);
    std::printf("| %s | %zu | %.1f | %.1f | %.1f | %s (%s %.3f) | %.0f | %.1fx |\n",
                names[k].c_str(), meshes[k].triangles.size(), bench::median(descriptor_ms),
                bench::median(load_ms), bench::median(plan_ms), library_action_name(plan.action),
                entries[plan.ranked[0].entry].name.c_str(), plan.ranked[0].similarity,
                pipeline_ms[k], pipeline_ms[k] / library_ms);
  }
  std::filesystem::remove(file);
  std::filesystem::remove(file.string() + "-wal");
  std::filesystem::remove(file.string() + "-shm");
  return 0;
}
