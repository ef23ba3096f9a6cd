#include "engine/mesh_io.h"

#include "engine/file_io.h"
#include "engine/lowercase.h"
#include "engine/mesh_side_files.h"
#include "engine/scene_import.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <unordered_map>
#include <utility>

namespace a3d {

namespace {

// The file being read, for messages.
class Context {
 public:
  Context(const std::filesystem::path& file, MeshWarnings& warnings)
      : file_(file), warnings_(warnings) {}
  [[noreturn]] void fail(int line, const std::string& problem) const {
    throw MeshReadError(file_, line, problem);
  }
  void warn(int line, const std::string& message) const {
    warnings_.push_back(located_message(file_, line, message));
  }
  const std::filesystem::path& file() const { return file_; }
  MeshWarnings& warnings() const { return warnings_; }

 private:
  const std::filesystem::path& file_;
  MeshWarnings& warnings_;
};

// Counts one kind of dropped or ignored thing, so a file with thousands of them yields one
// warning that points at the first.
struct Tally {
  int count = 0;
  int first_line = 0;
  void add(int line) {
    if (count++ == 0) first_line = line;
  }
};

// ---------------------------------------------------------------------------------------
// Text: encodings, lines, tokens, numbers

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f';
}

bool is_blank_text(std::string_view text) {
  return std::all_of(text.begin(), text.end(),
                     [](char c) { return is_blank(c) || c == '\n' || c == '\r'; });
}

// Mesh files are ASCII; a UTF-16 file (some Windows exporters write one) is narrowed to it,
// anything outside ASCII (it can only sit in comments and names) becoming '?'. A UTF-8
// byte-order mark is skipped.
std::string_view decode_text(std::string_view text, std::string& storage) {
  if (text.starts_with("\xEF\xBB\xBF")) return text.substr(3);
  const bool big_endian = text.starts_with("\xFE\xFF");
  const bool little_endian = text.starts_with("\xFF\xFE");
  if (!big_endian && !little_endian) return text;
  storage.clear();
  storage.reserve(text.size() / 2);
  // A dangling odd byte (a truncated file) cannot form a character and is dropped.
  for (std::size_t i = 2; i + 1 < text.size(); i += 2) {
    const auto high = static_cast<unsigned char>(text[big_endian ? i : i + 1]);
    const auto low = static_cast<unsigned char>(text[big_endian ? i + 1 : i]);
    const unsigned unit = (high << 8) | low;
    storage.push_back(unit < 0x80 ? static_cast<char>(unit) : '?');
  }
  return storage;
}

// What both readers start from: the file's text decoded as above, refused when it holds
// nothing but blanks.
std::string_view decode_mesh_text(std::string_view text, std::string& storage, const Context& ctx) {
  text = decode_text(text, storage);
  if (is_blank_text(text)) ctx.fail(0, "the file is empty");
  return text;
}

// Physical lines. "\n", "\r\n" and a lone "\r" (classic Mac OS) all end a line, so line
// numbers in messages match what an editor shows. '#' starts a comment in both formats.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  bool next(std::string_view& line, int& number) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = pos_;
    while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
    line = text_.substr(pos_, end - pos_);
    number = ++line_;
    pos_ = end;
    if (pos_ < text_.size()) {
      const bool crlf = text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n';
      pos_ += crlf ? 2 : 1;
    }
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    return true;
  }

  // The next line that holds more than blanks and comments.
  bool next_content(std::string_view& line, int& number) {
    while (next(line, number)) {
      if (!std::all_of(line.begin(), line.end(), is_blank)) return true;
    }
    return false;
  }

  // The last line read; at the end of the file, the file's last line.
  int last_line() const { return line_; }

  // For a caller that parses the next line in place: where it starts, where the text ends,
  // and finish_line with the line's end (its '\n' or '\r', or the text's end), which counts
  // the line and steps over its terminator as next does.
  const char* line_start() const { return text_.data() + pos_; }
  const char* text_end() const { return text_.data() + text_.size(); }
  int finish_line(const char* end) {
    pos_ = static_cast<std::size_t>(end - text_.data());
    if (pos_ < text_.size()) {
      const bool crlf = text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n';
      pos_ += crlf ? 2 : 1;
    }
    return ++line_;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

class Tokens {
 public:
  explicit Tokens(std::string_view line) : rest_(line) {}

  bool next(std::string_view& token) {
    std::size_t begin = 0;
    while (begin < rest_.size() && is_blank(rest_[begin])) ++begin;
    if (begin == rest_.size()) {
      rest_ = {};
      return false;
    }
    std::size_t end = begin;
    while (end < rest_.size() && !is_blank(rest_[end])) ++end;
    token = rest_.substr(begin, end - begin);
    rest_.remove_prefix(end);
    return true;
  }

 private:
  std::string_view rest_;
};

// A token as messages show it: bounded, with control and non-ASCII bytes as '?'.
std::string shown(std::string_view token) {
  constexpr std::size_t kShown = 32;
  std::string text = "'";
  for (std::size_t i = 0; i < token.size() && i < kShown; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    text += (c >= 0x20 && c < 0x7F) ? static_cast<char>(c) : '?';
  }
  if (token.size() > kShown) text += "...";
  return text + "'";
}

// from_chars takes no leading '+', which files do write ("+1.5"); a sign after it ("+-1")
// stays an error.
std::string_view without_plus(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') {
    return token.substr(1);
  }
  return token;
}

// For a well-formed number that from_chars found out of float's range: whether it is too
// small rather than too large. from_chars leaves the value unset either way, so the text
// decides: a negative exponent, or without one a mantissa below 1 ("0.000...1").
bool is_underflow(std::string_view number) {
  const std::size_t exponent = number.find_first_of("eE");
  if (exponent != std::string_view::npos) {
    return exponent + 1 < number.size() && number[exponent + 1] == '-';
  }
  if (number.starts_with('-')) number.remove_prefix(1);
  return number.starts_with("0.") || number.starts_with('.');
}

float parse_coordinate(std::string_view token, int line, const Context& ctx) {
  const std::string_view digits = without_plus(token);
  const char* last = digits.data() + digits.size();
  float value = 0.0f;
  const auto [ptr, error] = std::from_chars(digits.data(), last, value);
  if (error == std::errc::invalid_argument || ptr != last) {
    ctx.fail(line, shown(token) + " is not a number");
  }
  if (error == std::errc::result_out_of_range) {
    // Below float's range a value is as good as zero; above it, it is no coordinate.
    if (is_underflow(digits)) return digits.starts_with('-') ? -0.0f : 0.0f;
    ctx.fail(line, shown(token) + " is too large for a coordinate");
  }
  // from_chars reads "nan" and "inf"; no mesh position can be either.
  if (!std::isfinite(value)) ctx.fail(line, shown(token) + " is not a finite number");
  return value;
}

// parse_coordinate for the looks (vt, vn, .mtl), out of line: its few call sites in the
// vertex and face loops stay inlined as they were before OBJ kept looks.
[[gnu::noinline]] float parse_look_coordinate(std::string_view token, int line,
                                              const Context& ctx) {
  return parse_coordinate(token, line, ctx);
}

bool parse_integer(std::string_view token, long long& value) {
  const std::string_view digits = without_plus(token);
  const char* last = digits.data() + digits.size();
  const auto [ptr, error] = std::from_chars(digits.data(), last, value);
  return error == std::errc() && ptr == last;
}

// parse_integer for vt and vn indices, out of line like parse_look_coordinate.
[[gnu::noinline]] bool parse_look_integer(std::string_view token, long long& value) {
  return parse_integer(token, value);
}

// "1 vertex", "3 vertices", "2 faces".
std::string plural(long long count, const std::string& noun) {
  if (count == 1) return "1 " + noun;
  return std::to_string(count) + " " + (noun == "vertex" ? std::string("vertices") : noun + "s");
}

// ---------------------------------------------------------------------------------------
// Polygons

// Faces as read, before splitting: corner indices (0-based, maybe not yet checked against
// the vertex count) and the line each face came from.
struct FaceList {
  std::vector<int> corners;
  std::vector<std::uint32_t> starts{0};
  std::vector<int> lines;

  std::size_t size() const { return lines.size(); }
  std::span<const int> face(std::size_t f) const {
    return {corners.data() + starts[f], starts[f + 1] - starts[f]};
  }
  void end_face(int line) {
    starts.push_back(static_cast<std::uint32_t>(corners.size()));
    lines.push_back(line);
  }
};

