#include "app/document/settings.h"

#include "app/document/library_store.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <cstdlib>

namespace a3d {

TEST_CASE("recent files keep the newest first, without duplicates, up to their capacity") {
  RecentFiles recent(3);
  recent.add("/models/a.off");
  recent.add("/models/b.off");
  recent.add("/models/a.off");
  REQUIRE(recent.files().size() == 2);
  CHECK(recent.files()[0] == "/models/a.off");
  recent.add("/models/c.off");
  recent.add("/models/d.off");
  REQUIRE(recent.files().size() == 3);
  CHECK(recent.files()[0] == "/models/d.off");
  CHECK(recent.files()[2] == "/models/a.off");
}

TEST_CASE("recent files survive a save and a load in the same order") {
  test::ScratchDir dir;
  RecentFiles recent;
  recent.add("/models/a.off");
  recent.add("/models/b.obj");
  recent.save(dir / "nested" / "settings.json");
  std::string problem;
  const RecentFiles loaded = RecentFiles::load(dir / "nested" / "settings.json", &problem);
  CHECK(problem.empty());
  CHECK(loaded.files() == recent.files());
}

TEST_CASE("a missing settings file is an empty list and no problem") {
  test::ScratchDir dir;
  std::string problem;
  CHECK(RecentFiles::load(dir / "settings.json", &problem).files().empty());
  CHECK(problem.empty());
}

TEST_CASE("a damaged settings file is an empty list and a problem naming it, not a crash") {
  test::ScratchDir dir;
  for (const char* contents :
       {"{not json", "{\"version\": 99, \"recent_files\": []}",
        "{\"version\": 1, \"recent_files\": [3]}", "{\"recent_files\": \"a.off\"}", ""}) {
    test::write_text(dir / "settings.json", contents);
    std::string problem;
    CHECK(RecentFiles::load(dir / "settings.json", &problem).files().empty());
    CHECK(problem.find("settings.json") != std::string::npos);
  }
}

TEST_CASE("a settings file written by hand with only the library is no problem") {
  test::ScratchDir dir;
  test::write_text(dir / "settings.json",
                   "{\"library\": \"postgresql://studio@db.example/characters\"}");
  std::string problem;
  CHECK(RecentFiles::load(dir / "settings.json", &problem).files().empty());
  CHECK(problem.empty());
  CHECK(read_library_location(dir / "settings.json") ==
        "postgresql://studio@db.example/characters");
}

TEST_CASE("the config directory follows XDG_CONFIG_HOME") {
  const char* previous = std::getenv("XDG_CONFIG_HOME");
  const std::string saved = previous ? previous : "";
  ::setenv("XDG_CONFIG_HOME", "/tmp/xdg-test", 1);
  CHECK(config_directory() == std::filesystem::path("/tmp/xdg-test/animate3d"));
  if (previous)
    ::setenv("XDG_CONFIG_HOME", saved.c_str(), 1);
  else
    ::unsetenv("XDG_CONFIG_HOME");
}

}  // namespace a3d

namespace a3d {

TEST_CASE("the library's location is kept in settings.json beside the other settings") {
  test::ScratchDir dir;
  const auto file = dir / "config" / "settings.json";
  CHECK(read_library_location(file).empty());
  RecentFiles recent;
  recent.add("/models/a.off");
  recent.save(file);
  save_library_location(file, "postgresql://studio@db.example/characters");
  CHECK(read_library_location(file) == "postgresql://studio@db.example/characters");
  std::string problem;
  const RecentFiles back = RecentFiles::load(file, &problem);  // the recent files stayed
  CHECK(problem.empty());
  REQUIRE(back.files().size() == 1);
  recent.add("/models/b.off");
  recent.save(file);  // and a save of the recent files keeps the library
  CHECK(read_library_location(file) == "postgresql://studio@db.example/characters");
  // --library first, then the settings, then the default file.
  CHECK(choose_library_location("/given.sqlite", file) == "/given.sqlite");
  CHECK(choose_library_location("", file) == "postgresql://studio@db.example/characters");
  save_library_location(file, "");
  CHECK(read_library_location(file).empty());
  CHECK(RecentFiles::load(file, &problem).files().size() == 2);
  CHECK(choose_library_location("", file) == default_library_path().string());
  test::write_text(file, "{ damaged");
  CHECK(read_library_location(file).empty());
}

}  // namespace a3d
