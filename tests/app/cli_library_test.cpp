// `animate3d library`: add, match, rig, list and remove against a scratch library file.
#include "app/cli/cli.h"

#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"
#include "tests/postgres_server.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>
#include <sstream>

namespace a3d {
namespace {

struct Result {
  int code = -1;
  std::string out, err;
};

Result library(std::vector<std::string> args, const std::filesystem::path& file) {
  args.insert(args.begin(), "library");
  args.push_back("--library");
  args.push_back(file.string());
  std::ostringstream out, err;
  const CommandLineOutcome outcome = run_command_line(args, out, err);
  return {std::get<int>(outcome), out.str(), err.str()};
}

std::string mesh(const std::string& name) {
  return test::test_mesh(name).string();
}

}  // namespace

TEST_CASE("library add, match, rig, list and remove work end to end") {
  test::ScratchDir dir;
  const auto db = dir / "lib.sqlite";
  CHECK(library({"add", mesh("cow.off")}, db).code == kExitOk);
  // A skeleton given by file is stored as it is.
  write_skeleton(dir / "man.skel", [] {
    Skeleton s;
    s.joints.push_back({"root", -1, glm::dvec3(0.0, 0.9, 0.0), 0.1});
    s.joints.push_back({"head", 0, glm::dvec3(0.0, 1.6, 0.0), 0.05});
    return s;
  }());
  const Result added = library({"add", mesh("man.off"), "--skel", (dir / "man.skel").string()}, db);
  CHECK(added.code == kExitOk);
  CHECK(added.out.find("2 joints") != std::string::npos);
  CHECK(library({"add", mesh("cow.off")}, db).code == kExitBadInput);  // the name is taken

  const Result match = library({"match", mesh("cow.off"), "--json"}, db);
  REQUIRE(match.code == kExitOk);
  const auto doc = nlohmann::json::parse(match.out);
  CHECK(doc["action"] == "reuse");
  CHECK(doc["matches"][0]["name"] == "cow");
  CHECK(doc["matches"][0]["similarity"].get<double>() == doctest::Approx(1.0).epsilon(1e-9));
  // Places beyond what the decision ranks are asked for with --top.
  const auto two =
      nlohmann::json::parse(library({"match", mesh("cow.off"), "--json", "--top", "2"}, db).out);
  REQUIRE(two["matches"].size() == 2);
  CHECK(two["matches"][0]["name"] == "cow");
  CHECK(two["matches"][1]["similarity"].get<double>() < 0.8);
  // A stranger is decided without ranking models too far off to be used, and says so.
  const Result stranger = library({"match", mesh("knot.off")}, db);
  REQUIRE(stranger.code == kExitOk);
  CHECK(stranger.out.find("0 compared in full") != std::string::npos);
  CHECK(stranger.out.find("--top 10 ranks the 10 closest") != std::string::npos);
  CHECK(stranger.out.find("compute:") != std::string::npos);
  const auto ranked =
      nlohmann::json::parse(library({"match", mesh("knot.off"), "--json", "--top", "1"}, db).out);
  REQUIRE(ranked["matches"].size() == 1);
  CHECK(ranked["action"] == "compute");

  const Result rig = library({"rig", mesh("cow.off"), "--out", (dir / "out").string()}, db);
  REQUIRE(rig.code == kExitOk);
  CHECK(rig.out.rfind("reuse:", 0) == 0);
  const Skeleton skeleton = read_skeleton(dir / "out" / "cow.skel");
  CHECK(skeleton.joints.size() > 10);
  CHECK(read_skin_weights(dir / "out" / "cow.weights", skeleton).vertices.size() > 1000);

  const Result elephant =
      library({"rig", mesh("elephant.off"), "--out", (dir / "out").string(), "--add"}, db);
  CHECK(elephant.code == kExitOk);
  CHECK(elephant.out.rfind("compute:", 0) == 0);
  CHECK(elephant.out.find("added #") != std::string::npos);

  const Result list = library({"list", "--json"}, db);
  CHECK(nlohmann::json::parse(list.out)["models"].size() == 3);
  CHECK(library({"remove", "man"}, db).code == kExitOk);
  CHECK(library({"remove", "man"}, db).code == kExitBadInput);
  CHECK(library({"list"}, db).out.find("2 models") != std::string::npos);
}

TEST_CASE("library refuses bad command lines and foreign files with the right exit code") {
  test::ScratchDir dir;
  CHECK(library({"frobnicate"}, dir / "l.sqlite").code == kExitUsage);
  CHECK(library({"rig", mesh("cow.off")}, dir / "l.sqlite").code == kExitUsage);  // no --out
  CHECK(library({"match", mesh("cow.off"), "--average-threshold", "2"}, dir / "l.sqlite").code ==
        kExitUsage);
  const Result missing = library({"match", (dir / "nothing.off").string()}, dir / "l.sqlite");
  CHECK(missing.code == kExitBadInput);
  CHECK(missing.err.find("nothing.off") != std::string::npos);
  test::write_text(dir / "text.sqlite", "plain text\n");
  const Result foreign = library({"list"}, dir / "text.sqlite");
  CHECK(foreign.code == kExitBadInput);
  CHECK(foreign.err.find("text.sqlite: not an Animate3D skeleton library") != std::string::npos);
}

}  // namespace a3d