double cross_2d(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x * b.y - a.y * b.x;
}
double orientation(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return cross_2d(b - a, c - a);
}

// Splits polygons into triangles by ear clipping in the polygon's best-fit plane, keeping
// its scratch buffers from one polygon to the next.
class PolygonSplitter {
 public:
  enum class Outcome { ear_clipped, fan_after_failed_clipping, fan_because_flat, fan_because_huge };

  // Ear clipping takes quadratic time; beyond this many corners (far more than any
  // modelled face has) a fan keeps a hostile file from stalling the reader.
  static constexpr std::size_t kMaxEarClippingCorners = 5000;

  Outcome split(std::span<const int> corners, const std::vector<glm::vec3>& positions,
                std::vector<std::array<int, 3>>& triangles) {
    const int n = static_cast<int>(corners.size());
    if (corners.size() > kMaxEarClippingCorners) {
      fan(corners, triangles);
      return Outcome::fan_because_huge;
    }
    if (!project_to_plane(corners, positions)) {
      fan(corners, triangles);
      return Outcome::fan_because_flat;
    }
    prev_.resize(n);
    next_.resize(n);
    for (int i = 0; i < n; ++i) {
      prev_[i] = (i + n - 1) % n;
      next_[i] = (i + 1) % n;
    }
    int remaining = n;
    int ear = 0;
    int tried = 0;
    while (remaining > 3) {
      if (is_ear(ear, remaining)) {
        triangles.push_back({corners[prev_[ear]], corners[ear], corners[next_[ear]]});
        next_[prev_[ear]] = next_[ear];
        prev_[next_[ear]] = prev_[ear];
        ear = next_[ear];
        --remaining;
        tried = 0;
      } else if (++tried > remaining) {
        // No ear left: the outline crosses itself. What remains still needs covering.
        fan_remaining(corners, ear, remaining, triangles);
        return Outcome::fan_after_failed_clipping;
      } else {
        ear = next_[ear];
      }
    }
    triangles.push_back({corners[prev_[ear]], corners[ear], corners[next_[ear]]});
    return Outcome::ear_clipped;
  }

 private:
  static void fan(std::span<const int> corners, std::vector<std::array<int, 3>>& triangles) {
    for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
      triangles.push_back({corners[0], corners[i], corners[i + 1]});
    }
  }

  // Projects the corners onto the plane of the polygon's Newell normal, oriented so that
  // the polygon winds counter-clockwise. False when the polygon has no area to orient by.
  bool project_to_plane(std::span<const int> corners, const std::vector<glm::vec3>& positions) {
    const glm::dvec3 origin(positions[corners[0]]);
    glm::dvec3 normal(0.0);
    double extent = 0.0;
    const std::size_t n = corners.size();
    for (std::size_t i = 0; i < n; ++i) {
      const glm::dvec3 p = glm::dvec3(positions[corners[i]]) - origin;
      const glm::dvec3 q = glm::dvec3(positions[corners[(i + 1) % n]]) - origin;
      normal += glm::dvec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x),
                           (p.x - q.x) * (p.y + q.y));
      extent = std::max(extent, glm::dot(p, p));
    }
    const double length = glm::length(normal);  // twice the projected area
    if (!(length > 1e-12 * extent)) return false;
    normal /= length;
    // Any direction in the plane will do for u; crossing with the axis least parallel to the
    // normal keeps it well conditioned.
    const glm::dvec3 a =
        std::abs(normal.x) <= std::abs(normal.y) && std::abs(normal.x) <= std::abs(normal.z)
            ? glm::dvec3(1, 0, 0)
            : (std::abs(normal.y) <= std::abs(normal.z) ? glm::dvec3(0, 1, 0)
                                                        : glm::dvec3(0, 0, 1));
    const glm::dvec3 u = glm::normalize(glm::cross(normal, a));
    const glm::dvec3 v = glm::cross(normal, u);
    points_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const glm::dvec3 p = glm::dvec3(positions[corners[i]]) - origin;
      points_[i] = glm::dvec2(glm::dot(p, u), glm::dot(p, v));
    }
    return true;
  }

  // An ear: a convex corner whose triangle holds no other corner of what remains. Corners
  // at the same place as one of the triangle's (a polygon whose outline touches itself,
  // like a ring cut open along a bridge) do not block it.
  bool is_ear(int b, int remaining) const {
    const int a = prev_[b];
    const int c = next_[b];
    const glm::dvec2& pa = points_[a];
    const glm::dvec2& pb = points_[b];
    const glm::dvec2& pc = points_[c];
    if (!(orientation(pa, pb, pc) > 0.0)) return false;
    int p = next_[c];
    for (int k = 0; k < remaining - 3; ++k, p = next_[p]) {
      const glm::dvec2& pp = points_[p];
      if (pp == pa || pp == pb || pp == pc) continue;
      if (orientation(pa, pb, pp) >= 0.0 && orientation(pb, pc, pp) >= 0.0 &&
          orientation(pc, pa, pp) >= 0.0) {
        return false;
      }
    }
    return true;
  }

  void fan_remaining(std::span<const int> corners, int first, int remaining,
                     std::vector<std::array<int, 3>>& triangles) const {
    int b = next_[first];
    for (int k = 0; k < remaining - 2; ++k, b = next_[b]) {
      triangles.push_back({corners[first], corners[b], corners[next_[b]]});
    }
  }

  std::vector<glm::dvec2> points_;
  std::vector<int> prev_;
  std::vector<int> next_;
};

// A corner repeated right after itself adds nothing to the outline.
void remove_repeated_neighbours(std::span<const int> face, std::vector<int>& corners) {
  corners.clear();
  for (int index : face) {
    if (corners.empty() || corners.back() != index) corners.push_back(index);
  }
  while (corners.size() > 1 && corners.back() == corners.front()) corners.pop_back();
}

// Turns every face into triangles. Triangles stay as written, even with a repeated corner,
// so that the mesh report can count them; larger polygons are cleaned and split.
// `triangles_after_face`, when given, gets the triangle count after each face, so that a
// caller can tell which triangles a run of faces became.
void split_faces(const FaceList& faces, const std::vector<glm::vec3>& positions, const Context& ctx,
                 std::vector<std::array<int, 3>>& triangles,
                 std::vector<std::size_t>* triangles_after_face = nullptr) {
  triangles.reserve(triangles.size() + faces.corners.size() - 2 * faces.size());
  PolygonSplitter splitter;
  std::vector<int> corners;
  Tally flat;
  Tally crossing;
  Tally collapsed;
  Tally huge;
  if (triangles_after_face) triangles_after_face->reserve(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::span<const int> face = faces.face(f);
    if (face.size() == 3) {
      triangles.push_back({face[0], face[1], face[2]});
    } else {
      remove_repeated_neighbours(face, corners);
      if (corners.size() < 3) {
        collapsed.add(faces.lines[f]);
      } else if (corners.size() == 3) {
        triangles.push_back({corners[0], corners[1], corners[2]});
      } else {
        switch (splitter.split(corners, positions, triangles)) {
          case PolygonSplitter::Outcome::ear_clipped:
            break;
          case PolygonSplitter::Outcome::fan_after_failed_clipping:
            crossing.add(faces.lines[f]);
            break;
          case PolygonSplitter::Outcome::fan_because_flat:
            flat.add(faces.lines[f]);
            break;
          case PolygonSplitter::Outcome::fan_because_huge:
            huge.add(faces.lines[f]);
            break;
        }
      }
    }
    if (triangles_after_face) triangles_after_face->push_back(triangles.size());
  }
  if (collapsed.count > 0) {
    ctx.warn(collapsed.first_line,
             plural(collapsed.count, "polygon") +
                 " with fewer than 3 distinct corners dropped (the first here)");
  }
  if (crossing.count > 0) {
    ctx.warn(crossing.first_line,
             plural(crossing.count, "polygon") +
                 " with a self-crossing outline (the first here): ear clipping failed, split "
                 "as fans that may overlap");
  }
  if (huge.count > 0) {
    ctx.warn(huge.first_line, plural(huge.count, "polygon") + " with more than " +
                                  std::to_string(PolygonSplitter::kMaxEarClippingCorners) +
                                  " corners (the first here) split as fans, which may overlap");
  }
  if (flat.count > 0) {
    ctx.warn(flat.first_line,
             plural(flat.count, "polygon") + " without area (the first here) split as fans");
  }
}

