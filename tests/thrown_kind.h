// What the tests check of a refusal: the kind of a3d::Error it is, which the command line turns
// into the exit code (engine/error.h).
#pragma once

#include "engine/error.h"

#include <optional>

namespace a3d::test {

// The kind of the a3d::Error that `work` throws; none when it throws nothing. Any other
// exception passes through and fails the test.
template <typename Work>
std::optional<ErrorKind> thrown_kind(Work&& work) {
  try {
    work();
  } catch (const Error& error) {
    return error.kind();
  }
  return std::nullopt;
}

}  // namespace a3d::test
