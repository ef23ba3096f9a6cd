#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

namespace {

// A skipped test case is not a passed one: each case skipped by its own decorator (not by a
// command-line filter) is printed, and appended to the file $ANIMATE3D_SKIP_LOG names, which
// `make test` lists after the suite.
class SkipListener : public doctest::IReporter {
 public:
  explicit SkipListener(const doctest::ContextOptions& options) : options_(options) {}

  void test_case_skipped(const doctest::TestCaseData& test) override {
    if (!test.m_skip) return;
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(stdout, "skipped: %s (%s:%u)\n", test.m_name, test.m_file.c_str(), test.m_line);
    const char* log = std::getenv("ANIMATE3D_SKIP_LOG");
    if (log == nullptr || *log == '\0') return;
    if (std::FILE* file = std::fopen(log, "a")) {
      const std::string binary = options_.binary_name.c_str();
      std::fprintf(file, "%s: %s (%s:%u)\n", binary.substr(binary.rfind('/') + 1).c_str(),
                   test.m_name, test.m_file.c_str(), test.m_line);
      std::fclose(file);
    }
  }

  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats&) override {}
  void test_case_start(const doctest::TestCaseData&) override {}
  void test_case_reenter(const doctest::TestCaseData&) override {}
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}

 private:
  const doctest::ContextOptions& options_;
  std::mutex mutex_;
};

REGISTER_LISTENER("skips", 1, SkipListener);

}  // namespace