// Colours come as 0-1 floats or 0-255 integers and files do not say which. A component
// above 1 anywhere (alpha included: "0 0 0 255" is black) means the file uses 0-255.
void normalise_colours(std::vector<glm::vec3>& colors, float largest_component) {
  const float scale = largest_component > 1.0f ? 1.0f / 255.0f : 1.0f;
  for (glm::vec3& c : colors) c = glm::clamp(c * scale, glm::vec3(0.0f), glm::vec3(1.0f));
}

std::string no_faces_problem(std::size_t vertices, int points, int lines) {
  std::string only;
  if (lines > 0) only = plural(lines, "line");
  // A file of bare vertices is a point cloud.
  const long long shown_points =
      points > 0 ? points : (lines == 0 ? static_cast<long long>(vertices) : 0);
  if (shown_points > 0) only = (only.empty() ? "" : only + " and ") + plural(shown_points, "point");
  if (only.empty()) return "no faces and no vertices; Animate3D needs a surface";
  return "no faces: " + only + " only; Animate3D needs a surface";
}

// ---------------------------------------------------------------------------------------
// OFF

struct OffHeader {
  bool texture_coords = false;  // ST
  bool colors = false;          // C
  bool normals = false;         // N
  long long vertices = 0;
  long long faces = 0;
};

// The keyword is [ST][C][N][4][n]OFF (Geomview's spelling order).
OffHeader parse_off_keyword(std::string_view keyword, int line, const Context& ctx) {
  OffHeader header;
  if (!keyword.ends_with("OFF")) {
    ctx.fail(line, "not an OFF file: it starts with " + shown(keyword) + " instead of 'OFF'");
  }
  std::string_view prefix = keyword.substr(0, keyword.size() - 3);
  auto take = [&](std::string_view flag) {
    if (!prefix.starts_with(flag)) return false;
    prefix.remove_prefix(flag.size());
    return true;
  };
  header.texture_coords = take("ST");
  header.colors = take("C");
  header.normals = take("N");
  if (take("4")) {
    ctx.fail(line, "4-dimensional OFF (" + std::string(keyword) +
                       ") is not supported; Animate3D reads 3D meshes");
  }
  if (take("n")) {
    ctx.fail(line, "n-dimensional OFF (" + std::string(keyword) +
                       ") is not supported; Animate3D reads 3D meshes");
  }
  if (!prefix.empty()) ctx.fail(line, "unknown OFF variant " + shown(keyword));
  return header;
}

long long parse_count(std::string_view token, const std::string& what, int line,
                      const Context& ctx) {
  long long value = 0;
  if (!parse_integer(token, value) || value < 0 || value > std::numeric_limits<int>::max()) {
    ctx.fail(line, "the " + what + " count " + shown(token) + " is not a whole number from 0 to " +
                       std::to_string(std::numeric_limits<int>::max()));
  }
  return value;
}

// Reads the keyword and the vertex and face counts, which may follow it on the same line
// or come on the next (the edge count after them is never used and not checked).
OffHeader read_off_header(LineReader& lines, const Context& ctx) {
  std::string_view line;
  int number = 0;
  if (!lines.next_content(line, number)) ctx.fail(0, "no OFF header: the file holds only comments");
  Tokens tokens(line);
  std::string_view keyword;
  tokens.next(keyword);
  OffHeader header = parse_off_keyword(keyword, number, ctx);

  std::array<std::string_view, 2> counts;
  std::size_t found = 0;
  std::string_view token;
  if (tokens.next(token)) {
    if (token == "BINARY") {
      ctx.fail(number, "binary OFF is not supported; save the mesh as text OFF or as OBJ");
    }
    counts[found++] = token;
  }
  while (found < counts.size()) {
    if (!tokens.next(token)) {
      if (!lines.next_content(line, number)) {
        ctx.fail(lines.last_line(), "file ends before the vertex and face counts");
      }
      tokens = Tokens(line);
      continue;
    }
    counts[found++] = token;
  }
  header.vertices = parse_count(counts[0], "vertex", number, ctx);
  header.faces = parse_count(counts[1], "face", number, ctx);
  return header;
}

// A vertex line: x y z, then normals, colours and texture coordinates as the header says.
void read_off_vertex(std::string_view line, int number, const OffHeader& header, RawMesh& raw,
                     float& largest_color, const Context& ctx) {
  Tokens tokens(line);
  std::array<std::string_view, 3> xyz;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!tokens.next(xyz[i])) {
      ctx.fail(number, "vertex " + std::to_string(raw.positions.size()) + " has " +
                           std::to_string(i) + " of 3 coordinates");
    }
  }
  raw.positions.emplace_back(parse_coordinate(xyz[0], number, ctx),
                             parse_coordinate(xyz[1], number, ctx),
                             parse_coordinate(xyz[2], number, ctx));
  if (header.normals) {
    for (int i = 0; i < 3; ++i) {
      std::string_view ignored;
      tokens.next(ignored);
    }
  }
  if (!header.colors) return;
  std::array<float, 4> rgba{0.0f, 0.0f, 0.0f, 0.0f};
  std::size_t channels = 0;
  for (std::string_view token; channels < 4 && tokens.next(token); ++channels) {
    rgba[channels] = parse_coordinate(token, number, ctx);
  }
  if (channels < 3) {
    ctx.fail(number, "vertex " + std::to_string(raw.positions.size() - 1) +
                         " has no RGB colour, which the COFF header promises");
  }
  largest_color = std::max({largest_color, rgba[0], rgba[1], rgba[2], rgba[3]});
  raw.colors.emplace_back(rgba[0], rgba[1], rgba[2]);
}

// In-place parsing of the lines nearly every OFF file is made of, one pass over their bytes
// with no line or token views: large meshes are read at the speed of the number parsing. A
// line these do not take whole (a comment, a '+' sign, a number out of range, a bad index,
// colours) is left unread for the general path, which reads it the same way or refuses it
// with its message.
bool ends_token(const char* p, const char* end) {
  return p == end || is_blank(*p) || *p == '\n' || *p == '\r';
}
const char* skip_blanks(const char* p, const char* end) {
  while (p < end && is_blank(*p)) ++p;
  return p;
}
const char* line_end(const char* p, const char* end) {
  while (p < end && *p != '\n' && *p != '\r') ++p;
  return p;
}

// "x y z", then anything the general path ignores too (normals, texture coordinates).
bool read_plain_off_vertex(LineReader& lines, RawMesh& raw) {
  const char* end = lines.text_end();
  const char* p = skip_blanks(lines.line_start(), end);
  glm::vec3 position;
  for (int i = 0; i < 3; ++i) {
    const auto [next, error] = std::from_chars(p, end, position[i]);
    if (error != std::errc() || !ends_token(next, end) || !std::isfinite(position[i])) return false;
    p = skip_blanks(next, end);
  }
  raw.positions.push_back(position);
  lines.finish_line(line_end(p, end));
  return true;
}

// "n i1 ... in" with every index in range, then colour values, which are ignored.
bool read_plain_off_face(LineReader& lines, long long vertices, FaceList& faces) {
  const char* end = lines.text_end();
  const char* p = skip_blanks(lines.line_start(), end);
  int corners = 0;
  {
    const auto [next, error] = std::from_chars(p, end, corners);
    if (error != std::errc() || !ends_token(next, end) || corners < 3) return false;
    p = skip_blanks(next, end);
  }
  const std::size_t before = faces.corners.size();
  for (int i = 0; i < corners; ++i) {
    int index = 0;
    const auto [next, error] = std::from_chars(p, end, index);
    if (error != std::errc() || !ends_token(next, end) || index < 0 || index >= vertices) {
      faces.corners.resize(before);
      return false;
    }
    faces.corners.push_back(index);
    p = skip_blanks(next, end);
  }
  faces.end_face(lines.finish_line(line_end(p, end)));
  return true;
}

