// The skeleton library's SQLite file: what goes in comes out, two processes at once lose
// nothing, and a file that is not a library is refused in words.
#include "app/skeleton_library_store.h"

#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fstream>

namespace a3d {
namespace {

struct Model {
  ShapeDescriptor descriptor;
  Skeleton skeleton;
};

Model box_model() {
  const RawMesh mesh = test::make_box(glm::vec3(0.0f), glm::vec3(2.0f, 1.0f, 0.5f));
  Model m;
  m.descriptor = compute_shape_descriptor(mesh);
  Skeleton skeleton;
  skeleton.joints.push_back({"root", -1, glm::dvec3(1.0, 0.5, 0.25), 0.2});
  skeleton.joints.push_back({"limb1_1", 0, glm::dvec3(1.8, 0.5, 0.25), 0.1});
  m.skeleton = normalize_skeleton(skeleton, m.descriptor);
  return m;
}

}  // namespace

TEST_CASE("a library keeps models, finds them by id or name, and forgets them") {
  test::ScratchDir dir;
  const Model m = box_model();
  std::int64_t id = 0;
  {
    SkeletonLibraryStore store(dir / "library.sqlite");
    id = store.add("box", "box.off", m.descriptor, m.skeleton, 8, 12);
    CHECK_THROWS_WITH_AS(store.add("box", "again.off", m.descriptor, m.skeleton, 8, 12),
                         doctest::Contains("already holds a model named 'box'"), LibraryStoreError);
  }
  SkeletonLibraryStore store(dir / "library.sqlite");  // reopened
  const auto records = store.list();
  REQUIRE(records.size() == 1);
  CHECK(records[0].name == "box");
  CHECK(records[0].joints == 2);
  const auto entries = store.load_entries();
  REQUIRE(entries.size() == 1);
  CHECK(descriptor_similarity(entries[0].descriptor, m.descriptor).similarity ==
        doctest::Approx(1.0).epsilon(1e-12));
  CHECK(entries[0].skeleton.joints[1].position.x ==
        doctest::Approx(m.skeleton.joints[1].position.x));
  CHECK(store.find("box")->id == id);
  CHECK(store.find(std::to_string(id))->name == "box");
  CHECK_FALSE(store.find("nothing").has_value());
  CHECK(store.remove(id));
  CHECK_FALSE(store.remove(id));
  CHECK(store.list().empty());
}

TEST_CASE("two processes adding at once both succeed and nothing is lost") {
  test::ScratchDir dir;
  const std::filesystem::path file = dir / "shared.sqlite";
  const Model m = box_model();
  constexpr int kEach = 25;
  auto add_many = [&](const std::string& prefix) {
    // Each process opens its own connection, as two app instances would; the first open
    // races to create the schema as well.
    SkeletonLibraryStore store(file);
    for (int i = 0; i < kEach; ++i) {
      store.add(prefix + std::to_string(i), "box.off", m.descriptor, m.skeleton, 8, 12);
      SkeletonLibraryStore reader(file);  // a reader while the other process writes
      (void)reader.list();
    }
  };
  std::vector<pid_t> children;
  for (const std::string prefix : {"a", "b"}) {
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      int code = 0;
      try {
        add_many(prefix);
      } catch (...) {
        code = 1;
      }
      _exit(code);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
  }
  SkeletonLibraryStore store(file);
  CHECK(store.list().size() == 2 * kEach);
  CHECK(store.load_entries().size() == 2 * kEach);
}

TEST_CASE("a file that is not a library is refused in words, and left as it was") {
  test::ScratchDir dir;
  test::write_text(dir / "notes.sqlite", "these are my notes, not a database\n");
  CHECK_THROWS_WITH_AS(SkeletonLibraryStore(dir / "notes.sqlite"),
                       doctest::Contains("not an SQLite database"), LibraryStoreError);
  CHECK(std::filesystem::file_size(dir / "notes.sqlite") == 35);

  // A valid library whose header is then damaged.
  { SkeletonLibraryStore(dir / "damaged.sqlite"); }
  {
    std::fstream f(dir / "damaged.sqlite", std::ios::in | std::ios::out | std::ios::binary);
    f.write("garbage garbage!", 16);
  }
  CHECK_THROWS_AS(SkeletonLibraryStore(dir / "damaged.sqlite"), LibraryStoreError);

  CHECK_THROWS_WITH_AS(SkeletonLibraryStore(dir / "no" / "such" / "dir.sqlite"),
                       doctest::Contains("cannot open the library"), LibraryStoreError);
  CHECK_THROWS_AS(SkeletonLibraryStore(""), LibraryStoreError);
}

TEST_CASE("the data directory follows XDG_DATA_HOME") {
  const char* before = std::getenv("XDG_DATA_HOME");
  const std::string saved = before ? before : "";
  setenv("XDG_DATA_HOME", "/tmp/xdg-test", 1);
  CHECK(default_library_path() == std::filesystem::path("/tmp/xdg-test/animate3d/library.sqlite"));
  if (before)
    setenv("XDG_DATA_HOME", saved.c_str(), 1);
  else
    unsetenv("XDG_DATA_HOME");
}

}  // namespace a3d
