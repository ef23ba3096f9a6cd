#include "app/app_log.h"

#include <doctest/doctest.h>
#include <thread>

namespace a3d {

TEST_CASE("the log keeps every message in order with its level, even from several threads") {
  AppLog log;
  log.info("opened");
  log.warning("dropped a face");
  log.error("cannot read");
  auto entries = log.entries();
  REQUIRE(entries.size() == 3);
  CHECK(entries[1].level == LogLevel::kWarning);
  CHECK(entries[2].text == "cannot read");

  std::vector<std::thread> workers;
  for (int t = 0; t < 4; ++t) {
    workers.emplace_back([&log] {
      for (int i = 0; i < 250; ++i) log.info("progress");
    });
  }
  for (auto& worker : workers) worker.join();
  CHECK(log.size() == 1003);
  log.clear();
  CHECK(log.size() == 0);
}

TEST_CASE("log times read as hours, minutes and seconds") {
  const std::string text = format_log_time(std::chrono::system_clock::now());
  CHECK(text.size() == 8);
  CHECK(text[2] == ':');
  CHECK(text[5] == ':');
}

}  // namespace a3d