// "3 a b c" in range, then colour values: the face every triangle mesh is made of, straight
// into the triangles (split_faces keeps a triangle as written, so this is what it would give).
bool read_plain_off_triangle(LineReader& lines, long long vertices,
                             std::vector<std::array<int, 3>>& triangles) {
  const char* end = lines.text_end();
  const char* p = skip_blanks(lines.line_start(), end);
  if (end - p < 2 || p[0] != '3' || !is_blank(p[1])) return false;
  p = skip_blanks(p + 1, end);
  std::array<int, 3> corner;
  for (int i = 0; i < 3; ++i) {
    const auto [next, error] = std::from_chars(p, end, corner[std::size_t(i)]);
    if (error != std::errc() || !ends_token(next, end) || corner[std::size_t(i)] < 0 ||
        corner[std::size_t(i)] >= vertices)
      return false;
    p = skip_blanks(next, end);
  }
  triangles.push_back(corner);
  lines.finish_line(line_end(p, end));
  return true;
}

std::string off_index_range(long long vertices) {
  if (vertices == 0) return "the file has no vertices";
  return "the file has " + plural(vertices, "vertex") + ": 0.." + std::to_string(vertices - 1);
}

// A face line: the corner count, the corner indices, then colour values that are ignored.
void read_off_face(std::string_view line, int number, long long vertices, FaceList& faces,
                   const Context& ctx) {
  Tokens tokens(line);
  std::string_view token;
  tokens.next(token);
  long long corners = 0;
  if (!parse_integer(token, corners)) {
    // Most often the header undercounts the vertices and this line is one more of them.
    ctx.fail(number, "expected a face (a corner count) after the " + plural(vertices, "vertex") +
                         " the header announces, found " + shown(token));
  }
  if (corners < 3) {
    ctx.fail(number, "a face needs at least 3 corners, this one has " + std::to_string(corners));
  }
  for (long long i = 0; i < corners; ++i) {
    if (!tokens.next(token)) {
      ctx.fail(number, "the face lists " + std::to_string(i) + " of its " +
                           std::to_string(corners) + " corner indices");
    }
    long long index = 0;
    if (!parse_integer(token, index)) ctx.fail(number, shown(token) + " is not a vertex index");
    if (index < 0 || index >= vertices) {
      ctx.fail(number, "vertex index " + std::to_string(index) + " is out of range (" +
                           off_index_range(vertices) + ")");
    }
    faces.corners.push_back(static_cast<int>(index));
  }
  faces.end_face(number);
}

// ---------------------------------------------------------------------------------------
// OBJ

// ---------------------------------------------------------------------------------------
// OBJ looks: corner combinations, side files, .mtl maps

