// The skeleton library on disk: one SQLite database file (schema in docs/formats.md).
//
// Safe for two app instances at once: the file is in WAL mode (readers never wait for a
// writer), every connection waits up to `busy_timeout_ms` for a lock instead of failing, and
// every change is one IMMEDIATE transaction. A schema_version table says which layout the
// file has; a newer one, a foreign SQLite database or a file that is not SQLite at all is
// refused with a LibraryStoreError naming the file, before anything is written to it.
#pragma once

#include "engine/error.h"
#include "skeleton/skeleton_library.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;

namespace a3d {

// 2 added thumbnails; a version 1 file is upgraded in place when opened.
constexpr int kLibrarySchemaVersion = 2;

class LibraryStoreError : public Error {
 public:
  explicit LibraryStoreError(const std::string& what) : Error(ErrorKind::kBadInput, what) {}
};

// $XDG_DATA_HOME/animate3d/library.sqlite, else ~/.local/share/animate3d/library.sqlite;
// empty when neither variable is set.
std::filesystem::path default_library_path();

struct LibraryRecord {
  std::int64_t id = 0;
  std::string name;
  std::string source;  // the mesh file it was made from, as given
  std::string added;   // UTC, ISO 8601
  int joints = 0;
  int vertices = 0;
  int triangles = 0;
};

class SkeletonLibraryStore {
 public:
  // Opens or creates the database. Throws LibraryStoreError.
  explicit SkeletonLibraryStore(const std::filesystem::path& file, int busy_timeout_ms = 10000);
  ~SkeletonLibraryStore();
  SkeletonLibraryStore(const SkeletonLibraryStore&) = delete;
  SkeletonLibraryStore& operator=(const SkeletonLibraryStore&) = delete;

  const std::filesystem::path& file() const { return file_; }

  // `skeleton` in the descriptor's unit box (normalize_skeleton). Throws LibraryStoreError,
  // also when the name is taken.
  std::int64_t add(const std::string& name, const std::string& source,
                   const ShapeDescriptor& descriptor, const Skeleton& unit_skeleton, int vertices,
                   int triangles);
  std::vector<LibraryRecord> list() const;
  std::vector<LibraryEntry> load_entries() const;  // everything match needs, in id order
  std::optional<LibraryRecord> find(const std::string& id_or_name) const;
  bool remove(std::int64_t id);  // with its thumbnail
  // A small PNG picture of the model, for the window's list of matches.
  void set_thumbnail(std::int64_t id, const std::vector<std::uint8_t>& png);
  std::optional<std::vector<std::uint8_t>> thumbnail(std::int64_t id) const;

 private:
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
};

}  // namespace a3d
