// The skeleton library's SQLite file: what goes in comes out, two processes at once lose
// nothing, and a file that is not a library is refused in words.
#include "app/skeleton_library_store.h"
#include "engine/image.h"
#include "engine/mesh_io.h"
#include "engine/thumbnail.h"
#include "skeleton/shape_descriptor.h"

#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <sqlite3.h>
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

// Two forked processes meet here: each tells the other it has arrived (a byte down the other's
// pipe) and waits for the other's byte, so neither goes on before both are there. Each child
// keeps only its own two ends and the parent none, so a child that died makes the other's
// wait end (false) instead of hanging.
class TwoProcessBarrier {
 public:
  TwoProcessBarrier() {
    REQUIRE(pipe(to_[0]) == 0);
    REQUIRE(pipe(to_[1]) == 0);
  }
  ~TwoProcessBarrier() { keep_ends_of(-1); }
  TwoProcessBarrier(const TwoProcessBarrier&) = delete;
  TwoProcessBarrier& operator=(const TwoProcessBarrier&) = delete;
  // In process `me` (0 or 1) right after the fork; -1 in the parent once both are forked.
  void keep_ends_of(int me) {
    for (int p = 0; p < 2; ++p)
      for (int end = 0; end < 2; ++end) {
        const bool mine = (p == me && end == 0) || (p == 1 - me && end == 1 && me >= 0);
        if (!mine && to_[p][end] >= 0) {
          close(to_[p][end]);
          to_[p][end] = -1;
        }
      }
  }
  // False when the other process is gone.
  bool arrive(int me) const {
    const char byte = 1;
    char other = 0;
    return write(to_[1 - me][1], &byte, 1) == 1 && read(to_[me][0], &other, 1) == 1;
  }

 private:
  int to_[2][2];  // to_[p]: the pipe into process p ([0] its read end, [1] the write end)
};

TEST_CASE("two processes adding at once both succeed and nothing is lost") {
  test::ScratchDir dir;
  const std::filesystem::path file = dir / "shared.sqlite";
  const Model m = box_model();
  constexpr int kEach = 25;
  TwoProcessBarrier barrier;
  // Exit codes of a child: 0 fine, 1 an add or open failed, 2 the other process was gone at a
  // barrier, 3 the other's first half was not there at the halfway barrier.
  auto add_many = [&](int me, const std::string& prefix, const std::string& other) {
    // Both start together, so the first opens race to create the schema as well; each process
    // opens its own connection, as two app instances would.
    if (!barrier.arrive(me)) return 2;
    SkeletonLibraryStore store(file);
    for (int i = 0; i < kEach; ++i) {
      if (i == kEach / 2) {
        // Halfway, both meet again: from here both write at once for certain, and each must
        // already see the other's first half.
        if (!barrier.arrive(me)) return 2;
        int others = 0;
        for (const auto& record : store.list()) others += record.name.rfind(other, 0) == 0;
        if (others < kEach / 2) return 3;
      }
      store.add(prefix + std::to_string(i), "box.off", m.descriptor, m.skeleton, 8, 12);
      SkeletonLibraryStore reader(file);  // a reader while the other process writes
      (void)reader.list();
    }
    return 0;
  };
  std::vector<pid_t> children;
  for (int me = 0; me < 2; ++me) {
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      barrier.keep_ends_of(me);
      int code = 1;
      try {
        code = add_many(me, me == 0 ? "a" : "b", me == 0 ? "b" : "a");
      } catch (...) {
        code = 1;
      }
      _exit(code);
    }
    children.push_back(pid);
  }
  barrier.keep_ends_of(-1);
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

namespace a3d {

TEST_CASE("a model's picture is kept with it and goes with it") {
  test::ScratchDir dir;
  SkeletonLibraryStore store(dir / "lib.sqlite");
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(test::test_mesh("eight.off"), warnings);
  Skeleton skeleton;
  skeleton.joints = {{"root", -1, {0.5, 0.5, 0.5}, 0.1}, {"tip", 0, {0.9, 0.5, 0.5}, 0.1}};
  const ShapeDescriptor descriptor = compute_shape_descriptor(mesh);
  const std::int64_t id = store.add("eight", "eight.off", descriptor, skeleton, 315, 634);
  CHECK_FALSE(store.thumbnail(id).has_value());
  const Image picture = render_thumbnail(mesh, UpAxis::kY);
  CHECK(picture.width == 96);
  // The model is drawn: many pixels differ from the background's first row.
  int model_pixels = 0;
  for (std::size_t i = 0; i < picture.rgba.size(); i += 4) model_pixels += picture.rgba[i] > 100;
  CHECK(model_pixels > 500);
  store.set_thumbnail(id, encode_png(picture));
  const auto png = store.thumbnail(id);
  REQUIRE(png.has_value());
  const auto back = decode_image(png->data(), png->size());
  REQUIRE(back.has_value());
  CHECK(back->rgba == picture.rgba);
  CHECK(store.remove(id));
  CHECK_FALSE(store.thumbnail(id).has_value());
}

TEST_CASE("a library from before pictures is upgraded in place; a newer one is refused") {
  test::ScratchDir dir;
  const auto file = dir / "old.sqlite";
  { SkeletonLibraryStore store(file); }
  auto run_sql = [&](const char* sql) {
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open(file.c_str(), &db) == SQLITE_OK);
    REQUIRE(sqlite3_exec(db, sql, nullptr, nullptr, nullptr) == SQLITE_OK);
    sqlite3_close(db);
  };
  run_sql("DROP TABLE thumbnails; UPDATE schema_version SET version = 1;");
  {
    SkeletonLibraryStore store(file);  // upgraded to 2
    CHECK(store.list().empty());
    CHECK_FALSE(store.thumbnail(1).has_value());
  }
  run_sql("UPDATE schema_version SET version = 3;");
  CHECK_THROWS_WITH_AS(SkeletonLibraryStore{file}, doctest::Contains("version 3 is newer"),
                       LibraryStoreError);
}

}  // namespace a3d
