#include "engine/text_file.h"

#include <doctest/doctest.h>
#include <cmath>

namespace a3d {

TEST_CASE("the line reader skips comments and blank lines and counts LF, CRLF and lone CR alike") {
  TextLineReader reader("# header\n\nalpha 1 2\r\nbeta x # trailing comment\rgamma\n", "t.txt");
  REQUIRE(reader.next());
  CHECK(reader.line() == 3);
  CHECK(reader.size() == 3);
  CHECK(reader.token(0) == "alpha");
  CHECK(reader.integer(1, "first") == 1);
  REQUIRE(reader.next());
  CHECK(reader.line() == 4);
  CHECK(reader.size() == 2);
  REQUIRE(reader.next());
  CHECK(reader.line() == 5);
  CHECK(reader.token(0) == "gamma");
  CHECK_FALSE(reader.next());
}

TEST_CASE("the line reader's errors name the file, the line and the field") {
  TextLineReader reader("a 1.5 nan two\n", "f.txt");
  REQUIRE(reader.next());
  CHECK(reader.number(1, "x") == 1.5);
  CHECK_THROWS_WITH_AS(reader.number(2, "y"), "f.txt:1: y: 'nan' is not a finite number",
                       TextFileError);
  CHECK_THROWS_WITH_AS(reader.integer(3, "count"), "f.txt:1: count: 'two' is not a whole number",
                       TextFileError);
  CHECK_THROWS_WITH_AS(reader.expect_fields(2, "a record"),
                       "f.txt:1: a record needs 2 fields, found 4", TextFileError);
  CHECK_THROWS_AS(reader.token(9), TextFileError);
}

TEST_CASE("numbers are written in the shortest form that reads back exactly") {
  for (const double value : {0.1, 1.0 / 3.0, -2.5e-300, 123456789.0, 6.02214076e23}) {
    std::string text;
    append_number(text, value);
    CHECK(std::stod(text) == value);
  }
  std::string text;
  append_number(text, 0.1f);
  CHECK(text == "0.1");
}

}  // namespace a3d