// One face corner's position, vt and vn (-1: none).
struct CornerKey {
  int position, uv, normal;
  bool operator==(const CornerKey&) const = default;
};
struct CornerKeyHash {
  std::size_t operator()(const CornerKey& k) const {
    std::uint64_t h = std::uint32_t(k.position);
    h = h * 0x9E3779B97F4A7C15ull ^ std::uint32_t(k.uv);
    h = h * 0x9E3779B97F4A7C15ull ^ std::uint32_t(k.normal);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

// "image/png" or "image/jpeg" by the bytes' signature; "" for anything else.
std::string image_mime_type(std::string_view bytes) {
  if (bytes.starts_with("\x89PNG\r\n\x1a\n")) return "image/png";
  if (bytes.starts_with("\xFF\xD8\xFF")) return "image/jpeg";
  return "";
}

// A name a file gives for another, as a path relative to the first file's folder: Windows
// exporters write '\'.
std::string side_file_name(std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  return std::filesystem::path(name).lexically_normal().generic_string();
}

bool ends_with_backslash(std::string_view line) {
  while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
  return line.ends_with('\\');
}

std::string_view before_backslash(std::string_view line) {
  while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
  line.remove_suffix(1);
  return line;
}

class ObjParser {
 public:
  // `look`: where the file's texture coordinates, normals and materials go; nullptr reads the
  // surface alone, vertices in the file's order. `side_files` reads the .mtl files and their
  // images; nullptr: the OBJ came without the files beside it.
  ObjParser(const Context& ctx, MeshLook* look, const SideFileReader* side_files)
      : ctx_(ctx), look_(look), side_files_(side_files) {}

  RawMesh parse(std::string_view text) {
    LineReader lines(text);
    std::string_view line;
    int number = 0;
    while (next_statement(lines, line, number)) {
      Tokens tokens(line);
      std::string_view keyword;
      if (!tokens.next(keyword)) continue;
      read_statement(keyword, tokens, number);
    }
    return finish();
  }

 private:
  // A statement: one line, or several joined by a '\' at the end of each but the last.
  // It is numbered by its first line.
  bool next_statement(LineReader& lines, std::string_view& statement, int& number) {
    if (!lines.next(statement, number)) return false;
    if (!ends_with_backslash(statement)) return true;
    joined_.assign(before_backslash(statement));
    std::string_view more;
    int ignored = 0;
    while (lines.next(more, ignored)) {
      const bool continues = ends_with_backslash(more);
      joined_ += ' ';
      joined_ += continues ? before_backslash(more) : more;
      if (!continues) break;
    }
    statement = joined_;
    return true;
  }

  void read_statement(std::string_view keyword, Tokens& tokens, int number) {
    if (keyword == "v") {
      read_vertex(tokens, number);
    } else if (keyword == "f" || keyword == "fo") {
      read_face(tokens, number);
    } else if (look_ && read_look_statement(keyword, tokens, number)) {
      // kept for the look
    } else if (keyword == "vt" || keyword == "vn" || keyword == "g" || keyword == "o" ||
               keyword == "s") {
      // Texture coordinates and normals are recomputed or unused; groups and smoothing
      // groups do not change the surface.
    } else if (keyword == "l") {
      lines_.add(number);
    } else if (keyword == "p") {
      points_.add(number);
    } else if (keyword == "mtllib" || keyword == "usemtl") {
      materials_.add(number);
    } else {
      if (unsupported_.count == 0) first_unsupported_ = std::string(keyword);
      unsupported_.add(number);
    }
  }

  // v x y z [w] or v x y z r g b: the colour form is a widespread extension.
  void read_vertex(Tokens& tokens, int number) {
    std::array<std::string_view, 6> values;
    std::size_t count = 0;
    while (count < values.size() && tokens.next(values[count])) ++count;
    if (count < 3) {
      ctx_.fail(number, "vertex " + std::to_string(raw_.positions.size() + 1) + " has " +
                            std::to_string(count) + " of 3 coordinates");
    }
    raw_.positions.emplace_back(parse_coordinate(values[0], number, ctx_),
                                parse_coordinate(values[1], number, ctx_),
                                parse_coordinate(values[2], number, ctx_));
    if (count == 6) {
      const glm::vec3 rgb(parse_coordinate(values[3], number, ctx_),
                          parse_coordinate(values[4], number, ctx_),
                          parse_coordinate(values[5], number, ctx_));
      largest_color_ = std::max({largest_color_, rgb.r, rgb.g, rgb.b});
      colors_.push_back(rgb);
      ++colored_vertices_;
    } else {
      colors_.emplace_back(1.0f);
    }
  }

  // Corners are v, v/t, v//n or v/t/n. Only v is used, but t and n must still be indices.
  int read_corner(std::string_view token, int number) {
    const std::size_t slash = token.find('/');
    const std::string_view vertex = token.substr(0, slash);
    long long index = 0;
    if (!parse_integer(vertex, index)) {
      ctx_.fail(number, shown(token) + " is not a face corner (v, v/t, v//n or v/t/n)");
    }
    if (slash != std::string_view::npos) {
      if (look_) {
        read_corner_attributes(token, token.substr(slash + 1), number);
      } else {
        check_corner_attributes(token, token.substr(slash + 1), number);
      }
    } else if (!corner_uv_.empty()) {
      corner_uv_.push_back(-1);
      corner_normal_.push_back(-1);
    }
    if (index == 0) ctx_.fail(number, "vertex index 0 is invalid: OBJ counts vertices from 1");
    const auto defined = static_cast<long long>(raw_.positions.size());
    if (index < 0) {
      // Relative: -1 is the latest vertex defined before this line.
      if (-index > defined) {
        ctx_.fail(number, "vertex index " + std::to_string(index) + " is out of range (" +
                              plural(defined, "vertex") + " defined before this line)");
      }
      return static_cast<int>(defined + index);
    }
    // Absolute indices may point at vertices defined further down; they are checked once
    // the whole file is read.
    if (index > std::numeric_limits<int>::max()) {
      ctx_.fail(number, "vertex index " + std::to_string(index) + " is out of range");
    }
    if (index > largest_index_) {
      largest_index_ = index;
      largest_index_line_ = number;
    }
    return static_cast<int>(index - 1);
  }

  void check_corner_attributes(std::string_view token, std::string_view attributes, int number) {
    const std::size_t slash = attributes.find('/');
    const std::string_view texture = attributes.substr(0, slash);
    const std::string_view normal =
        slash == std::string_view::npos ? std::string_view() : attributes.substr(slash + 1);
    long long ignored = 0;
    const bool texture_ok =
        texture.empty() ? slash != std::string_view::npos : parse_integer(texture, ignored);
    const bool normal_ok =
        normal.empty() ? slash == std::string_view::npos : parse_integer(normal, ignored);
    if (!texture_ok || !normal_ok) {
      ctx_.fail(number, shown(token) + " is not a face corner (v, v/t, v//n or v/t/n)");
    }
  }

  void read_face(Tokens& tokens, int number) {
    std::size_t corners = 0;
    for (std::string_view token; tokens.next(token); ++corners) {
      faces_.corners.push_back(read_corner(token, number));
    }
    if (corners < 3) {
      ctx_.fail(number, "a face needs at least 3 corners, this one has " + std::to_string(corners));
    }
    faces_.end_face(number);
    if (!face_key_.empty() || current_key_ != 0) {
      // The first face outside the file's first run: the faces before it were all in run 0.
      if (face_key_.empty()) face_key_.assign(faces_.size() - 1, 0);
      face_key_.push_back(current_key_);
    }
  }

  RawMesh finish() {
    if (look_ && (!corner_uv_.empty() || used_materials_)) return finish_look();
    if (largest_index_ > static_cast<long long>(raw_.positions.size()))
      fail_at_first_forward_index();
    if (faces_.size() == 0) {
      ctx_.fail(0, no_faces_problem(raw_.positions.size(), points_.count, lines_.count));
    }
    warn_about_ignored();
    finish_colours();
    split_faces(faces_, raw_.positions, ctx_, raw_.triangles);
    return std::move(raw_);
  }

  // The first face, in file order, whose absolute index points past the last vertex.
  [[noreturn]] void fail_at_first_forward_index() const {
    const auto vertices = static_cast<long long>(raw_.positions.size());
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      for (int index : faces_.face(f)) {
        if (index >= vertices) {
          const std::string range = vertices == 0 ? "the file has no vertices"
                                                  : "the file has " + plural(vertices, "vertex") +
                                                        ": 1.." + std::to_string(vertices);
          ctx_.fail(faces_.lines[f], "vertex index " + std::to_string(index + 1) +
                                         " is out of range (" + range + ")");
        }
      }
    }
    ctx_.fail(largest_index_line_,
              "vertex index " + std::to_string(largest_index_) + " is out of range");
  }

  void finish_colours() {
    if (colored_vertices_ == raw_.positions.size()) {
      raw_.colors = std::move(colors_);
      normalise_colours(raw_.colors, largest_color_);
    } else if (colored_vertices_ > 0) {
      ctx_.warn(0, std::to_string(colored_vertices_) + " of " +
                       plural(static_cast<long long>(raw_.positions.size()), "vertex") +
                       " have a colour; colours ignored");
    }
  }

  void warn_about_ignored() {
    if (points_.count > 0) {
      ctx_.warn(points_.first_line,
                plural(points_.count, "point element") + " (p) ignored (the first here)");
    }
    if (lines_.count > 0) {
      ctx_.warn(lines_.first_line,
                plural(lines_.count, "line element") + " (l) ignored (the first here)");
    }
    if (materials_.count > 0 && !look_) {
      ctx_.warn(materials_.first_line, "materials (mtllib, usemtl) are ignored");
    }
    if (unsupported_.count > 0) {
      ctx_.warn(unsupported_.first_line, plural(unsupported_.count, "unsupported statement") +
                                             " ignored (the first, " + shown(first_unsupported_) +
                                             ", here)");
    }
  }

  // vt, vn, o, g, usemtl and mtllib when the look is read; false for anything else.
  [[gnu::noinline]] bool read_look_statement(std::string_view keyword, Tokens& tokens, int number) {
    if (keyword == "vt") {
      std::string_view u, v;
      if (!tokens.next(u)) ctx_.fail(number, "a texture coordinate (vt) needs at least u");
      const float fu = parse_look_coordinate(u, number, ctx_);
      const float fv = tokens.next(v) ? parse_look_coordinate(v, number, ctx_) : 0.0f;
      // As OBJ has it, v = 0 at the image's bottom (MeshLook's convention, mesh_look.h).
      file_uvs_.emplace_back(fu, fv);
    } else if (keyword == "vn") {
      std::array<std::string_view, 3> xyz;
      for (std::size_t i = 0; i < 3; ++i) {
        if (!tokens.next(xyz[i])) {
          ctx_.fail(number, "a normal (vn) has " + std::to_string(i) + " of 3 coordinates");
        }
      }
      file_normals_.emplace_back(parse_look_coordinate(xyz[0], number, ctx_),
                                 parse_look_coordinate(xyz[1], number, ctx_),
                                 parse_look_coordinate(xyz[2], number, ctx_));
    } else if (keyword == "o" || keyword == "g") {
      group_ = rest_of_statement(tokens);
      select_key();
    } else if (keyword == "usemtl") {
      material_ = rest_of_statement(tokens);
      used_materials_ = true;
      select_key();
    } else if (keyword == "mtllib") {
      for (std::string_view name; tokens.next(name);) libraries_.emplace_back(name, number);
    } else if (keyword != "s") {
      return false;
    }
    return true;
  }

  static std::string rest_of_statement(Tokens& tokens) {
    std::string text;
    for (std::string_view token; tokens.next(token);) {
      if (!text.empty()) text += ' ';
      text += token;
    }
    return text;
  }

  void select_key() {
    for (std::size_t k = 0; k < keys_.size(); ++k) {
      if (keys_[k].first == group_ && keys_[k].second == material_) {
        current_key_ = static_cast<int>(k);
        return;
      }
    }
    current_key_ = static_cast<int>(keys_.size());
    keys_.emplace_back(group_, material_);
  }

  // t and n of a v/t, v//n or v/t/n corner, resolved like vertex indices (negative ones
  // count back from the latest vt or vn); checked against the counts once the file is read.
  [[gnu::noinline]] void read_corner_attributes(std::string_view token, std::string_view attributes,
                                                int number) {
    const std::size_t slash = attributes.find('/');
    const std::string_view texture = attributes.substr(0, slash);
    const std::string_view normal =
        slash == std::string_view::npos ? std::string_view() : attributes.substr(slash + 1);
    long long t = 0, n = 0;
    const bool texture_ok =
        texture.empty() ? slash != std::string_view::npos : parse_look_integer(texture, t);
    const bool normal_ok =
        normal.empty() ? slash == std::string_view::npos : parse_look_integer(normal, n);
    if (!texture_ok || !normal_ok || (!texture.empty() && t == 0) || (!normal.empty() && n == 0)) {
      ctx_.fail(number, shown(token) + " is not a face corner (v, v/t, v//n or v/t/n)");
    }
    if (corner_uv_.empty()) {
      // The first corner with attributes: the corners before it had none.
      corner_uv_.assign(faces_.corners.size(), -1);
      corner_normal_.assign(faces_.corners.size(), -1);
    }
    corner_uv_.push_back(
        texture.empty() ? -1 : attribute_index(t, file_uvs_.size(), "texture coordinate", number));
    corner_normal_.push_back(
        normal.empty() ? -1 : attribute_index(n, file_normals_.size(), "normal", number));
  }

  int attribute_index(long long index, std::size_t defined, const char* what, int number) const {
    const auto count = static_cast<long long>(defined);
    if (index < 0) {
      if (-index > count) {
        ctx_.fail(number, std::string(what) + " index " + std::to_string(index) +
                              " is out of range (" + std::to_string(count) +
                              " defined before this line)");
      }
      return static_cast<int>(count + index);
    }
    if (index > std::numeric_limits<int>::max()) {
      ctx_.fail(number, std::string(what) + " index " + std::to_string(index) + " is out of range");
    }
    return static_cast<int>(index - 1);
  }

  // The face whose corner names a vt or vn past the last one in the file.
  void check_attribute_indices() const {
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      for (std::uint32_t c = faces_.starts[f]; c < faces_.starts[f + 1]; ++c) {
        if (corner_uv_[c] >= static_cast<long long>(file_uvs_.size())) {
          ctx_.fail(faces_.lines[f],
                    "texture coordinate index " + std::to_string(corner_uv_[c] + 1) +
                        " is out of range (the file has " + std::to_string(file_uvs_.size()) + ")");
        }
        if (corner_normal_[c] >= static_cast<long long>(file_normals_.size())) {
          ctx_.fail(faces_.lines[f], "normal index " + std::to_string(corner_normal_[c] + 1) +
                                         " is out of range (the file has " +
                                         std::to_string(file_normals_.size()) + ")");
        }
      }
    }
  }

