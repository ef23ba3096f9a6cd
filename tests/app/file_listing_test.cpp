#include "app/document/file_listing.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>

namespace a3d {

TEST_CASE("the browser lists folders first, then meshes by name, and hides the rest") {
  test::ScratchDir dir;
  std::filesystem::create_directories(dir / "zoo");
  std::filesystem::create_directories(dir / "Archive");
  std::filesystem::create_directories(dir / ".hidden");
  test::write_text(dir / "b.OBJ", "v 0 0 0\n");
  test::write_text(dir / "a.off", "OFF\n0 0 0\n");
  test::write_text(dir / "notes.txt", "no");
  test::write_text(dir / ".secret.off", "OFF\n");
  const DirectoryListing listing = list_directory(dir.path(), {".off", ".obj"});
  CHECK(listing.problem.empty());
  REQUIRE(listing.entries.size() == 4);
  CHECK(listing.entries[0].name == "Archive");
  CHECK(listing.entries[1].name == "zoo");
  CHECK(listing.entries[2].name == "a.off");
  CHECK(listing.entries[2].size == 10);
  CHECK(listing.entries[3].name == "b.OBJ");
}

TEST_CASE("a directory that cannot be read gives a problem, not an exception") {
  const DirectoryListing listing = list_directory("/nonexistent/folder", {".off"});
  CHECK(listing.entries.empty());
  CHECK(listing.problem.find("/nonexistent/folder") != std::string::npos);
}

TEST_CASE("file sizes read the way a person writes them") {
  CHECK(format_file_size(512) == "512 B");
  CHECK(format_file_size(173779) == "169.7 KB");
  CHECK(format_file_size(1622939) == "1.5 MB");
}

}  // namespace a3d
