// Shared ground for Animate3D's line-based text formats (.skel, .weights, .a3d): strict
// reading with errors that name the file and line, and number formatting that reads back
// bit for bit.
#pragma once

#include "engine/error.h"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace a3d {

// "file:line: message", or "file: message" when line is 0: how every message about a place
// in a file reads.
std::string located_message(const std::filesystem::path& file, int line,
                            const std::string& message);

// A file that cannot be read as its format; what() is "file:line: problem" ("file: problem"
// when line is 0).
class TextFileError : public Error {  // ErrorKind::kBadInput
 public:
  TextFileError(const std::filesystem::path& file, int line, const std::string& problem);
  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  std::filesystem::path file_;
  int line_;
  std::string problem_;
};

// A text file's contents; an unreadable file is a TextFileError at line 0.
std::string read_text_file(const std::filesystem::path& file);

// The first line every versioned Animate3D format starts with: MAGIC VERSION [more fields].
struct TextFormatHeader {
  const char* magic;         // "animate3d_skeleton"
  const char* format;        // "an Animate3D skeleton", for messages
  const char* first_line;    // "animate3d_skeleton VERSION", as the message shows it
  const char* version_name;  // "skeleton format version"
  long newest_version;
  std::size_t fields = 2;
};

// Walks the lines that carry content (blank lines and `#` comments skipped), split on
// whitespace. Every accessor that finds something wrong throws TextFileError at that line.
class TextLineReader {
 public:
  TextLineReader(std::string text, std::filesystem::path file);
  // Reads the file; an unreadable one is a TextFileError at line 0.
  static TextLineReader from_file(const std::filesystem::path& file);

  bool next();  // to the next line with content; false at the end
  int line() const { return line_number_; }
  const std::filesystem::path& file() const { return file_; }
  std::size_t size() const { return tokens_.size(); }
  const std::string& token(std::size_t i) const;

  [[noreturn]] void fail(const std::string& problem) const;
  // Throws unless the line has exactly `count` fields; `what` names the record.
  void expect_fields(std::size_t count, const char* what) const;
  void expect_keyword(std::size_t i, const char* keyword) const;
  double number(std::size_t i, const char* what) const;  // finite
  long integer(std::size_t i, const char* what) const;
  // Moves to the next line and checks it starts with `keyword`; throws at the end of file.
  void next_record(const char* keyword);
  // The next line as `keyword COUNT` (a table's size); returns COUNT, `what` naming it in
  // messages ("joint count"). The range is the caller's to check, in its format's words.
  long next_count(const char* keyword, const char* what);
  // The next line as the table row `keyword INDEX ...` of `fields` fields, `what` naming it
  // ("a joint"); rows are numbered from 0 in order, so INDEX must be `index`.
  void next_row(const char* keyword, std::size_t fields, const char* what, long index);
  // The last line is `end` alone and nothing follows it.
  void expect_end();
  // Reads the first line as `header` describes it and returns its version (1 to newest);
  // an empty file, another magic word, a wrong field count or an unknown version throws.
  long read_header(const TextFormatHeader& header);

 private:
  std::string text_;
  std::filesystem::path file_;
  std::size_t cursor_ = 0;
  int line_number_ = 0;
  int next_line_number_ = 1;
  std::vector<std::string> tokens_;
};

// Shortest text that reads back to the same value.
void append_number(std::string& out, double value);
void append_number(std::string& out, float value);
void append_number(std::string& out, long value);
inline void append_number(std::string& out, int value) {
  append_number(out, long(value));
}

}  // namespace a3d