namespace a3d {

TEST_CASE("library copy adds every model to another library and refuses names taken") {
  test::ScratchDir dir;
  const auto first = dir / "first.sqlite";
  CHECK(library({"add", mesh("cow.off")}, first).code == kExitOk);
  CHECK(library({"add", mesh("eight.off"), "--name", "figure"}, first).code == kExitOk);
  const auto second = dir / "second.sqlite";
  auto copy = [](const std::vector<std::string>& args) {
    std::vector<std::string> full{"library", "copy"};
    full.insert(full.end(), args.begin(), args.end());
    std::ostringstream out, err;
    const CommandLineOutcome outcome = run_command_line(full, out, err);
    return Result{std::get<int>(outcome), out.str(), err.str()};
  };
  const Result copied = copy({first.string(), second.string()});
  CHECK(copied.code == kExitOk);
  CHECK(copied.out.find("copied 2 models") != std::string::npos);
  const Result list = library({"list", "--json"}, second);
  const auto models = nlohmann::json::parse(list.out).at("models");
  REQUIRE(models.size() == 2);
  CHECK(models[0].at("name") == "cow");
  CHECK(models[1].at("name") == "figure");
  CHECK(models[0].at("thumbnail") == true);
  // The same matches from the copy.
  const Result a = library({"match", mesh("cow.off"), "--json"}, first);
  const Result b = library({"match", mesh("cow.off"), "--json"}, second);
  const auto ma = nlohmann::json::parse(a.out), mb = nlohmann::json::parse(b.out);
  CHECK(ma.at("action") == mb.at("action"));
  CHECK(ma.at("matches")[0].at("similarity") == mb.at("matches")[0].at("similarity"));
  // Again: every name is taken now; nothing is copied, the exit code says bad input.
  const Result again = copy({first.string(), second.string()});
  CHECK(again.code == kExitBadInput);
  CHECK(again.err.find("already holds 2 models") != std::string::npos);
  CHECK(library({"list"}, second).out.find("2 models") != std::string::npos);
  // Usage: two locations, no more, not the same; a missing FROM is bad input.
  CHECK(copy({first.string()}).code == kExitUsage);
  CHECK(copy({first.string(), second.string(), "third"}).code == kExitUsage);
  CHECK(copy({first.string(), first.string()}).code == kExitUsage);
  CHECK(copy({first.string(), second.string(), "--library", "x"}).code == kExitUsage);
  const Result missing = copy({(dir / "none.sqlite").string(), second.string()});
  CHECK(missing.code == kExitBadInput);
  CHECK(missing.err.find("none.sqlite: no such library") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "none.sqlite"));
}

}  // namespace a3d

