// The skeleton library's two stores, SQLite and PostgreSQL, held to the same behaviour: what
// goes in comes out, every change is one transaction, names stay unique, two processes adding
// at once lose nothing, a copy from one kind to the other matches the same, the schema is
// upgraded in place, and what is not a library is refused in words. The shared cases run on
// a fresh SQLite file and on a fresh database of a PostgreSQL server the test starts itself.
#include "app/document/library_store.h"
#include "app/document/libpq.h"
#include "app/document/postgres_library_store.h"
#include "app/document/skeleton_library_store.h"
#include "engine/media/image.h"
#include "engine/media/thumbnail.h"
#include "engine/mesh_io.h"
#include "engine/shared_library.h"
#include "skeleton/rig.h"
#include "skeleton/shape_descriptor.h"
#include "tests/postgres_server.h"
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

// The same case on each kind of store: a fresh SQLite file in `dir` and a fresh database on
// the tests' PostgreSQL server (started on first use; a server that cannot start fails).
std::vector<std::pair<std::string, std::string>> fresh_libraries(const test::ScratchDir& dir) {
  static int count = 0;
  ++count;
  return {{"SQLite", (dir / ("library" + std::to_string(count) + ".sqlite")).string()},
          {"PostgreSQL", test::postgres_server().create_database()}};
}

LibraryModel model_named(const std::string& name, const Model& m) {
  LibraryModel model;
  model.name = name;
  model.source = name + ".off";
  model.descriptor = m.descriptor;
  model.unit_skeleton = m.skeleton;
  model.vertices = 8;
  model.triangles = 12;
  return model;
}

// SQL on a library behind the store's back, to make old, damaged or foreign ones.
void run_sql(const std::string& kind, const std::string& location, const std::string& sqlite_sql,
             const std::string& postgres_sql) {
  if (kind == "SQLite") {
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open(location.c_str(), &db) == SQLITE_OK);
    char* message = nullptr;
    const int rc = sqlite3_exec(db, sqlite_sql.c_str(), nullptr, nullptr, &message);
    INFO(sqlite_sql << ": " << (message ? message : ""));
    sqlite3_free(message);
    sqlite3_close(db);
    REQUIRE(rc == SQLITE_OK);
  } else {
    PgConnection connection(location);
    PgTransaction work(connection);
    connection.exec(postgres_sql);
    work.commit();
  }
}

// A summary as a version 3 library stored it: format 2, whose whole summary stopped at level 4
// (the layout of levels 1 to 4 is the same in format 3).
std::vector<std::uint8_t> format2_summary(DescriptorSummary summary, int levels) {
  summary.coarse.resize(std::size_t(levels));
  std::vector<std::uint8_t> bytes = encode_descriptor_summary(summary);
  bytes[4] = 2;
  const std::uint32_t checksum = descriptor_summary_checksum(bytes.data(), bytes.size() - 4);
  for (std::size_t i = 0; i < 4; ++i)
    bytes[bytes.size() - 4 + i] = std::uint8_t(checksum >> (8 * i));
  return bytes;
}

std::string hex(const std::vector<std::uint8_t>& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::uint8_t b : bytes) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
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

}  // namespace

TEST_CASE("a library keeps models, finds them by id or name, and forgets them") {
  test::ScratchDir dir;
  const Model m = box_model();
  for (const auto& [kind, location] : fresh_libraries(dir)) {
    CAPTURE(kind);
    std::int64_t id = 0;
    {
      const std::unique_ptr<LibraryStore> store = open_library_store(location);
      id = store->add("box", "box.off", m.descriptor, m.skeleton, 8, 12);
      CHECK_THROWS_WITH_AS(store->add("box", "again.off", m.descriptor, m.skeleton, 8, 12),
                           doctest::Contains("already holds a model named 'box'"),
                           LibraryStoreError);
    }
    const std::unique_ptr<LibraryStore> store = open_library_store(location);  // reopened
    const auto records = store->list();
    REQUIRE(records.size() == 1);
    CHECK(records[0].name == "box");
    CHECK(records[0].source == "box.off");
    CHECK(records[0].joints == 2);
    CHECK(records[0].vertices == 8);
    CHECK(records[0].triangles == 12);
    CHECK(records[0].added.size() == 20);  // 2026-01-02T03:04:05Z
    CHECK(records[0].added.back() == 'Z');
    const auto entries = store->load_entries();
    REQUIRE(entries.size() == 1);
    CHECK(descriptor_similarity(entries[0].descriptor, m.descriptor).similarity ==
          doctest::Approx(1.0).epsilon(1e-12));
    CHECK(entries[0].skeleton.joints[1].position.x ==
          doctest::Approx(m.skeleton.joints[1].position.x));
    CHECK(store->find("box")->id == id);
    CHECK(store->find(std::to_string(id))->name == "box");
    CHECK_FALSE(store->find("nothing").has_value());
    CHECK_FALSE(store->find(std::to_string(id + 1)).has_value());
    CHECK(store->remove(id));
    CHECK_FALSE(store->remove(id));
    CHECK(store->list().empty());
    CHECK(store->load_entries().empty());
  }
}

