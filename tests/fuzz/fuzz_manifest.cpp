// A project package's manifest.json (parse_project_manifest).
#include "app/document/project.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    a3d::parse_project_manifest(a3d::fuzz::text_of(data, size), "manifest.json");
  } catch (const a3d::ProjectError&) {
  }
  return 0;
}