  // The surface with its look. A vertex of the result is one (position, vt, vn) corner
  // combination of one source mesh, so a position on a UV seam, with a crease's normals or
  // shared by two materials becomes several vertices at the same place. Order: mesh by mesh
  // (in the order their first faces come); within a mesh, first each file position it owns
  // (first used by it; unused positions go with the position before them) in the file's
  // order, with the first combination it has there, then the other combinations as faces
  // first use them. A file that needs no copies and keeps each mesh's vertices together (what
  // exporters write) keeps its vertex order.
  [[gnu::noinline]] RawMesh finish_look() {
    if (largest_index_ > static_cast<long long>(raw_.positions.size()))
      fail_at_first_forward_index();
    if (faces_.size() == 0) {
      ctx_.fail(0, no_faces_problem(raw_.positions.size(), points_.count, lines_.count));
    }
    if (corner_uv_.empty()) {
      corner_uv_.assign(faces_.corners.size(), -1);
      corner_normal_.assign(faces_.corners.size(), -1);
    }
    if (face_key_.empty()) face_key_.assign(faces_.size(), 0);
    check_attribute_indices();
    warn_about_ignored();
    finish_colours();
    MeshLook& look = *look_;
    std::map<std::string, int> material_of = read_material_libraries(look);

    // Source meshes: the (group, material) runs that have faces, in the order they first come.
    std::vector<int> mesh_of_key(keys_.size(), -1);
    std::vector<int> key_of_mesh;
    for (int key : face_key_) {
      if (mesh_of_key[key] < 0) {
        mesh_of_key[key] = static_cast<int>(key_of_mesh.size());
        key_of_mesh.push_back(key);
      }
    }
    const int meshes = static_cast<int>(key_of_mesh.size());
    const auto positions = static_cast<int>(raw_.positions.size());
    std::vector<int> owner(positions, -1), first_uv(positions, -1), first_normal(positions, -1);
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const int mesh = mesh_of_key[face_key_[f]];
      for (std::uint32_t c = faces_.starts[f]; c < faces_.starts[f + 1]; ++c) {
        const int p = faces_.corners[c];
        if (owner[p] >= 0) continue;
        owner[p] = mesh;
        first_uv[p] = corner_uv_[c];
        first_normal[p] = corner_normal_[c];
      }
    }
    for (int p = 0; p < positions; ++p) {
      if (owner[p] < 0) owner[p] = p > 0 ? owner[p - 1] : 0;
    }
    std::vector<std::vector<int>> faces_of(meshes), owned(meshes);
    for (std::size_t f = 0; f < faces_.size(); ++f)
      faces_of[mesh_of_key[face_key_[f]]].push_back(static_cast<int>(f));
    for (int p = 0; p < positions; ++p) owned[owner[p]].push_back(p);

    RawMesh out;
    std::vector<int> uv_of, normal_of;  // per output vertex: the vt and vn it has
    const bool colored = !raw_.colors.empty();
    auto add_vertex = [&](int p, int uv, int normal) {
      out.positions.push_back(raw_.positions[p]);
      if (colored) out.colors.push_back(raw_.colors[p]);
      uv_of.push_back(uv);
      normal_of.push_back(normal);
      return static_cast<int>(out.positions.size()) - 1;
    };
    FaceList faces;
    faces.corners.reserve(faces_.corners.size());
    faces.lines.reserve(faces_.size());
    faces.starts.reserve(faces_.size() + 1);
    std::vector<int> primary(positions, -1);
    std::unordered_map<CornerKey, int, CornerKeyHash> copies;  // per mesh
    std::vector<std::size_t> faces_before(meshes + 1, 0);
    std::vector<int> vertices_before(meshes + 1, 0);
    for (int m = 0; m < meshes; ++m) {
      for (int p : owned[m]) primary[p] = add_vertex(p, first_uv[p], first_normal[p]);
      copies.clear();
      for (int f : faces_of[m]) {
        for (std::uint32_t c = faces_.starts[f]; c < faces_.starts[f + 1]; ++c) {
          const int p = faces_.corners[c];
          const int uv = corner_uv_[c], normal = corner_normal_[c];
          int vertex = primary[p];
          if (owner[p] != m || uv != first_uv[p] || normal != first_normal[p]) {
            auto [it, added] = copies.try_emplace(CornerKey{p, uv, normal}, -1);
            if (added) it->second = add_vertex(p, uv, normal);
            vertex = it->second;
          }
          faces.corners.push_back(vertex);
        }
        faces.end_face(faces_.lines[f]);
      }
      faces_before[m + 1] = faces.size();
      vertices_before[m + 1] = static_cast<int>(out.positions.size());
    }
    std::vector<std::size_t> triangles_after;
    split_faces(faces, out.positions, ctx_, out.triangles, &triangles_after);

    const bool any_uv = std::any_of(uv_of.begin(), uv_of.end(), [](int t) { return t >= 0; });
    if (any_uv) {
      std::vector<glm::vec2>& uvs = look.uvs.emplace_back();
      uvs.reserve(uv_of.size());
      for (int t : uv_of) uvs.push_back(t >= 0 ? file_uvs_[t] : glm::vec2(0.0f));
    }
    if (std::any_of(normal_of.begin(), normal_of.end(), [](int n) { return n >= 0; })) {
      fill_normals(out, normal_of, look.normals);
    }