TEST_CASE("models are fetched by id, and a name that is a number still wins over the id") {
  test::ScratchDir dir;
  const Model m = box_model();
  for (const auto& [kind, location] : fresh_libraries(dir)) {
    CAPTURE(kind);
    const std::unique_ptr<LibraryStore> store = open_library_store(location);
    const std::vector<std::int64_t> ids = store->add_models(
        {model_named("a", m), model_named("b", m), model_named("c", m), model_named("1", m)});
    REQUIRE(ids.size() == 4);
    CHECK(ids[0] < ids[1]);
    CHECK(ids[1] < ids[2]);
    const auto some = store->load_entries({ids[2], ids[0], ids[0], 999999});
    REQUIRE(some.size() == 2);  // in id order, once each, the unknown id left out
    CHECK(some[0].name == "a");
    CHECK(some[1].name == "c");
    CHECK(store->load_entries(std::vector<std::int64_t>{}).empty());
    CHECK(store->find("1")->name == "1");  // the model named 1, whatever id 1 is
  }
}

TEST_CASE("adding several models is one transaction: a name taken adds none of them") {
  test::ScratchDir dir;
  const Model m = box_model();
  for (const auto& [kind, location] : fresh_libraries(dir)) {
    CAPTURE(kind);
    const std::unique_ptr<LibraryStore> store = open_library_store(location);
    store->add("taken", "x.off", m.descriptor, m.skeleton, 8, 12);
    CHECK_THROWS_WITH_AS(store->add_models({model_named("new1", m), model_named("taken", m),
                                            model_named("new2", m)}),
                         doctest::Contains("already holds a model named 'taken'"),
                         LibraryStoreError);
    CHECK(store->list().size() == 1);
    // Twice the same name in one call: the second meets the first.
    CHECK_THROWS_AS(store->add_models({model_named("twice", m), model_named("twice", m)}),
                    LibraryStoreError);
    CHECK(store->list().size() == 1);
    CHECK_THROWS_WITH_AS(store->add_models({model_named("", m)}),
                         doctest::Contains("a model needs a name"), LibraryStoreError);
    // The store is still usable after the failures.
    store->add("fine", "fine.off", m.descriptor, m.skeleton, 8, 12);
    CHECK(store->list().size() == 2);
  }
}

