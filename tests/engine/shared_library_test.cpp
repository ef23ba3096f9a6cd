// Libraries loaded on first use: a missing library or function is an a3d::Error of the kind
// the caller chose, naming what is missing and what needed it, never a crash.
#include "engine/shared_library.h"

#include <doctest/doctest.h>

#include <string>

namespace a3d {
namespace {

TEST_CASE("a missing library is an error naming it and what needed it") {
  try {
    const SharedLibrary missing("libanimate3d-not-installed.so.7", "writing a video",
                                ErrorKind::kCannotWrite);
    FAIL("a library that does not exist was opened");
  } catch (const SharedLibraryError& error) {
    const std::string what = error.what();
    CHECK(error.kind() == ErrorKind::kCannotWrite);
    CHECK(what.find("cannot load libanimate3d-not-installed.so.7") != std::string::npos);
    CHECK(what.find("writing a video") != std::string::npos);
  }
}

TEST_CASE("a function the library lacks is an error naming both") {
  // libm is part of every C++ program's runtime, so it is there to open.
  const SharedLibrary math("libm.so.6", "a test", ErrorKind::kInternal);
  double (*cosine)(double) = nullptr;
  math.bind(cosine, "cos");
  REQUIRE(static_cast<bool>(cosine));
  CHECK(cosine(0.0) == doctest::Approx(1.0));
  void (*missing)() = nullptr;
  try {
    math.bind(missing, "a3d_no_such_function");
    FAIL("a function that does not exist was found");
  } catch (const SharedLibraryError& error) {
    const std::string what = error.what();
    CHECK(error.kind() == ErrorKind::kInternal);
    CHECK(what.find("libm.so.6 has no function a3d_no_such_function") != std::string::npos);
  }
  CHECK_FALSE(static_cast<bool>(missing));
}

}  // namespace
}  // namespace a3d