    int material_names_missing = 0;
    std::string first_missing;
    for (int m = 0; m < meshes; ++m) {
      const auto& [group, material] = keys_[key_of_mesh[m]];
      SourceMesh& mesh = look.meshes.emplace_back();
      mesh.node_name = group;
      bool group_has_several = false;
      for (int other : key_of_mesh)
        group_has_several |= other != key_of_mesh[m] && keys_[other].first == group;
      mesh.name = group.empty()
                      ? (material.empty() ? ctx_file_stem() : material)
                      : (group_has_several && !material.empty() ? group + "." + material : group);
      if (!material.empty()) {
        auto found = material_of.find(material);
        if (found == material_of.end()) {
          // Named but defined nowhere: kept by name, grey, so an export still tells them apart.
          if (material_names_missing++ == 0) first_missing = material;
          found = material_of.emplace(material, static_cast<int>(look.materials.size())).first;
          look.materials.emplace_back().name = material;
        }
        mesh.material = found->second;
      }
      mesh.first_vertex = vertices_before[m];
      mesh.vertex_count = vertices_before[m + 1] - vertices_before[m];
      mesh.first_triangle =
          faces_before[m] == 0 ? 0 : static_cast<int>(triangles_after[faces_before[m] - 1]);
      mesh.triangle_count =
          (faces_before[m + 1] == 0 ? 0
                                    : static_cast<int>(triangles_after[faces_before[m + 1] - 1])) -
          mesh.first_triangle;
    }
    if (material_names_missing > 0 && side_files_ != nullptr) {
      ctx_.warn(0, plural(material_names_missing, "material") +
                       " used (usemtl) but defined in no "
                       "material library read (the first, " +
                       shown(first_missing) + "); shown grey");
    }
    return out;
  }

  std::string ctx_file_stem() const { return ctx_.file().stem().string(); }

  // The file's normals per vertex; a vertex whose corners named none gets its faces' normal.
  void fill_normals(const RawMesh& mesh, const std::vector<int>& normal_of,
                    std::vector<glm::vec3>& normals) const {
    normals.assign(normal_of.size(), glm::vec3(0.0f));
    bool missing = false;
    for (std::size_t v = 0; v < normal_of.size(); ++v) {
      if (normal_of[v] >= 0) {
        normals[v] = file_normals_[normal_of[v]];
      } else {
        missing = true;
      }
    }
    if (missing) {
      for (const std::array<int, 3>& t : mesh.triangles) {
        const glm::vec3 n = glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                                       mesh.positions[t[2]] - mesh.positions[t[0]]);
        for (int corner : t)
          if (normal_of[corner] < 0) normals[corner] += n;
      }
    }
    for (glm::vec3& n : normals) {
      const float length = glm::length(n);
      n = length > 0.0f && std::isfinite(length) ? n / length : glm::vec3(0.0f, 0.0f, 1.0f);
    }
  }

  // The materials of every mtllib into look.materials (and their images into look.textures);
  // by name. A library or image that cannot be read is a warning, never an error.
  std::map<std::string, int> read_material_libraries(MeshLook& look) {
    std::map<std::string, int> material_of;
    std::map<std::string, int> texture_of;  // by path relative to the OBJ's folder
    for (const auto& [name, line] : libraries_) {
      if (side_files_ == nullptr) {
        ctx_.warn(line, "material library " + shown(name) +
                            " not read: the OBJ was read without the files beside it, so its "
                            "materials keep their names only and have no textures");
        continue;
      }
      const std::string library = side_file_name(name);
      std::optional<std::string> text = (*side_files_)(library);
      if (!text) {
        ctx_.warn(line, "material library " + shown(library) +
                            " not found beside the file; its materials are shown grey");
        continue;
      }
      read_mtl(*text, library, look, material_of, texture_of);
    }
    return material_of;
  }

  void read_mtl(std::string_view text, const std::string& library, MeshLook& look,
                std::map<std::string, int>& material_of, std::map<std::string, int>& texture_of) {
    const std::filesystem::path library_file = ctx_.file().parent_path() / library;
    const Context mtl(library_file, ctx_.warnings());
    std::string decoded;
    text = decode_text(text, decoded);
    LineReader lines(text);
    std::string_view line;
    int number = 0;
    MeshMaterial* current = nullptr;
    while (lines.next(line, number)) {
      Tokens tokens(line);
      std::string_view keyword;
      if (!tokens.next(keyword)) continue;
      if (keyword == "newmtl") {
        const std::string name = rest_of_statement(tokens);
        auto [it, added] = material_of.try_emplace(name, static_cast<int>(look.materials.size()));
        if (added) look.materials.emplace_back().name = name;
        current = &look.materials[it->second];
        continue;
      }
      if (current == nullptr) continue;
      if (keyword == "Kd") {
        for (int i = 0; i < 3; ++i) {
          std::string_view value;
          if (!tokens.next(value)) break;
          current->base_color[i] = std::clamp(mtl_number(value, number, mtl), 0.0f, 1.0f);
        }
      } else if (keyword == "d" || keyword == "Tr") {
        std::string_view value;
        if (!tokens.next(value)) continue;
        const float opacity = std::clamp(mtl_number(value, number, mtl), 0.0f, 1.0f);
        current->base_color.a = keyword == "d" ? opacity : 1.0f - opacity;
        current->alpha_mode =
            current->base_color.a < 1.0f ? MeshAlphaMode::kBlend : MeshAlphaMode::kOpaque;
      } else if (keyword == "Ns") {
        std::string_view value;
        if (!tokens.next(value)) continue;
        // Blinn-Phong's exponent to GGX's: alpha = sqrt(2 / (Ns + 2)), roughness = sqrt(alpha).
        const float shininess = std::max(0.0f, mtl_number(value, number, mtl));
        current->roughness = std::sqrt(std::sqrt(2.0f / (shininess + 2.0f)));
      } else if (keyword == "Ke") {
        for (int i = 0; i < 3; ++i) {
          std::string_view value;
          if (!tokens.next(value)) break;
          current->emissive[i] = std::clamp(mtl_number(value, number, mtl), 0.0f, 1.0f);
        }
      } else if (keyword == "map_Kd") {
        const std::string image = mtl_map_file_name(rest_of_statement(tokens));
        if (image.empty()) continue;
        const std::string relative =
            side_file_name((std::filesystem::path(library).parent_path() / image).string());
        auto found = texture_of.find(relative);
        if (found == texture_of.end()) {
          const int texture = read_texture(relative, number, mtl, look);
          found = texture_of.emplace(relative, texture).first;
        }
        current->base_color_texture.texture = found->second;
      }
    }
  }

  // A number in an .mtl; a malformed one is the .mtl's error, named by file and line.
  static float mtl_number(std::string_view token, int number, const Context& mtl) {
    return parse_look_coordinate(token, number, mtl);
  }

  int read_texture(const std::string& relative, int number, const Context& mtl, MeshLook& look) {
    std::optional<std::string> bytes = (*side_files_)(relative);
    if (!bytes) {
      mtl.warn(number, "texture " + shown(relative) + " not found; the material has no texture");
      return -1;
    }
    const std::string mime = image_mime_type(*bytes);
    if (mime.empty()) {
      mtl.warn(number, "texture " + shown(relative) +
                           " is neither PNG nor JPEG; the material has no texture");
      return -1;
    }
    MeshTexture& texture = look.textures.emplace_back();
    texture.name = std::filesystem::path(relative).filename().string();
    texture.mime_type = mime;
    texture.bytes = std::move(*bytes);
    return static_cast<int>(look.textures.size()) - 1;
  }

  const Context& ctx_;
  MeshLook* look_;
  const SideFileReader* side_files_;
  RawMesh raw_;
  std::vector<glm::vec3> colors_;  // one per vertex, white where a vertex has none
  std::size_t colored_vertices_ = 0;
  float largest_color_ = 0.0f;
  FaceList faces_;
  long long largest_index_ = 0;
  int largest_index_line_ = 0;
  Tally points_;
  Tally lines_;
  Tally materials_;
  Tally unsupported_;
  std::string first_unsupported_;
  std::string joined_;
  // The look: vt and vn as read, each face corner's vt and vn (-1: none; both empty until a
  // corner names one), the (group, material) run of each face (empty while all are in run 0).
  std::vector<glm::vec2> file_uvs_;
  std::vector<glm::vec3> file_normals_;
  std::vector<int> corner_uv_, corner_normal_;
  std::vector<int> face_key_;
  std::vector<std::pair<std::string, std::string>> keys_{{"", ""}};  // group, material
  int current_key_ = 0;
  std::string group_, material_;
  bool used_materials_ = false;
  std::vector<std::pair<std::string, int>> libraries_;  // mtllib names, their lines
};

// ---------------------------------------------------------------------------------------
// Files

void append_triple(std::string& out, const glm::vec3& v) {
  append_number(out, v.x);
  out += ' ';
  append_number(out, v.y);
  out += ' ';
  append_number(out, v.z);
}

// The writer refuses what the readers would refuse, so every saved file reads back.
void check_writable(const std::filesystem::path& file, const RawMesh& mesh) {
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3& p = mesh.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw FileError(file, "cannot save: vertex " + std::to_string(i) +
                                " has a coordinate that is not a finite number");
    }
  }
  if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size()) {
    throw FileError(file, "cannot save: " + std::to_string(mesh.colors.size()) + " colours for " +
                              std::to_string(mesh.positions.size()) + " vertices");
  }
  const auto count = static_cast<long long>(mesh.positions.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int index : mesh.triangles[f]) {
      if (index < 0 || index >= count) {
        throw FileError(file, "cannot save: triangle " + std::to_string(f) + " uses vertex " +
                                  std::to_string(index) + " of " + std::to_string(count));
      }
    }
  }
}

std::string format_off(const RawMesh& mesh) {
  const bool colored = !mesh.colors.empty();
  std::string out = colored ? "COFF\n" : "OFF\n";
  out.reserve(mesh.positions.size() * (colored ? 72 : 40) + mesh.triangles.size() * 24 + 64);
  out += "# written by Animate3D\n";
  out +=
      std::to_string(mesh.positions.size()) + " " + std::to_string(mesh.triangles.size()) + " 0\n";
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    append_triple(out, mesh.positions[i]);
    if (colored) {
      out += ' ';
      append_triple(out, mesh.colors[i]);
      out += " 1";  // Geomview's COFF colours are RGBA
    }
    out += '\n';
  }
  for (const std::array<int, 3>& t : mesh.triangles) {
    out += "3 ";
    append_number(out, t[0]);
    out += ' ';
    append_number(out, t[1]);
    out += ' ';
    append_number(out, t[2]);
    out += '\n';
  }
  return out;
}

