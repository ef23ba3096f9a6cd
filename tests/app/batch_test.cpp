// The batch's planning (app/document/batch.h): which files it finds, what it calls them, how a
// split shares them out, and the reports it writes and merges.
#include "app/document/batch.h"

#include "engine/error.h"
#include "engine/file_io.h"
#include "engine/mesh_io.h"
#include "engine/sha256.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <set>

namespace a3d {
namespace {

std::vector<std::string> relatives(const std::vector<BatchInput>& inputs) {
  std::vector<std::string> names;
  for (const BatchInput& input : inputs) names.push_back(input.relative);
  return names;
}

std::string error_of(const std::function<void()>& run) {
  try {
    run();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST_CASE("SHA-256 gives the standard's digests") {
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // Two blocks: the padding spills over.
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  test::ScratchDir dir;
  test::write_text(dir / "abc.txt", "abc");
  CHECK(sha256_file_hex(dir / "abc.txt") == sha256_hex("abc"));
}

TEST_CASE(
    "a folder is searched for the formats read, skipping OUTDIR, packages, clips and "
    "captures") {
  test::ScratchDir dir;
  const auto root = dir / "chars";
  std::filesystem::create_directories(root / "crowd" / "deep");
  std::filesystem::create_directories(root / "hero.a3dproj");
  std::filesystem::create_directories(root / "out" / "hero");
  std::filesystem::create_directories(root / ".cache");
  test::write_text(root / "hero.OBJ", "");
  test::write_text(root / "crowd" / "a.off", "");
  test::write_text(root / "crowd" / "deep" / "b.glb", "");
  test::write_text(root / "crowd" / "walk.bvh", "");
  test::write_text(root / "crowd" / "walk.a3d", "");
  test::write_text(root / "crowd" / "notes.md", "");
  test::write_text(root / "hero.a3dproj" / "mesh-1.off", "");
  test::write_text(root / "out" / "hero" / "hero.off", "");
  test::write_text(root / ".cache" / "c.off", "");
  test::write_text(root / ".hidden.off", "");
  const auto found = discover_batch_inputs({root}, root / "out", mesh_file_extensions());
  CHECK(relatives(found) ==
        std::vector<std::string>{"crowd/a.off", "crowd/deep/b.glb", "hero.OBJ"});
  CHECK(found[0].file == root / "crowd" / "a.off");
  // Given as a file, the same mesh is taken once.
  const auto twice =
      discover_batch_inputs({root, root / "hero.OBJ"}, root / "out", mesh_file_extensions());
  CHECK(twice.size() == 3);
  // The output folder, or a folder in it, is refused as an INPUT.
  CHECK(error_of([&] {
          discover_batch_inputs({root / "out" / "hero"}, root / "out", mesh_file_extensions());
        }).find("the output folder -o or inside it") != std::string::npos);
  CHECK(error_of([&] {
          discover_batch_inputs({root}, root, mesh_file_extensions());
        }).find("the output folder -o or inside it") != std::string::npos);
}

TEST_CASE("multi-part suffixes are matched whole and the name is what comes before") {
  const std::vector<std::string> extensions = {".xml", ".mesh.xml", ".off"};
  CHECK(batch_suffix("knight.mesh.xml", extensions) == ".mesh.xml");
  CHECK(batch_suffix("KNIGHT.MESH.XML", extensions) == ".mesh.xml");
  CHECK(batch_suffix("scene.xml", extensions) == ".xml");
  CHECK(batch_suffix("knight.v2.off", extensions) == ".off");
  CHECK(batch_suffix(".off", extensions).empty());
  CHECK(batch_suffix("knight.mesh", extensions).empty());
  const auto assets = batch_asset_names(
      {{"a/knight.mesh.xml", "knight.mesh.xml"}, {"a/knight.v2.off", "knight.v2.off"}}, extensions);
  REQUIRE(assets.size() == 2);
  CHECK(assets[0].name == "knight");
  CHECK(assets[1].name == "knight.v2");
}

TEST_CASE("a list file's paths are relative to it, and a bad line names the file and line") {
  test::ScratchDir dir;
  std::filesystem::create_directories(dir / "lists");
  std::filesystem::create_directories(dir / "meshes" / "more");
  test::write_text(dir / "meshes" / "man.off", "");
  test::write_text(dir / "meshes" / "more" / "cow.obj", "");
  test::write_text(dir / "lists" / "assets.txt",
                   "# the crowd\n../meshes/man.off\n\n  ../meshes/more  \r\n");
  const auto found =
      discover_batch_inputs({dir / "lists" / "assets.txt"}, dir / "out", mesh_file_extensions());
  CHECK(relatives(found) ==
        std::vector<std::string>{"../meshes/man.off", "../meshes/more/cow.obj"});
  CHECK(std::filesystem::equivalent(found[0].file, dir / "meshes" / "man.off"));

  test::write_text(dir / "lists" / "bad.txt", "../meshes/man.off\n../meshes/gone.off\n");
  const std::string missing = error_of([&] {
    discover_batch_inputs({dir / "lists" / "bad.txt"}, dir / "out", mesh_file_extensions());
  });
  CHECK(missing.find("bad.txt:2: no such file or folder '../meshes/gone.off'") !=
        std::string::npos);
  test::write_text(dir / "lists" / "odd.txt", "../lists/bad.txt\n");
  CHECK(error_of([&] {
          discover_batch_inputs({dir / "lists" / "odd.txt"}, dir / "out", mesh_file_extensions());
        }).find("odd.txt:1: '../lists/bad.txt' is not a mesh file") != std::string::npos);
  CHECK(error_of([&] {
          discover_batch_inputs({dir / "nothing"}, dir / "out", mesh_file_extensions());
        }).find("nothing: no such file or folder") != std::string::npos);
  CHECK(error_of([&] {
          discover_batch_inputs({dir / "lists"}, dir / "out", mesh_file_extensions());
        }).find("no mesh files") != std::string::npos);
}

TEST_CASE("names are stems; colliding ones get the hash of their relative path, sorted by name") {
  const std::vector<std::string>& extensions = mesh_file_extensions();
  const std::vector<BatchInput> inputs = {{"in/zed.obj", "zed.obj"},
                                          {"in/b/man.off", "b/man.off"},
                                          {"in/a/man.obj", "a/man.obj"},
                                          {"in/batch.json.off", "batch.json.off"}};
  const auto assets = batch_asset_names(inputs, extensions);
  REQUIRE(assets.size() == 4);
  const std::string a = "man-" + sha256_hex("a/man.obj").substr(0, 8);
  const std::string b = "man-" + sha256_hex("b/man.off").substr(0, 8);
  std::vector<std::string> names;
  for (const BatchAsset& asset : assets) names.push_back(asset.name);
  std::vector<std::string> expected = {"batch.json-" + sha256_hex("batch.json.off").substr(0, 8), a,
                                       b, "zed"};
  std::sort(expected.begin(), expected.end());
  CHECK(names == expected);
  // The same inputs in another order give the same names in the same order.
  const auto again = batch_asset_names({inputs[3], inputs[1], inputs[0], inputs[2]}, extensions);
  for (std::size_t i = 0; i < assets.size(); ++i) {
    CHECK(again[i].name == assets[i].name);
    CHECK(again[i].input == assets[i].input);
  }
  // The same relative path under two INPUT folders: the whole path decides.
  const auto deeper =
      batch_asset_names({{"x/man.off", "man.off"}, {"y/man.off", "man.off"}}, extensions);
  CHECK(deeper[0].name != deeper[1].name);
}

TEST_CASE("the shares of a split are disjoint, cover every asset and go by index mod N") {
  for (const int tasks : {1, 3, 4, 7}) {
    std::set<std::size_t> seen;
    for (int task = 0; task < tasks; ++task)
      for (const std::size_t i : share_of_task(10, task, tasks)) {
        CHECK(int(i % std::size_t(tasks)) == task);
        CHECK(seen.insert(i).second);
      }
    CHECK(seen.size() == 10);
  }
  CHECK(share_of_task(10, 1, 4) == std::vector<std::size_t>{1, 5, 9});
  CHECK_THROWS_AS(share_of_task(10, 4, 4), Error);
}

TEST_CASE("assets.txt lists every asset with its task and reads back; damage names the line") {
  const std::vector<BatchAsset> assets = {
      {"cow", "in/cow.off"}, {"man", "in/man.off"}, {"x", "in dir/x.obj"}};
  const std::string text = assets_list_text(assets, 2);
  CHECK(text.find("cow\t0\tin/cow.off\n") != std::string::npos);
  CHECK(text.find("man\t1\tin/man.off\n") != std::string::npos);
  const auto back = parse_assets_list(text, "assets.txt");
  REQUIRE(back.size() == 3);
  CHECK(back[2].name == "x");
  CHECK(back[2].input == "in dir/x.obj");
  CHECK(error_of([] {
          parse_assets_list("# h\ncow in/cow.off\n", "o/assets.txt");
        }).find("o/assets.txt:2: expected three tab-separated fields") != std::string::npos);
  CHECK(error_of([] {
          parse_assets_list("cow\tone\tin/cow.off\n", "assets.txt");
        }).find("assets.txt:1: the task 'one' is not a number") != std::string::npos);
  CHECK(error_of([] {
          parse_assets_list("../up\t0\tin/cow.off\n", "assets.txt");
        }).find("is no asset name") != std::string::npos);
}

TEST_CASE("reports give rows; batch.json and batch.csv sum them up") {
  nlohmann::ordered_json rig = {{"counts", {{"joints", 23}, {"roots", 1}, {"parts", 2}}},
                                {"labels", {{"plan", "biped"}}},
                                {"timings_ms", {{"total", 12.5}}}};
  const BatchInputStamp stamp{"in/man.off", 10, sha256_hex("man")};
  const auto ok = batch_report_json("ok", "", 1.23456, stamp, rig);
  CHECK(ok["seconds"] == 1.235);
  CHECK(ok["input"]["sha256"] == sha256_hex("man"));
  CHECK(batch_report_is_current(ok, stamp));
  CHECK_FALSE(batch_report_is_current(ok, {"in/man.off", 10, sha256_hex("woman")}));
  const auto failed = batch_report_json("failed", "in/x.off:3: bad, \"very\"", 0.5, stamp, nullptr);
  CHECK_FALSE(batch_report_is_current(failed, stamp));

  const BatchRow row = batch_row_from_report("man", ok);
  CHECK(row.joints == 23);
  CHECK(row.roots == 1);
  CHECK(row.parts == 2);
  CHECK(row.plan == "biped");
  CHECK(row.input == "in/man.off");
  const BatchRow bad = batch_row_from_report("x", failed);
  CHECK(bad.status == "failed");
  CHECK(bad.joints == 0);

  const std::string csv = batch_csv_text({row, bad});
  CHECK(csv ==
        "name,status,joints,roots,parts,plan,seconds,error\n"
        "man,ok,23,1,2,biped,1.235,\n"
        "x,failed,0,0,0,,0.500,\"in/x.off:3: bad, \"\"very\"\"\"\n");
  const auto summary = batch_summary_json({row, bad});
  CHECK(summary["counts"]["ok"] == 1);
  CHECK(summary["counts"]["failed"] == 1);
  const auto rows = batch_rows_from_json(summary);
  REQUIRE(rows.size() == 2);
  CHECK(rows[1].error == bad.error);

  // A resumed batch: the same rows skipped, other times; equal. A changed row is not.
  BatchRow skipped = row;
  skipped.status = "skipped";
  skipped.seconds = 9.0;
  CHECK(batch_summaries_equal(summary, batch_summary_json({skipped, bad})));
  BatchRow other = row;
  other.joints = 22;
  CHECK_FALSE(batch_summaries_equal(summary, batch_summary_json({other, bad})));
  BatchRow now_failed = row;
  now_failed.status = "failed";
  CHECK_FALSE(batch_summaries_equal(summary, batch_summary_json({now_failed, bad})));
}

TEST_CASE("merging marks an asset without a report failed and ignores damaged reports") {
  test::ScratchDir dir;
  const auto out = dir.path();
  write_file_atomically(
      out / "assets.txt",
      assets_list_text({{"a", "in/a.off"}, {"b", "in/b.off"}, {"c", "in/c.off"}}, 2));
  std::filesystem::create_directories(out / "a");
  std::filesystem::create_directories(out / "c");
  write_file_atomically(out / "a" / "report.json",
                        batch_report_json("ok", "", 1.0, {"in/a.off", 1, sha256_hex("a")},
                                          {{"counts", {{"joints", 5}}}})
                            .dump());
  test::write_text(out / "c" / "report.json", "{\"status\": \"ok\", \"inp");
  const auto rows = merge_batch_reports(out);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].status == "ok");
  CHECK(rows[0].joints == 5);
  CHECK(rows[1].status == "failed");
  CHECK(rows[1].error == "no report: its task did not finish");
  CHECK(rows[1].input == "in/b.off");
  CHECK(rows[2].status == "failed");
  write_batch_summary(out, rows);
  CHECK(read_file(out / "batch.csv")
            .starts_with("name,status,joints,roots,parts,plan,seconds,error\n"));
  CHECK(error_of([&] { merge_batch_reports(out / "a"); }).find("assets.txt") != std::string::npos);
}

TEST_CASE("the progress line shows done, failed, the current assets and the time left") {
  BatchProgress progress;
  progress.total = 10;
  progress.jobs = 2;
  progress.current = "cow";
  CHECK(batch_progress_line(progress) == "[..............................] 0/10, now cow");
  progress.done = 5;
  progress.failed = 1;
  progress.timed = 4;
  progress.timed_seconds = 40.0;  // 10 s each, 5 left, 2 at a time
  progress.current = "hand, man";
  CHECK(batch_progress_line(progress) ==
        "[###############...............] 5/10, 1 failed, now hand, man, about 25 s left");
  progress.done = 9;
  progress.jobs = 4;  // one left: the jobs do not share it
  CHECK(batch_progress_line(progress).ends_with("9/10, 1 failed, now hand, man, about 10 s left"));
  progress.done = 10;
  progress.current.clear();
  CHECK(batch_progress_line(progress) == "[##############################] 10/10, 1 failed");
  CHECK(batch_duration_text(42.4) == "42 s");
  CHECK(batch_duration_text(185) == "3 min 5 s");
  CHECK(batch_duration_text(7800) == "2 h 10 min");
}

}  // namespace a3d
