#include "app/settings.h"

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
       {"{not json", "{\"version\": 1}", "{\"version\": 99, \"recent_files\": []}",
        "{\"version\": 1, \"recent_files\": [3]}", ""}) {
    test::write_text(dir / "settings.json", contents);
    std::string problem;
    CHECK(RecentFiles::load(dir / "settings.json", &problem).files().empty());
    CHECK(problem.find("settings.json") != std::string::npos);
  }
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
