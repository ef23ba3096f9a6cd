// same_batch A/batch.json B/batch.json: whether two batch.json files describe the same batch,
// as batch_summaries_equal (app/document/batch.h) decides it: the same assets with the same fields,
// ignoring `seconds` and `timings_ms`, `skipped` counted as `ok`. Prints the rows that differ;
// exit code 0 the same, 1 different, 2 a file that is no batch.json.
#include "app/document/batch.h"
#include "engine/error.h"
#include "engine/file_io.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <iostream>

namespace {

nlohmann::ordered_json read_summary(const char* file) {
  nlohmann::ordered_json summary = nlohmann::ordered_json::parse(a3d::read_file(file));
  if (!summary.is_object() || !summary.contains("assets") || !summary["assets"].is_array()) {
    throw a3d::Error(a3d::ErrorKind::kBadInput, std::string(file) + ": no \"assets\" array");
  }
  return summary;
}

// One row as a summary of its own, for batch_summaries_equal.
nlohmann::ordered_json row_summary(const nlohmann::ordered_json& row) {
  nlohmann::ordered_json summary;
  summary["assets"] = nlohmann::ordered_json::array({row});
  return summary;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: same_batch A/batch.json B/batch.json\n";
    return 2;
  }
  nlohmann::ordered_json a, b;
  try {
    a = read_summary(argv[1]);
    b = read_summary(argv[2]);
  } catch (const std::exception& error) {
    std::cerr << "same_batch: " << error.what() << '\n';
    return 2;
  }
  const nlohmann::ordered_json& rows_a = a["assets"];
  const nlohmann::ordered_json& rows_b = b["assets"];
  if (rows_a.size() != rows_b.size()) {
    std::cout << "same_batch: " << rows_a.size() << " assets in " << argv[1] << ", "
              << rows_b.size() << " in " << argv[2] << '\n';
    return 1;
  }
  std::size_t differing = 0;
  for (std::size_t i = 0; i < rows_a.size(); ++i) {
    if (a3d::batch_summaries_equal(row_summary(rows_a[i]), row_summary(rows_b[i]))) continue;
    ++differing;
    std::cout << "same_batch: the assets differ:\n  " << rows_a[i].dump() << "\n  "
              << rows_b[i].dump() << '\n';
  }
  // The rows alike, the whole too (the counts, whatever else a summary holds).
  if (differing == 0 && !a3d::batch_summaries_equal(a, b)) {
    std::cout << "same_batch: the rows agree, the summaries do not:\n  " << a.dump() << "\n  "
              << b.dump() << '\n';
    return 1;
  }
  if (differing > 0) return 1;
  std::cout << "same_batch: the same " << rows_a.size() << " assets\n";
  return 0;
}