TEST_CASE("two processes adding 50 models each at once: 100 models afterwards") {
  test::ScratchDir dir;
  const Model m = box_model();
  constexpr int kEach = 50;
  for (const auto& [kind, location] : fresh_libraries(dir)) {
    CAPTURE(kind);
    TwoProcessBarrier barrier;
    // Exit codes of a child: 0 fine, 1 an add or open failed, 2 the other process was gone at a
    // barrier, 3 the other's first half was not there at the halfway barrier.
    auto add_many = [&, location = location](int me, const std::string& prefix,
                                             const std::string& other) {
      // Both start together, so the first opens race to create the schema as well; each
      // process opens its own connection, as two app instances would.
      if (!barrier.arrive(me)) return 2;
      const std::unique_ptr<LibraryStore> store = open_library_store(location);
      for (int i = 0; i < kEach; ++i) {
        if (i == kEach / 2) {
          // Halfway, both meet again: from here both write at once for certain, and each must
          // already see the other's first half.
          if (!barrier.arrive(me)) return 2;
          int others = 0;
          for (const auto& record : store->list()) others += record.name.rfind(other, 0) == 0;
          if (others < kEach / 2) return 3;
        }
        store->add(prefix + std::to_string(i), "box.off", m.descriptor, m.skeleton, 8, 12);
        const std::unique_ptr<LibraryStore> reader = open_library_store(location);
        (void)reader->list();  // a reader while the other process writes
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
    const std::unique_ptr<LibraryStore> store = open_library_store(location);
    CHECK(store->list().size() == 2 * kEach);
    CHECK(store->load_entries().size() == 2 * kEach);
    CHECK(store->find("a49").has_value());
    CHECK(store->find("b49").has_value());
  }
}

TEST_CASE("a model's picture is kept with it and goes with it") {
  test::ScratchDir dir;
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(test::test_mesh("eight.off"), warnings);
  Skeleton skeleton;
  skeleton.joints = {{"root", -1, {0.5, 0.5, 0.5}, 0.1}, {"tip", 0, {0.9, 0.5, 0.5}, 0.1}};
  const ShapeDescriptor descriptor = compute_shape_descriptor(mesh);
  const Image picture = render_thumbnail(mesh, UpAxis::kY);
  CHECK(picture.width == 96);
  // The model is drawn: many pixels differ from the background's first row.
  int model_pixels = 0;
  for (std::size_t i = 0; i < picture.rgba.size(); i += 4) model_pixels += picture.rgba[i] > 100;
  CHECK(model_pixels > 500);
  for (const auto& [kind, location] : fresh_libraries(dir)) {
    CAPTURE(kind);
    const std::unique_ptr<LibraryStore> store = open_library_store(location);
    const std::int64_t id = store->add("eight", "eight.off", descriptor, skeleton, 315, 634);
    CHECK_FALSE(store->thumbnail(id).has_value());
    store->set_thumbnail(id, encode_png(picture));
    store->set_thumbnail(id, encode_png(picture));  // again: replaced, not doubled
    const auto png = store->thumbnail(id);
    REQUIRE(png.has_value());
    const auto back = decode_image(png->data(), png->size());
    REQUIRE(back.has_value());
    CHECK(back->rgba == picture.rgba);
    // Added with its picture in one go.
    LibraryModel with_picture;
    with_picture.name = "eight again";
    with_picture.descriptor = descriptor;
    with_picture.unit_skeleton = skeleton;
    with_picture.thumbnail = *png;
    const std::int64_t second = store->add(with_picture);
    CHECK(store->thumbnail(second) == png);
    CHECK(store->remove(id));
    CHECK_FALSE(store->thumbnail(id).has_value());
    CHECK(store->thumbnail(second).has_value());
  }
}

TEST_CASE("a damaged stored model is reported naming the library and the model") {
  test::ScratchDir dir;
  const Model m = box_model();
  for (const auto& [kind, location] : fresh_libraries(dir)) {
    CAPTURE(kind);
    const std::unique_ptr<LibraryStore> store = open_library_store(location);
    const std::int64_t id = store->add("box", "box.off", m.descriptor, m.skeleton, 8, 12);
    run_sql(kind, location, "UPDATE models SET descriptor = x'00010203'",
            "UPDATE animate3d.models SET descriptor = '\\x00010203'");
    const std::string where = "model #" + std::to_string(id) + " 'box'";
    CHECK_THROWS_WITH_AS(store->load_entries(), doctest::Contains(where.c_str()),
                         LibraryStoreError);
    CHECK_THROWS_AS(store->load_entries({id}), LibraryStoreError);
    run_sql(kind, location, "UPDATE models SET skeleton = 'not a skeleton'",
            "UPDATE animate3d.models SET skeleton = 'not a skeleton'");
    CHECK_THROWS_AS(store->load_entries(), LibraryStoreError);
  }
}

TEST_CASE("an older library is upgraded in place, its summaries computed; a newer one is refused") {
  test::ScratchDir dir;
  const Model m = box_model();
  MeshWarnings warnings;
  const RawMesh eight = read_raw_mesh(test::test_mesh("eight.off"), warnings);
  const ShapeDescriptor eight_descriptor = compute_shape_descriptor(eight);
  for (const std::string from : {"1", "2", "3"})
    for (const auto& [kind, location] : fresh_libraries(dir)) {
      CAPTURE(kind);
      CAPTURE(from);
      std::vector<std::int64_t> ids;
      {
        const auto store = open_library_store(location);
        ids.push_back(store->add("box", "box.off", m.descriptor, m.skeleton, 8, 12));
        ids.push_back(store->add("eight", "eight.off", eight_descriptor, m.skeleton, 315, 634));
      }
      if (from == "3") {
        // Back to how version 3 left it: summaries of format 2, the finest level not in them.
        std::string sqlite_sql, postgres_sql;
        const ShapeDescriptor* descriptors[] = {&m.descriptor, &eight_descriptor};
        for (std::size_t i = 0; i < ids.size(); ++i) {
          const DescriptorSummary summary = summarize_descriptor(*descriptors[i]);
          const std::string head = hex(format2_summary(summary, kFirstTierLevels));
          const std::string whole = hex(format2_summary(summary, kSummaryBitLevels));
          const std::string id = std::to_string(ids[i]);
          sqlite_sql += "UPDATE summaries SET head = x'" + head + "' WHERE model = " + id +
                        "; UPDATE whole_summaries SET summary = x'" + whole +
                        "' WHERE model = " + id + ";";
          postgres_sql += "UPDATE animate3d.summaries SET head = '\\x" + head +
                          "' WHERE model = " + id +
                          "; UPDATE animate3d.whole_summaries SET summary = '\\x" + whole +
                          "' WHERE model = " + id + ";";
        }
        run_sql(kind, location, sqlite_sql + " UPDATE schema_version SET version = 3",
                postgres_sql + " UPDATE animate3d.schema_version SET version = 3");
      } else {
        // Back to how version 1 (no pictures, no summaries) or 2 (no summaries) left it.
        if (from == "1")
          run_sql(kind, location, "DROP TABLE thumbnails;", "DROP TABLE animate3d.thumbnails;");
        run_sql(kind, location,
                "DROP TABLE summaries; DROP TABLE whole_summaries;"
                " ALTER TABLE schema_version DROP COLUMN revision;"
                " UPDATE schema_version SET version = " +
                    from,
                "DROP TABLE animate3d.summaries; DROP TABLE animate3d.whole_summaries;"
                " ALTER TABLE animate3d.schema_version DROP COLUMN revision;"
                " UPDATE animate3d.schema_version SET version = " +
                    from);
      }
      {
        const auto store = open_library_store(location);  // upgraded
        REQUIRE(store->list().size() == 2);
        CHECK_FALSE(store->thumbnail(store->list()[0].id).has_value());
        store->set_thumbnail(store->list()[0].id, {1, 2, 3});
        CHECK(store->load_entries().size() == 2);
        const std::vector<SummaryEntry> summaries = *store->summaries();
        REQUIRE(summaries.size() == 2);
        CHECK(summaries[0].summary == first_tier_summary(summarize_descriptor(m.descriptor)));
        CHECK(summaries[1].summary == first_tier_summary(summarize_descriptor(eight_descriptor)));
        const std::vector<SummaryEntry> whole =
            store->load_summaries({summaries[1].id, summaries[0].id});
        REQUIRE(whole.size() == 2);
        CHECK(whole[0].summary == summarize_descriptor(m.descriptor));
        CHECK(whole[1].summary == summarize_descriptor(eight_descriptor));
        // The upgraded library matches as a full scan of its entries does.
        for (const ShapeDescriptor* query : {&m.descriptor, &eight_descriptor}) {
          const LibraryPlan full = plan_from_library(*query, store->load_entries(), {});
          const StorePlan pruned = plan_from_store(*store, *query, {});
          CHECK(pruned.pruned.plan.action == full.action);
          CHECK(pruned.pruned.plan.reason == full.reason);
          REQUIRE_FALSE(pruned.pruned.plan.ranked.empty());
          CHECK(pruned.pruned.plan.ranked[0].similarity == full.ranked[0].similarity);
          CHECK(pruned.pruned.entries[pruned.pruned.plan.ranked[0].entry].id ==
                store->load_entries()[full.ranked[0].entry].id);
        }
      }
      run_sql(kind, location, "UPDATE schema_version SET version = 99;",
              "UPDATE animate3d.schema_version SET version = 99;");
      CHECK_THROWS_WITH_AS(open_library_store(location), doctest::Contains("version 99 is newer"),
                           LibraryStoreError);
    }
}

TEST_CASE("every model keeps its descriptor's summary from the moment it is added") {
  test::ScratchDir dir;
  const Model m = box_model();
  for (const auto& [kind, location] : fresh_libraries(dir)) {
    CAPTURE(kind);
    const auto store = open_library_store(location);
    const std::int64_t id = store->add("box", "box.off", m.descriptor, m.skeleton, 8, 12);
    const std::vector<SummaryEntry> summaries = *store->summaries();
    REQUIRE(summaries.size() == 1);
    CHECK(summaries[0].id == id);
    // What every match reads of every model is the first tier; the whole summary by id.
    CHECK(summaries[0].summary == first_tier_summary(summarize_descriptor(m.descriptor)));
    CHECK(encode_descriptor_summary(summaries[0].summary).size() == 244);
    const std::vector<SummaryEntry> whole = store->load_summaries({id, id + 1000});
    REQUIRE(whole.size() == 1);
    CHECK(whole[0].id == id);
    CHECK(whole[0].summary == summarize_descriptor(m.descriptor));
    // Kept while nothing changes; another client's add is seen at once.
    CHECK(store->summaries() == store->summaries());
    const auto before = store->summaries();
    open_library_store(location)->add("box2", "box.off", m.descriptor, m.skeleton, 8, 12);
    REQUIRE(store->summaries()->size() == 2);
    CHECK(before->size() == 1);
    const std::int64_t second = store->summaries()->back().id;
    open_library_store(location)->remove(second);
    CHECK(store->summaries()->size() == 1);
    // A damaged summary names the model (the revision moved on, so it is read again).
    run_sql(kind, location,
            "UPDATE summaries SET head = x'41334453';"
            " UPDATE whole_summaries SET summary = x'41334453';"
            " UPDATE schema_version SET revision = revision + 1",
            "UPDATE animate3d.summaries SET head = '\\x41334453';"
            " UPDATE animate3d.whole_summaries SET summary = '\\x41334453';"
            " UPDATE animate3d.schema_version SET revision = revision + 1");
    CHECK_THROWS_WITH_AS(store->summaries(), doctest::Contains("'box'"), LibraryStoreError);
    CHECK_THROWS_WITH_AS(store->load_summaries({id}), doctest::Contains("'box'"),
                         LibraryStoreError);
  }
}

TEST_CASE("a copy SQLite -> PostgreSQL -> SQLite keeps every model and gives the same matches") {
  test::ScratchDir dir;
  // Real meshes (CGAL's) and a made-up box, each with a small skeleton of its own.
  std::vector<RawMesh> meshes;
  for (const char* name : {"eight.off", "knot.off", "femur.off", "hand.off", "cow.off"}) {
    MeshWarnings warnings;
    meshes.push_back(read_raw_mesh(test::test_mesh(name), warnings));
  }
  meshes.push_back(test::make_box(glm::vec3(0.0f), glm::vec3(2.0f, 1.0f, 0.5f)));
  const std::vector<std::string> names{"eight", "knot", "femur", "hand", "cow", "box"};
  const std::string first = (dir / "first.sqlite").string();
  const std::string middle = test::postgres_server().create_database();
  const std::string last = (dir / "last.sqlite").string();
  {
    const std::unique_ptr<LibraryStore> store = open_library_store(first);
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      LibraryModel model;
      model.name = names[i];
      model.source = names[i] + ".off";
      model.descriptor = compute_shape_descriptor(meshes[i]);
      model.unit_skeleton.joints = {{"root", -1, {0.5, 0.5, 0.5}, 0.1},
                                    {"tip", 0, {0.5, 0.9, 0.5 + 0.05 * double(i)}, 0.05}};
      model.vertices = int(meshes[i].positions.size());
      model.triangles = int(meshes[i].triangles.size());
      model.thumbnail = encode_png(render_thumbnail(meshes[i], UpAxis::kY));
      store->add(model);
    }
  }
  {
    const auto from = open_library_store(first);
    const auto to = open_library_store(middle);
    CHECK(copy_library(*from, *to) == meshes.size());
  }
  {
    const auto from = open_library_store(middle);
    const auto to = open_library_store(last);
    CHECK(copy_library(*from, *to) == meshes.size());
  }
  const auto a = open_library_store(first);
  const auto b = open_library_store(middle);
  const auto c = open_library_store(last);
  const auto records_a = a->list();
  const auto records_c = c->list();
  REQUIRE(records_a.size() == records_c.size());
  for (std::size_t i = 0; i < records_a.size(); ++i) {
    CHECK(records_c[i].name == records_a[i].name);
    CHECK(records_c[i].source == records_a[i].source);
    CHECK(records_c[i].added == records_a[i].added);
    CHECK(records_c[i].vertices == records_a[i].vertices);
    CHECK(c->thumbnail(records_c[i].id) == a->thumbnail(records_a[i].id));
  }
  const auto entries_a = a->load_entries();
  const auto entries_b = b->load_entries();
  const auto entries_c = c->load_entries();
  // Each mesh, and one turned and moved, as the query.
  std::vector<RawMesh> queries = meshes;
  RawMesh turned = meshes[3];
  for (glm::vec3& p : turned.positions) p = glm::vec3(-p.y + 3.0f, p.x, p.z * 1.01f);
  queries.push_back(turned);
  for (const RawMesh& query : queries) {
    const ShapeDescriptor descriptor = compute_shape_descriptor(query);
    const LibraryPlan pa = plan_from_library(descriptor, entries_a, LibraryParams{}, &query);
    const LibraryPlan pb = plan_from_library(descriptor, entries_b, LibraryParams{}, &query);
    const LibraryPlan pc = plan_from_library(descriptor, entries_c, LibraryParams{}, &query);
    CHECK(pa.action == pb.action);
    CHECK(pa.action == pc.action);
    REQUIRE(pa.ranked.size() == pb.ranked.size());
    REQUIRE(pa.ranked.size() == pc.ranked.size());
    // The pruned match on each store: the same decision and first places, fewer reads.
    for (const LibraryStore* store : {a.get(), b.get(), c.get()}) {
      const StorePlan pruned = plan_from_store(*store, descriptor, LibraryParams{}, {2}, &query);
      CHECK(pruned.models == entries_a.size());
      CHECK(pruned.pruned.plan.action == pa.action);
      CHECK(pruned.pruned.plan.reason == pa.reason);
      REQUIRE(pruned.pruned.exact >= 2);
      for (std::size_t r = 0; r < 2; ++r) {
        CHECK(pruned.pruned.entries[pruned.pruned.plan.ranked[r].entry].name ==
              entries_a[pa.ranked[r].entry].name);
        CHECK(pruned.pruned.plan.ranked[r].similarity == pa.ranked[r].similarity);
      }
    }
    for (std::size_t r = 0; r < pa.ranked.size(); ++r) {
      CHECK(entries_b[pb.ranked[r].entry].name == entries_a[pa.ranked[r].entry].name);
      CHECK(entries_c[pc.ranked[r].entry].name == entries_a[pa.ranked[r].entry].name);
      CHECK(pb.ranked[r].similarity == pa.ranked[r].similarity);
      CHECK(pc.ranked[r].similarity == pa.ranked[r].similarity);
    }
  }
  // The mesh itself matches itself first, at 1.
  const LibraryPlan self = plan_from_library(compute_shape_descriptor(meshes[2]), entries_c,
                                             LibraryParams{}, &meshes[2]);
  CHECK(entries_c[self.ranked[0].entry].name == "femur");
  CHECK(self.ranked[0].similarity == doctest::Approx(1.0).epsilon(1e-9));
}

TEST_CASE("a copy into a library holding one of the names copies nothing") {
  test::ScratchDir dir;
  const Model m = box_model();
  for (const auto& [kind, location] : fresh_libraries(dir)) {
    CAPTURE(kind);
    const auto from = open_library_store((dir / ("from-" + kind + ".sqlite")).string());
    from->add_models({model_named("one", m), model_named("two", m), model_named("three", m)});
    const auto to = open_library_store(location);
    to->add("two", "mine.off", m.descriptor, m.skeleton, 8, 12);
    CHECK_THROWS_WITH_AS(copy_library(*from, *to),
                         doctest::Contains("already holds 1 model named as in"), LibraryStoreError);
    REQUIRE(to->list().size() == 1);
    CHECK(to->list()[0].source == "mine.off");
    to->remove(to->list()[0].id);
    CHECK(copy_library(*from, *to) == 3);  // into a non-empty library it adds
    to->add("four", "four.off", m.descriptor, m.skeleton, 8, 12);
    CHECK(to->list().size() == 4);
  }
}

TEST_CASE("open_library_store: a postgresql URL opens the server, anything else a file") {
  test::ScratchDir dir;
  const std::string url = test::postgres_server().create_database();
  const auto server = open_library_store(url);
  CHECK(dynamic_cast<PostgresLibraryStore*>(server.get()) != nullptr);
  CHECK(server->location() == url);
  const auto file = open_library_store((dir / "plain.sqlite").string());
  CHECK(dynamic_cast<SkeletonLibraryStore*>(file.get()) != nullptr);
  CHECK(std::filesystem::exists(dir / "plain.sqlite"));
  CHECK(is_postgresql_location("postgres://host/db"));
  CHECK_FALSE(is_postgresql_location("postgresql.sqlite"));
  CHECK(library_location_for_display("postgresql://ann:secret@farm:5433/lib") ==
        "postgresql://ann:***@farm:5433/lib");
  CHECK(library_location_for_display("postgresql://ann@farm/lib") == "postgresql://ann@farm/lib");
  CHECK(library_location_for_display("postgresql:///lib?host=/run/pg") ==
        "postgresql:///lib?host=/run/pg");
}

TEST_CASE("a server that is not there, or a database that is not a library, is refused") {
  test::ScratchDir dir;
  // No server listens in an empty folder.
  CHECK_THROWS_WITH_AS(
      open_library_store("postgresql:///lib?host=" + dir.path().string() + "&user=postgres"),
      doctest::Contains("cannot connect to the library"), LibraryStoreError);
  const std::string missing = test::postgres_server().url("no_such_database");
  CHECK_THROWS_WITH_AS(open_library_store(missing), doctest::Contains("no_such_database"),
                       LibraryStoreError);
  // A schema animate3d of somebody else's is left alone.
  const std::string url = test::postgres_server().create_database();
  run_sql("PostgreSQL", url, "", "CREATE SCHEMA animate3d; CREATE TABLE animate3d.models (x int);");
  CHECK_THROWS_WITH_AS(open_library_store(url),
                       doctest::Contains("not an Animate3D skeleton library"), LibraryStoreError);
  {
    PgConnection connection(url);
    CHECK(
        connection.exec("SELECT tablename FROM pg_tables WHERE schemaname = 'animate3d'").rows() ==
        1);
  }
  // Other tables beside the library's own schema are fine.
  const std::string shared = test::postgres_server().create_database();
  run_sql("PostgreSQL", shared, "", "CREATE TABLE public.models (x int);");
  CHECK(open_library_store(shared)->list().empty());
}

TEST_CASE("libpq is loaded when a PostgreSQL library is first opened, and its absence named") {
  // What the store does on a machine without libpq5: the soname and the reason in words.
  CHECK_THROWS_WITH_AS(load_libpq("libpq.so.0-not-installed"),
                       doctest::Contains("cannot load libpq.so.0-not-installed, which a "
                                         "postgresql:// library needs"),
                       SharedLibraryError);
  // A library that is not libpq: the function it lacks is named.
  CHECK_THROWS_WITH_AS(load_libpq("libsqlite3.so.0"),
                       doctest::Contains("libsqlite3.so.0 has no function PQconnectdb"),
                       SharedLibraryError);
  CHECK_NOTHROW(load_libpq(kLibPqSoname));
  // Binary results: a bigint arrives as 8 bytes, a bytea as its bytes, NULs and all.
  PgConnection connection(test::postgres_server().url("postgres"));
  const std::vector<std::uint8_t> bytes{0, 1, 2, 255, 0, 92, 120};
  const PgResult rows =
      connection.exec("SELECT $1::bigint, $2::bytea, length($2::bytea)",
                      {std::int64_t(-1234567890123), PgParam::bytes(bytes)}, true);
  REQUIRE(rows.rows() == 1);
  CHECK(rows.length(0, 0) == 8);
  CHECK(rows.int64(0, 0) == -1234567890123);
  CHECK(rows.bytes(0, 1) == bytes);
  // A server error keeps its SQLSTATE; the connection goes on.
  try {
    connection.exec("SELECT * FROM no_such_table");
    FAIL("no error");
  } catch (const PostgresError& error) {
    CHECK(error.sqlstate() == "42P01");
    CHECK(!error.connection_lost());
    CHECK(std::string(error.what()).find("no_such_table") != std::string::npos);
  }
  CHECK(connection.exec("SELECT 7").int64(0, 0) == 7);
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