std::string format_obj(const RawMesh& mesh) {
  const bool colored = !mesh.colors.empty();
  std::string out = "# written by Animate3D\n";
  out.reserve(mesh.positions.size() * (colored ? 72 : 40) + mesh.triangles.size() * 24 + 64);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    out += "v ";
    append_triple(out, mesh.positions[i]);
    if (colored) {
      out += ' ';
      append_triple(out, mesh.colors[i]);
    }
    out += '\n';
  }
  for (const std::array<int, 3>& t : mesh.triangles) {
    out += "f ";
    append_number(out, t[0] + 1);
    out += ' ';
    append_number(out, t[1] + 1);
    out += ' ';
    append_number(out, t[2] + 1);
    out += '\n';
  }
  return out;
}

}  // namespace

RawMesh parse_off(std::string_view text, const std::filesystem::path& file,
                  MeshWarnings& warnings) {
  const Context ctx(file, warnings);
  std::string decoded;
  text = decode_mesh_text(text, decoded, ctx);
  LineReader lines(text);
  const OffHeader header = read_off_header(lines, ctx);

  RawMesh raw;
  // The counts are only trusted as far as the file could hold them: a damaged count must
  // not reserve gigabytes.
  const auto plausible = static_cast<long long>(text.size() / 4);
  raw.positions.reserve(static_cast<std::size_t>(std::min(header.vertices, plausible)));
  if (header.colors) raw.colors.reserve(raw.positions.capacity());
  float largest_color = 0.0f;
  std::string_view line;
  int number = 0;
  const bool plain_vertices = !header.colors;
  for (long long v = 0; v < header.vertices; ++v) {
    if (plain_vertices && read_plain_off_vertex(lines, raw)) continue;
    if (!lines.next_content(line, number)) {
      ctx.fail(lines.last_line(),
               "file ends after " + std::to_string(v) + " of " + plural(header.vertices, "vertex"));
    }
    read_off_vertex(line, number, header, raw, largest_color, ctx);
  }
  if (header.faces == 0) ctx.fail(0, no_faces_problem(raw.positions.size(), 0, 0));

  // Triangles go straight into the mesh while every face is one; the first other face moves
  // those read so far into a face list, and every face after it goes there too.
  raw.triangles.reserve(static_cast<std::size_t>(std::min(header.faces, plausible)));
  long long f = 0;
  while (f < header.faces && read_plain_off_triangle(lines, header.vertices, raw.triangles)) ++f;
  FaceList faces;
  const bool only_triangles = f == header.faces;
  if (!only_triangles) {
    const auto room = static_cast<std::size_t>(std::min(header.faces, plausible));
    faces.corners.reserve(3 * room);
    faces.lines.reserve(room);
    faces.starts.reserve(room + 1);
    // Their lines are never read: split_faces names lines for polygons only.
    for (const auto& t : raw.triangles) {
      faces.corners.insert(faces.corners.end(), t.begin(), t.end());
      faces.end_face(0);
    }
    std::vector<std::array<int, 3>>().swap(raw.triangles);
  }
  for (; f < header.faces && !only_triangles; ++f) {
    if (read_plain_off_face(lines, header.vertices, faces)) continue;
    if (!lines.next_content(line, number)) {
      ctx.fail(lines.last_line(),
               "file ends after " + std::to_string(f) + " of " + plural(header.faces, "face"));
    }
    read_off_face(line, number, header.vertices, faces, ctx);
  }
  if (lines.next_content(line, number)) {
    ctx.warn(number, "text after the last of the " + plural(header.faces, "face") +
                         " the header announced ignored");
  }
  if (header.colors) normalise_colours(raw.colors, largest_color);
  if (!only_triangles) split_faces(faces, raw.positions, ctx, raw.triangles);
  return raw;
}

RawMesh parse_obj(std::string_view text, const std::filesystem::path& file,
                  MeshWarnings& warnings) {
  const Context ctx(file, warnings);
  std::string decoded;
  text = decode_mesh_text(text, decoded, ctx);
  return ObjParser(ctx, nullptr, nullptr).parse(text);
}

ImportedScene parse_obj_scene(std::string_view text, const std::filesystem::path& file,
                              const SideFileReader* side_files, MeshWarnings& warnings) {
  const Context ctx(file, warnings);
  std::string decoded;
  text = decode_mesh_text(text, decoded, ctx);
  ImportedScene scene;
  scene.mesh = ObjParser(ctx, &scene.look, side_files).parse(text);
  return scene;
}

SideFileReader side_files_beside(const std::filesystem::path& file) {
  const std::filesystem::path folder = file.parent_path();
  return [folder](const std::string& name) -> std::optional<std::string> {
    const std::filesystem::path path = folder / name;
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) return std::nullopt;
    try {
      return read_file(path);
    } catch (const FileError&) {
      return std::nullopt;
    }
  };
}

const std::vector<std::string>& mesh_file_extensions() {
  static const std::vector<std::string> kExtensions = [] {
    std::vector<std::string> extensions = {".off", ".obj"};
    const std::vector<std::string>& scenes = scene_file_extensions();
    extensions.insert(extensions.end(), scenes.begin(), scenes.end());
    return extensions;
  }();
  return kExtensions;
}

namespace {

// What to say when nothing reads the file, listing what would.
[[noreturn]] void refuse_extension(const std::filesystem::path& file,
                                   const std::string& extension) {
  std::string known;
  for (const std::string& candidate : mesh_file_extensions())
    known += (known.empty() ? "" : " ") + candidate;
  throw MeshReadError(
      file, 0,
      (extension.empty() ? "no file extension" : "unsupported file type '" + extension + "'") +
          " (Animate3D reads " + known + ")");
}

}  // namespace

ImportedScene read_mesh_file(const std::filesystem::path& file, MeshWarnings& warnings) {
  const std::string extension = lowercase_extension(file);
  if (is_scene_file(file)) return read_scene(file, warnings);
  if (extension != ".off" && extension != ".obj") refuse_extension(file, extension);
  FileBytes bytes;
  try {
    bytes = read_file_bytes(file);
  } catch (const FileError& error) {
    throw MeshReadError(file, 0, error.problem());
  }
  const std::string_view text = bytes.view();
  if (extension == ".obj") {
    const SideFileReader beside = side_files_beside(file);
    return parse_obj_scene(text, file, &beside, warnings);
  }
  return {parse_off(text, file, warnings), {}, std::nullopt, {}};
}

ImportedScene parse_mesh_file(std::string_view bytes, const std::filesystem::path& file,
                              MeshWarnings& warnings) {
  const std::string extension = lowercase_extension(file);
  if (is_scene_file(file)) return parse_scene(bytes, file, warnings);
  if (extension == ".off") return {parse_off(bytes, file, warnings), {}, std::nullopt, {}};
  if (extension == ".obj") return parse_obj_scene(bytes, file, nullptr, warnings);
  refuse_extension(file, extension);
}

RawMesh read_raw_mesh(const std::filesystem::path& file, MeshWarnings& warnings) {
  return read_mesh_file(file, warnings).mesh;
}

RawMesh parse_mesh(std::string_view bytes, const std::filesystem::path& file,
                   MeshWarnings& warnings) {
  return parse_mesh_file(bytes, file, warnings).mesh;
}

UpAxisChoice choose_up_axis(const ImportedScene& scene, std::optional<UpAxis> user) {
  if (user) return {*user, "user", "--up " + std::string(up_axis_name(*user))};
  if (scene.file_up_axis) return *scene.file_up_axis;
  return guess_up_axis(scene.mesh);
}

void write_mesh(const std::filesystem::path& file, const RawMesh& mesh) {
  const std::string extension = lowercase_extension(file);
  if (extension != ".off" && extension != ".obj") {
    throw FileError(file, (extension.empty() ? "no file extension"
                                             : "unsupported file type '" + extension + "'") +
                              " (Animate3D writes .off and .obj)");
  }
  check_writable(file, mesh);
  write_file_atomically(file, extension == ".off" ? format_off(mesh) : format_obj(mesh));
}

}  // namespace a3d
