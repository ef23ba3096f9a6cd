#include "engine/text_file.h"

#include "engine/file_io.h"

#include <array>
#include <charconv>
#include <cmath>

namespace a3d {

std::string located_message(const std::filesystem::path& file, int line,
                            const std::string& problem) {
  std::string message = file.string();
  if (line > 0) {
    message += ':';
    message += std::to_string(line);
  }
  message += ": ";
  message += problem;
  return message;
}

TextFileError::TextFileError(const std::filesystem::path& file, int line,
                             const std::string& problem)
    : Error(ErrorKind::kBadInput, located_message(file, line, problem)),
      file_(file),
      line_(line),
      problem_(problem) {}

TextLineReader::TextLineReader(std::string text, std::filesystem::path file)
    : text_(std::move(text)), file_(std::move(file)) {}

std::string read_text_file(const std::filesystem::path& file) {
  try {
    return read_file(file);
  } catch (const FileError& error) {
    throw TextFileError(file, 0, error.what());
  }
}

TextLineReader TextLineReader::from_file(const std::filesystem::path& file) {
  return TextLineReader(read_text_file(file), file);
}

long TextLineReader::read_header(const TextFormatHeader& header) {
  if (!next()) throw TextFileError(file_, 0, std::string("empty file: not ") + header.format);
  if (token(0) != header.magic)
    fail(std::string("not ") + header.format + " (the first line must be '" + header.first_line +
         "')");
  expect_fields(header.fields, "the version line");
  const long version = integer(1, "version");
  if (version < 1 || version > header.newest_version)
    fail(std::string(header.version_name) + " " + std::to_string(version) +
         " is not supported (this build reads 1 to " + std::to_string(header.newest_version) + ")");
  return version;
}

bool TextLineReader::next() {
  while (cursor_ < text_.size()) {
    std::size_t end = text_.find_first_of("\r\n", cursor_);
    if (end == std::string::npos) end = text_.size();
    std::string_view line(text_.data() + cursor_, end - cursor_);
    line_number_ = next_line_number_++;
    // "\r\n" is one line end.
    cursor_ =
        end + ((end + 1 < text_.size() && text_[end] == '\r' && text_[end + 1] == '\n') ? 2 : 1);
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    tokens_.clear();
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      const std::size_t start = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
      if (i > start) tokens_.emplace_back(line.substr(start, i - start));
    }
    if (!tokens_.empty()) return true;
  }
  tokens_.clear();
  return false;
}

const std::string& TextLineReader::token(std::size_t i) const {
  if (i >= tokens_.size())
    fail("expected at least " + std::to_string(i + 1) + " fields, found " +
         std::to_string(tokens_.size()));
  return tokens_[i];
}

void TextLineReader::fail(const std::string& problem) const {
  throw TextFileError(file_, line_number_, problem);
}

void TextLineReader::expect_fields(std::size_t count, const char* what) const {
  if (tokens_.size() != count) {
    fail(std::string(what) + " needs " + std::to_string(count) + " fields, found " +
         std::to_string(tokens_.size()));
  }
}

void TextLineReader::expect_keyword(std::size_t i, const char* keyword) const {
  if (token(i) != keyword)
    fail("expected '" + std::string(keyword) + "', found '" + token(i) + "'");
}

double TextLineReader::number(std::size_t i, const char* what) const {
  const std::string& text = token(i);
  double value = 0.0;
  const char* first = text.data() + (text.size() > 1 && text[0] == '+' ? 1 : 0);
  const auto [end, error] = std::from_chars(first, text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    fail(std::string(what) + ": '" + text + "' is not a finite number");
  }
  return value;
}

long TextLineReader::integer(std::size_t i, const char* what) const {
  const std::string& text = token(i);
  long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    fail(std::string(what) + ": '" + text + "' is not a whole number");
  }
  return value;
}

void TextLineReader::next_record(const char* keyword) {
  if (!next())
    throw TextFileError(file_, line_number_,
                        std::string("file ends where '") + keyword + "' was expected");
  expect_keyword(0, keyword);
}

long TextLineReader::next_count(const char* keyword, const char* what) {
  next_record(keyword);
  std::string record = "'";
  record.append(keyword).append("'");
  expect_fields(2, record.c_str());
  return integer(1, what);
}

void TextLineReader::next_row(const char* keyword, std::size_t fields, const char* what,
                              long index) {
  next_record(keyword);
  expect_fields(fields, what);
  std::string index_name = keyword;
  index_name.append(" index");
  if (integer(1, index_name.c_str()) != index) {
    std::string problem = keyword;
    problem.append(" ").append(token(1)).append(" is out of order (expected ");
    problem.append(std::to_string(index)).append(")");
    fail(problem);
  }
}

void TextLineReader::expect_end() {
  next_record("end");
  expect_fields(1, "'end'");
  if (next()) fail("unexpected content after 'end'");
}

namespace {
template <class T>
void append_with_to_chars(std::string& out, T value) {
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), result.ptr);
}
}  // namespace

void append_number(std::string& out, double value) {
  append_with_to_chars(out, value);
}
void append_number(std::string& out, float value) {
  append_with_to_chars(out, value);
}
void append_number(std::string& out, long value) {
  append_with_to_chars(out, value);
}

}  // namespace a3d