namespace a3d {

TEST_CASE("every library command takes a postgresql:// URL, and copies between kinds match alike") {
  test::ScratchDir dir;
  const std::string url = test::postgres_server().create_database();
  auto at = [](std::vector<std::string> args, const std::string& location) {
    args.insert(args.begin(), "library");
    args.push_back("--library");
    args.push_back(location);
    std::ostringstream out, err;
    const CommandLineOutcome outcome = run_command_line(args, out, err);
    return Result{std::get<int>(outcome), out.str(), err.str()};
  };
  CHECK(at({"add", mesh("cow.off")}, url).code == kExitOk);
  CHECK(at({"add", mesh("eight.off"), "--name", "figure"}, url).code == kExitOk);
  CHECK(at({"add", mesh("cow.off")}, url).code == kExitBadInput);  // the name is taken
  const Result list = at({"list", "--json"}, url);
  REQUIRE(list.code == kExitOk);
  const auto listed = nlohmann::json::parse(list.out);
  CHECK(listed.at("library") == url);
  CHECK(listed.at("models").size() == 2);
  CHECK(listed.at("models")[0].at("thumbnail") == true);
  CHECK(at({"thumbnail", "cow", "-o", (dir / "cow.png").string()}, url).code == kExitOk);
  CHECK(std::filesystem::file_size(dir / "cow.png") > 100);
  const Result rig = at({"rig", mesh("cow.off"), "--out", (dir / "out").string(), "--json"}, url);
  REQUIRE(rig.code == kExitOk);
  CHECK(nlohmann::json::parse(rig.out).at("action") == "reuse");

  // SQLite -> PostgreSQL -> SQLite through the command, then the same matches everywhere.
  const std::string first = (dir / "first.sqlite").string();
  CHECK(at({"add", mesh("hand.off")}, first).code == kExitOk);
  CHECK(at({"add", mesh("femur.off")}, first).code == kExitOk);
  auto copy = [](const std::string& from, const std::string& to) {
    std::ostringstream out, err;
    return std::get<int>(run_command_line({"library", "copy", from, to}, out, err));
  };
  CHECK(copy(first, url) == kExitOk);
  const std::string last = (dir / "last.sqlite").string();
  CHECK(copy(url, last) == kExitOk);
  CHECK(copy(first, url) == kExitBadInput);  // hand and femur are there now
  for (const std::string query : {"cow.off", "hand.off", "femur.off", "knot.off"}) {
    CAPTURE(query);
    const auto on_server = nlohmann::json::parse(at({"match", mesh(query), "--json"}, url).out);
    const auto copied = nlohmann::json::parse(at({"match", mesh(query), "--json"}, last).out);
    CHECK(on_server.at("models") == 4);
    CHECK(copied.at("models") == 4);
    CHECK(on_server.at("action") == copied.at("action"));
    REQUIRE(on_server.at("matches").size() == copied.at("matches").size());
    for (std::size_t m = 0; m < on_server.at("matches").size(); ++m) {
      CHECK(on_server["matches"][m].at("name") == copied["matches"][m].at("name"));
      CHECK(on_server["matches"][m].at("similarity") == copied["matches"][m].at("similarity"));
    }
  }
  const auto hand = nlohmann::json::parse(at({"match", mesh("hand.off"), "--json"}, first).out);
  CHECK(hand.at("matches")[0].at("name") == "hand");
  CHECK(at({"remove", "figure"}, url).code == kExitOk);
  CHECK(at({"list"}, url).out.find("3 models") != std::string::npos);

  // A server that is not there: bad input naming it, not a crash.
  const Result down =
      at({"list"}, "postgresql:///lib?host=" + dir.path().string() + "&user=postgres");
  CHECK(down.code == kExitBadInput);
  CHECK(down.err.find("cannot connect to the library") != std::string::npos);
}

}  // namespace a3d
