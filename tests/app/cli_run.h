// The command line run in the test's process, its output caught: what the CLI tests check.
#pragma once

#include "app/cli/cli.h"

#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace a3d::test {

struct Run {
  CommandLineOutcome outcome;
  std::string out, err;
  int exit_code() const { return std::get<int>(outcome); }
};

inline Run run(const std::vector<std::string>& args, const RenderRunner& render = {}) {
  std::ostringstream out, err;
  CommandLineOutcome outcome = run_command_line(args, out, err, render);
  return {outcome, out.str(), err.str()};
}

}  // namespace a3d::test
