#include "animation/bvh.h"

#include "engine/error.h"

#include "animation/clip.h"
#include "animation/pose.h"
#include "engine/file_io.h"
#include "skeleton/skeleton.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <initializer_list>
#include <stdexcept>
#include <unordered_map>

namespace a3d {
namespace {

constexpr const char* kChannelNames[] = {"Xposition", "Yposition", "Zposition",
                                         "Xrotation", "Yrotation", "Zrotation"};

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f';
}

bool same_word(std::string_view word, std::string_view keyword) {
  if (word.size() != keyword.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
    if (lower(word[i]) != lower(keyword[i])) return false;
  }
  return true;
}

// What a message shows of a word from the file: at most 40 characters, no control bytes.
std::string quote_word(std::string_view word) {
  std::string shown = "'";
  for (char c : word.substr(0, 40)) shown += (static_cast<unsigned char>(c) < 32) ? '?' : c;
  if (word.size() > 40) shown += "...";
  return shown + "'";
}

// The text's lines, "\n", "\r\n" and a lone "\r" each ending one, numbered from 1.
class LineWalker {
 public:
  explicit LineWalker(std::string_view text) : text_(text) {
    if (text_.starts_with("\xEF\xBB\xBF")) text_.remove_prefix(3);  // a UTF-8 byte order mark
  }
  bool next(std::string_view& line) {
    if (cursor_ >= text_.size()) return false;
    std::size_t end = cursor_;
    while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
    line = text_.substr(cursor_, end - cursor_);
    ++number_;
    cursor_ =
        end + ((end + 1 < text_.size() && text_[end] == '\r' && text_[end + 1] == '\n') ? 2 : 1);
    return true;
  }
  int number() const { return number_; }
  std::size_t remaining() const { return text_.size() - std::min(cursor_, text_.size()); }

 private:
  std::string_view text_;
  std::size_t cursor_ = 0;
  int number_ = 0;
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// A finite number, a leading '+' allowed; false for anything else.
bool parse_double(std::string_view word, double& value) {
  const char* first = word.data();
  const char* last = word.data() + word.size();
  if (word.size() > 1 && *first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, value);
  return error == std::errc() && end == last && std::isfinite(value);
}

class HierarchyReader {
 public:
  HierarchyReader(const std::filesystem::path& file, LineWalker& lines)
      : file_(file), lines_(lines) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw BvhError(file_, lines_.number(), problem);
  }

  // Reads from HIERARCHY through MOTION.
  std::vector<BvhJoint> read() {
    std::string_view line;
    std::vector<std::string_view> words;
    while (words.empty()) {
      if (!lines_.next(line)) fail("empty file: not a BVH file (it must start with HIERARCHY)");
      words = split_words(line);
    }
    if (!same_word(words[0], "HIERARCHY") || words.size() != 1)
      fail("not a BVH file: the first line must be HIERARCHY, not " + quote_word(line));
    while (lines_.next(line)) {
      words = split_words(line);
      if (words.empty()) continue;
      if (pending_ >= 0) {
        if (words[0] != "{")
          fail("expected '{' after " + describe(pending_) + ", found " + quote_word(words[0]));
        open_pending();
        if (words.size() > 1) fail("unexpected " + quote_word(words[1]) + " after '{'");
        continue;
      }
      const std::string_view keyword = words[0];
      if (keyword == "{") {
        fail("'{' with no ROOT, JOINT or End Site before it");
      } else if (keyword == "}") {
        for (std::string_view word : words) {
          if (word != "}") fail("unexpected " + quote_word(word) + " after '}'");
          close();
        }
      } else if (same_word(keyword, "ROOT") || same_word(keyword, "JOINT")) {
        begin_joint(line, words, same_word(keyword, "ROOT"));
      } else if (same_word(keyword, "End")) {
        if (words.size() < 2 || !same_word(words[1], "Site"))
          fail("expected 'End Site', found " + quote_word(line));
        const bool opens = words.size() > 2 && words[2] == "{";
        if (words.size() > (opens ? 3u : 2u))
          fail("unexpected " + quote_word(words[opens ? 3 : 2]) + " after 'End Site'");
        if (open_.empty()) fail("End Site outside any joint");
        if (joints_[std::size_t(open_.back())].end_site) fail("an End Site inside an End Site");
        add_joint(joints_[std::size_t(open_.back())].name + "_end", open_.back(), true);
        if (opens) open_pending();
      } else if (same_word(keyword, "OFFSET")) {
        if (open_.empty()) fail("OFFSET outside any joint");
        Parsed& parsed = parsed_[std::size_t(open_.back())];
        if (parsed.has_offset) fail("a second OFFSET for " + describe(open_.back()));
        if (words.size() != 4)
          fail("OFFSET needs 3 numbers, found " + std::to_string(words.size() - 1));
        glm::dvec3& offset = joints_[std::size_t(open_.back())].offset;
        for (int axis = 0; axis < 3; ++axis) offset[axis] = number(words[std::size_t(axis) + 1]);
        parsed.has_offset = true;
      } else if (same_word(keyword, "CHANNELS")) {
        read_channels(words);
      } else if (same_word(keyword, "MOTION")) {
        if (words.size() != 1) fail("unexpected " + quote_word(words[1]) + " after MOTION");
        if (!open_.empty())
          fail("MOTION while " + describe(open_.back()) + " is open: a '}' is missing");
        if (joints_.empty()) fail("no ROOT before MOTION");
        return std::move(joints_);
      } else if (same_word(keyword, "HIERARCHY")) {
        fail("a second HIERARCHY");
      } else {
        fail("unknown keyword " + quote_word(keyword) + " in the hierarchy");
      }
    }
    if (pending_ >= 0)
      fail("the file ends where '{' after " + describe(pending_) + " was expected");
    if (!open_.empty())
      fail("the file ends inside " + describe(open_.back()) + ": a '}' is missing");
    fail(joints_.empty() ? "the file ends before any ROOT" : "the file ends before MOTION");
  }

 private:
  struct Parsed {
    int line = 0;
    bool has_offset = false;
    bool has_channels = false;
    bool has_children = false;
  };

  double number(std::string_view word) const {
    double value = 0.0;
    if (!parse_double(word, value)) fail(quote_word(word) + " is not a number");
    return value;
  }

  std::string describe(int joint) const {
    const BvhJoint& j = joints_[std::size_t(joint)];
    const std::string what =
        j.end_site ? "the End Site of " + quote_word(joints_[std::size_t(j.parent)].name)
                   : (j.parent < 0 ? "ROOT " : "JOINT ") + quote_word(j.name);
    return what + " (line " + std::to_string(parsed_[std::size_t(joint)].line) + ")";
  }

  void begin_joint(std::string_view line, const std::vector<std::string_view>& words, bool root) {
    const char* keyword = root ? "ROOT" : "JOINT";
    // The name is the rest of the line, spaces and all; a '{' at its end opens the joint.
    std::string_view name =
        line.substr(std::size_t(words[0].data() + words[0].size() - line.data()));
    bool opens = false;
    if (words.size() > 1 && words.back() == "{") {
      opens = true;
      name = name.substr(0, std::size_t(words.back().data() - name.data()));
    }
    while (!name.empty() && is_blank(name.front())) name.remove_prefix(1);
    while (!name.empty() && is_blank(name.back())) name.remove_suffix(1);
    if (name.empty()) fail(std::string(keyword) + " with no name");
    if (root && !open_.empty())
      fail("ROOT inside " + describe(open_.back()) + ": a '}' is missing");
    if (!root && open_.empty()) fail("JOINT " + quote_word(name) + " outside any ROOT");
    if (!root && joints_[std::size_t(open_.back())].end_site)
      fail("JOINT " + quote_word(name) + " inside an End Site");
    const auto [first, fresh] = line_of_name_.emplace(std::string(name), lines_.number());
    if (!fresh)
      fail("a second joint named " + quote_word(name) + " (the first is on line " +
           std::to_string(first->second) + ")");
    add_joint(std::string(name), root ? -1 : open_.back(), false);
    if (opens) open_pending();
  }

  void add_joint(std::string name, int parent, bool end_site) {
    if (parent >= 0) parsed_[std::size_t(parent)].has_children = true;
    BvhJoint joint;
    joint.name = std::move(name);
    joint.parent = parent;
    joint.end_site = end_site;
    joints_.push_back(std::move(joint));
    parsed_.push_back({lines_.number(), false, false, false});
    pending_ = int(joints_.size()) - 1;
  }

  void open_pending() {
    open_.push_back(pending_);
    pending_ = -1;
  }

  void close() {
    if (open_.empty()) fail("'}' with nothing open");
    const int joint = open_.back();
    if (!parsed_[std::size_t(joint)].has_offset) fail(describe(joint) + " has no OFFSET");
    open_.pop_back();
  }

  void read_channels(const std::vector<std::string_view>& words) {
    if (open_.empty()) fail("CHANNELS outside any joint");
    const int joint = open_.back();
    BvhJoint& target = joints_[std::size_t(joint)];
    Parsed& parsed = parsed_[std::size_t(joint)];
    if (target.end_site) fail("an End Site has no CHANNELS");
    if (parsed.has_channels) fail("a second CHANNELS for " + describe(joint));
    // Frames list the channels in the order the CHANNELS lines come, which is the joints'
    // order only when each comes before the joint's children.
    if (parsed.has_children) fail("CHANNELS of " + describe(joint) + " after its children");
    if (words.size() < 2) fail("CHANNELS needs a count");
    int count = -1;
    const auto [end, error] =
        std::from_chars(words[1].data(), words[1].data() + words[1].size(), count);
    if (error != std::errc() || end != words[1].data() + words[1].size() || count < 0 || count > 6)
      fail("CHANNELS count " + quote_word(words[1]) + " is not 0 to 6");
    if (words.size() != std::size_t(count) + 2)
      fail("CHANNELS " + std::to_string(count) + " names " + std::to_string(words.size() - 2) +
           " channels");
    for (std::size_t i = 2; i < words.size(); ++i) {
      int found = -1;
      for (int c = 0; c < 6; ++c)
        if (same_word(words[i], kChannelNames[c])) found = c;
      if (found < 0)
        fail("unknown channel " + quote_word(words[i]) +
             " (channels are Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation)");
      const auto channel = BvhChannel(found);
      if (std::find(target.channels.begin(), target.channels.end(), channel) !=
          target.channels.end())
        fail("channel " + quote_word(words[i]) + " twice for " + describe(joint));
      target.channels.push_back(channel);
    }
    parsed.has_channels = true;
  }

  const std::filesystem::path& file_;
  LineWalker& lines_;
  std::vector<BvhJoint> joints_;
  std::vector<Parsed> parsed_;
  std::unordered_map<std::string, int> line_of_name_;
  std::vector<int> open_;  // joints whose '{' has come and '}' not yet
  int pending_ = -1;       // a joint whose '{' must come next
};

// "Frames: N" or "Frame Time: T": the words after the label, which may carry the colon or
// stand apart from it.
bool read_label(const std::vector<std::string_view>& words,
                std::initializer_list<const char*> label, std::string_view& value) {
  const std::vector<std::string_view>& rest = words;
  std::size_t i = 0;
  for (const char* part : label) {
    std::string_view want = part;
    if (i >= rest.size()) return false;
    if (same_word(rest[i], want)) {
      ++i;
      continue;
    }
    // The last part carries the colon: "Frames:" or "Frames" ":".
    if (want.back() == ':' && same_word(rest[i], want.substr(0, want.size() - 1)) &&
        i + 1 < rest.size() && rest[i + 1] == ":") {
      i += 2;
      continue;
    }
    return false;
  }
  if (i + 1 != rest.size()) return false;
  value = rest[i];
  return true;
}

std::string next_words(LineWalker& lines, std::vector<std::string_view>& words) {
  std::string_view line;
  while (lines.next(line)) {
    words = split_words(line);
    if (!words.empty()) return std::string(line);
  }
  words.clear();
  return {};
}

void read_motion(const std::filesystem::path& file, LineWalker& lines, BvhMotion& motion) {
  std::vector<std::string_view> words;
  std::string line = next_words(lines, words);
  if (words.empty()) throw BvhError(file, lines.number(), "the file ends before 'Frames:'");
  std::string_view value;
  if (!read_label(words, {"Frames:"}, value))
    throw BvhError(file, lines.number(), "expected 'Frames: N', found " + quote_word(line));
  long long frames = -1;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), frames);
  if (error != std::errc() || end != value.data() + value.size() || frames < 0 || frames > INT_MAX)
    throw BvhError(file, lines.number(),
                   "Frames: " + quote_word(value) + " is not a whole number of frames");
  line = next_words(lines, words);
  if (words.empty()) throw BvhError(file, lines.number(), "the file ends before 'Frame Time:'");
  if (!read_label(words, {"Frame", "Time:"}, value))
    throw BvhError(file, lines.number(),
                   "expected 'Frame Time: SECONDS', found " + quote_word(line));
  if (!parse_double(value, motion.frame_time) || !(motion.frame_time > 0.0))
    throw BvhError(file, lines.number(),
                   "Frame Time: " + quote_word(value) + " is not a number of seconds above 0");
  motion.frame_count = int(frames);

  const std::size_t channels = std::size_t(motion.channel_count());
  // Each number takes two bytes at least, so a lying frame count cannot reserve much more
  // than the file.
  motion.values.reserve(
      std::min<std::size_t>(std::size_t(frames) * channels, lines.remaining() / 2 + channels));
  int frame = 0;
  std::string_view text;
  while (lines.next(text)) {
    const std::size_t before = motion.values.size();
    std::size_t i = 0;
    while (true) {
      while (i < text.size() && is_blank(text[i])) ++i;
      if (i == text.size()) break;
      std::size_t start = i;
      while (i < text.size() && !is_blank(text[i])) ++i;
      const std::string_view word = text.substr(start, i - start);
      double number = 0.0;
      if (!parse_double(word, number))
        throw BvhError(file, lines.number(), quote_word(word) + " is not a number");
      if (motion.values.size() - before == channels) {
        const std::size_t count = channels + 1 + split_words(text.substr(i)).size();
        throw BvhError(file, lines.number(),
                       "frame " + std::to_string(frame + 1) + " has " + std::to_string(count) +
                           " numbers; the hierarchy has " + std::to_string(channels) + " channels");
      }
      motion.values.push_back(number);
    }
    const std::size_t count = motion.values.size() - before;
    if (count == 0) continue;  // a blank line
    if (count != channels)
      throw BvhError(file, lines.number(),
                     "frame " + std::to_string(frame + 1) + " has " + std::to_string(count) +
                         " numbers; the hierarchy has " + std::to_string(channels) + " channels");
    ++frame;
  }
  // Some exporters write one frame more than they count (assimp's Boxing_Toes.bvh): Blender
  // reads them all, and so do we, keeping what the file said.
  if (frame > motion.frame_count) {
    motion.declared_frames = motion.frame_count;
    motion.frame_count = frame;
  }
  if (channels > 0 && frame != motion.frame_count)
    throw BvhError(file, lines.number(),
                   "the file ends after " + std::to_string(frame) + " frames; 'Frames: " +
                       std::to_string(motion.frame_count) + "' promised more");
}

glm::dvec3 axis_of(BvhChannel channel) {
  glm::dvec3 axis(0.0);
  axis[int(channel) % 3] = 1.0;
  return axis;
}

bool is_rotation(BvhChannel channel) {
  return int(channel) >= int(BvhChannel::kXrotation);
}

void check_frame(const BvhMotion& motion, int frame) {
  if (frame < 0 || frame >= motion.frame_count)
    throw Error(ErrorKind::kInternal, "BVH frame " + std::to_string(frame) + " outside 0 to " +
                                          std::to_string(motion.frame_count - 1));
  if (const std::string problem = motion.validate(); !problem.empty())
    throw Error(ErrorKind::kBadInput, "inconsistent BVH motion: " + problem);
}

// Angles (z, x, y) in degrees with R = Rz(z) * Rx(x) * Ry(y), the order the writer's channels
// take. x lies in [-90, 90]; at +-90 (gimbal lock) y is 0 and z takes the whole turn.
glm::dvec3 zxy_degrees_from_rotation(const glm::dquat& rotation) {
  const glm::dmat3 m = glm::mat3_cast(glm::normalize(rotation));
  const auto at = [&m](int row, int column) { return m[column][row]; };  // glm: [column][row]
  const double cos_x = std::hypot(at(2, 0), at(2, 2));
  glm::dvec3 angles;  // z, x, y in radians
  angles[1] = std::atan2(at(2, 1), cos_x);
  if (cos_x > 1e-12) {
    angles[0] = std::atan2(-at(0, 1), at(1, 1));
    angles[2] = std::atan2(-at(2, 0), at(2, 2));
  } else {
    angles[0] = std::atan2(at(1, 0), at(0, 0));
    angles[2] = 0.0;
  }
  return glm::degrees(angles);
}

// The same turn as `angle`, within half a turn of `previous`, so curves do not jump 360
// degrees between frames.
double nearest_turn(double angle, double previous) {
  return angle + 360.0 * std::round((previous - angle) / 360.0);
}

}  // namespace

const char* bvh_channel_name(BvhChannel channel) {
  return kChannelNames[int(channel)];
}

int BvhMotion::channel_count() const {
  int count = 0;
  for (const BvhJoint& joint : joints) count += int(joint.channels.size());
  return count;
}

int BvhMotion::find(const std::string& name) const {
  for (std::size_t j = 0; j < joints.size(); ++j)
    if (!joints[j].end_site && joints[j].name == name) return int(j);
  return -1;
}

std::string BvhMotion::validate() const {
  int channels = 0;
  std::vector<int> chain;  // the ancestors of the joint before, so the order is the file's
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const BvhJoint& joint = joints[j];
    const auto which = [&] { return "joint " + std::to_string(j) + " ('" + joint.name + "')"; };
    if (joint.name.empty() || joint.name.find_first_of("\r\n") != std::string::npos ||
        is_blank(joint.name.front()) || is_blank(joint.name.back()))
      return which() + " has no name or one that a line cannot hold";
    if (joint.parent >= int(j) || joint.parent < -1) return which() + " comes before its parent";
    while (!chain.empty() && chain.back() != joint.parent) chain.pop_back();
    if (joint.parent >= 0 && chain.empty())
      return which() + " is not inside its parent's block (joints must be in file order)";
    if (joint.parent >= 0 && joints[std::size_t(joint.parent)].end_site)
      return which() + " is inside an End Site";
    if (joint.end_site && (joint.parent < 0 || !joint.channels.empty()))
      return which() + " is an End Site with channels or without a parent";
    if (joint.channels.size() > 6) return which() + " has more than 6 channels";
    for (std::size_t a = 0; a < joint.channels.size(); ++a)
      for (std::size_t b = a + 1; b < joint.channels.size(); ++b)
        if (joint.channels[a] == joint.channels[b]) return which() + " has a channel twice";
    if (joint.first_channel != channels)
      return which() + " starts at channel " + std::to_string(joint.first_channel) + ", not " +
             std::to_string(channels);
    if (!std::isfinite(joint.offset.x) || !std::isfinite(joint.offset.y) ||
        !std::isfinite(joint.offset.z))
      return which() + " has an offset that is not finite";
    channels += int(joint.channels.size());
    chain.push_back(int(j));
  }
  if (!(frame_time > 0.0) || !std::isfinite(frame_time)) return "the frame time is not above 0";
  if (frame_count < 0) return "the frame count is below 0";
  if (values.size() != std::size_t(frame_count) * std::size_t(channels))
    return std::to_string(values.size()) + " values for " + std::to_string(frame_count) +
           " frames of " + std::to_string(channels) + " channels";
  return {};
}

BvhMotion parse_bvh(std::string_view text, const std::filesystem::path& file) {
  LineWalker lines(text);
  BvhMotion motion;
  motion.joints = HierarchyReader(file, lines).read();
  int channels = 0;
  for (BvhJoint& joint : motion.joints) {
    joint.first_channel = channels;
    channels += int(joint.channels.size());
  }
  read_motion(file, lines, motion);
  return motion;
}

BvhMotion read_bvh(const std::filesystem::path& file) {
  const std::string text = read_text_file(file);
  return parse_bvh(text, file);
}

std::vector<BvhTransform> bvh_local_transforms(const BvhMotion& motion, int frame) {
  check_frame(motion, frame);
  const double* values = motion.frame(frame);
  std::vector<BvhTransform> local(motion.joints.size());
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    BvhTransform& transform = local[j];
    transform.position = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const BvhChannel channel = joint.channels[c];
      const double value = values[std::size_t(joint.first_channel) + c];
      if (is_rotation(channel))
        transform.rotation =
            transform.rotation * glm::angleAxis(glm::radians(value), axis_of(channel));
      else
        transform.position[int(channel) % 3] = value;
    }
  }
  return local;
}

std::vector<BvhTransform> bvh_global_transforms(const BvhMotion& motion, int frame) {
  std::vector<BvhTransform> global = bvh_local_transforms(motion, frame);
  for (std::size_t j = 0; j < global.size(); ++j) {
    const int parent = motion.joints[j].parent;
    if (parent < 0) continue;
    const BvhTransform& up = global[std::size_t(parent)];
    global[j].position = up.position + up.rotation * global[j].position;
    global[j].rotation = up.rotation * global[j].rotation;
  }
  return global;
}

std::vector<glm::dvec3> bvh_joint_positions(const BvhMotion& motion, int frame) {
  const std::vector<BvhTransform> global = bvh_global_transforms(motion, frame);
  std::vector<glm::dvec3> positions(global.size());
  for (std::size_t j = 0; j < global.size(); ++j) positions[j] = global[j].position;
  return positions;
}

BvhMotion bvh_from_clip(const Skeleton& skeleton, const Clip& clip,
                        std::vector<int>* skeleton_joint) {
  if (const std::string problem = clip.validate(); !problem.empty())
    throw Error(ErrorKind::kBadInput, "the clip cannot be written as BVH: " + problem);
  const std::size_t n = skeleton.joints.size();
  std::vector<std::vector<int>> children(n);
  for (std::size_t j = 0; j < n; ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent >= int(j) || parent < -1)
      throw Error(ErrorKind::kBadInput,
                  "skeleton joint '" + skeleton.joints[j].name + "' comes before its parent");
    if (parent >= 0) children[std::size_t(parent)].push_back(int(j));
  }
  glm::dvec3 low(0.0), high(0.0);
  for (std::size_t j = 0; j < n; ++j) {
    low = j == 0 ? skeleton.joints[j].position : glm::min(low, skeleton.joints[j].position);
    high = j == 0 ? skeleton.joints[j].position : glm::max(high, skeleton.joints[j].position);
  }
  const double extent = n > 1 && glm::length(high - low) > 0.0 ? glm::length(high - low) : 1.0;

  // Every frame's pose once; which joints need position channels.
  const BoundClip bound = bind_clip(clip, skeleton);
  const int frames = clip.frame_count();
  std::vector<Pose> poses(std::size_t(frames), Pose::rest(skeleton));
  std::vector<bool> moved(n, false), scaled(n, false);
  for (int f = 0; f < frames; ++f) {
    Pose& pose = poses[std::size_t(f)];
    evaluate_pose(bound, double(clip.first_frame + f), pose);
    for (std::size_t j = 0; j < n; ++j) {
      const JointTransform& local = pose.local[j];
      if (glm::length(local.translation) > 1e-12 * extent) moved[j] = true;
      const glm::dvec3 off_one = glm::abs(local.scale - glm::dvec3(1.0));
      if (std::max({off_one.x, off_one.y, off_one.z}) > 1e-12) scaled[j] = true;
    }
  }
  std::vector<bool> below_scale(n, false), has_position(n, false);
  for (std::size_t j = 0; j < n; ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0)
      below_scale[j] = scaled[std::size_t(parent)] || below_scale[std::size_t(parent)];
    has_position[j] = parent < 0 || moved[j] || below_scale[j];
  }

  // The hierarchy, depth first (the nesting of the file).
  BvhMotion motion;
  motion.frame_time = 1.0 / clip.frame_rate;
  motion.frame_count = frames;
  std::vector<int> bvh_of(n, -1), skeleton_of;
  std::vector<int> stack;
  for (std::size_t j = n; j-- > 0;)
    if (skeleton.joints[j].parent < 0) stack.push_back(int(j));
  const BvhChannel rotations[] = {BvhChannel::kZrotation, BvhChannel::kXrotation,
                                  BvhChannel::kYrotation};
  int channel = 0;
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    const Joint& joint = skeleton.joints[std::size_t(j)];
    BvhJoint out;
    out.name = joint.name;
    out.parent = joint.parent < 0 ? -1 : bvh_of[std::size_t(joint.parent)];
    out.offset = joint.parent < 0
                     ? glm::dvec3(0.0)
                     : joint.position - skeleton.joints[std::size_t(joint.parent)].position;
    if (has_position[std::size_t(j)])
      out.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    out.channels.insert(out.channels.end(), std::begin(rotations), std::end(rotations));
    out.first_channel = channel;
    channel += int(out.channels.size());
    bvh_of[std::size_t(j)] = int(motion.joints.size());
    motion.joints.push_back(out);
    skeleton_of.push_back(j);
    const std::vector<int>& below = children[std::size_t(j)];
    if (below.empty()) {
      BvhJoint end;
      end.name = joint.name + "_end";
      end.parent = bvh_of[std::size_t(j)];
      end.end_site = true;
      end.first_channel = channel;
      const glm::dvec3 bone =
          joint.parent < 0 ? glm::dvec3(0.0)
                           : joint.position - skeleton.joints[std::size_t(joint.parent)].position;
      if (glm::length(bone) > 1e-9 * extent)
        end.offset = 0.5 * bone;
      else
        end.offset = glm::dvec3(0.0, joint.radius > 0.0 ? joint.radius : 0.05 * extent, 0.0);
      motion.joints.push_back(end);
      skeleton_of.push_back(-1);
    }
    for (auto child = below.rbegin(); child != below.rend(); ++child) stack.push_back(*child);
  }

  // The frames: rotation channels are our local rotations (joints have no rest orientation,
  // so a BVH joint's axes are the parent chain's turns of the mesh axes, as ours are);
  // position channels are where the joint stands in its parent's BVH frame.
  motion.values.reserve(std::size_t(frames) * std::size_t(channel));
  std::vector<glm::dquat> turned(n);
  std::vector<glm::dvec3> previous(motion.joints.size(), glm::dvec3(0.0));
  for (int f = 0; f < frames; ++f) {
    const Pose& pose = poses[std::size_t(f)];
    const std::vector<glm::dvec3> positions = posed_joint_positions(skeleton, pose);
    for (std::size_t j = 0; j < n; ++j) {
      const int parent = skeleton.joints[j].parent;
      const glm::dquat local = glm::normalize(pose.local[j].rotation);
      turned[j] = parent < 0 ? local : turned[std::size_t(parent)] * local;
    }
    for (std::size_t b = 0; b < motion.joints.size(); ++b) {
      const int j = skeleton_of[b];
      if (j < 0) continue;
      const int parent = skeleton.joints[std::size_t(j)].parent;
      if (has_position[std::size_t(j)]) {
        const glm::dvec3 at =
            parent < 0 ? positions[std::size_t(j)]
                       : glm::inverse(turned[std::size_t(parent)]) *
                             (positions[std::size_t(j)] - positions[std::size_t(parent)]);
        motion.values.insert(motion.values.end(), {at.x + 0.0, at.y + 0.0, at.z + 0.0});
      }
      glm::dvec3 angles = zxy_degrees_from_rotation(pose.local[std::size_t(j)].rotation);
      for (int a = 0; a < 3; ++a) {
        if (f > 0) angles[a] = nearest_turn(angles[a], previous[b][a]);
        // Rounding's leftovers (1e-17 degrees, -0) written as the 0 they stand for.
        if (std::abs(angles[a]) < 1e-10) angles[a] = 0.0;
      }
      previous[b] = angles;
      motion.values.insert(motion.values.end(), {angles.x, angles.y, angles.z});
    }
  }
  if (skeleton_joint) *skeleton_joint = std::move(skeleton_of);
  return motion;
}

std::string format_bvh(const BvhMotion& motion) {
  if (const std::string problem = motion.validate(); !problem.empty())
    throw Error(ErrorKind::kBadInput, "cannot write this BVH: " + problem);
  std::string out = "HIERARCHY\n";
  std::vector<int> open;
  const auto indent = [&out, &open] { out.append(open.size(), '\t'); };
  const auto close_to = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      indent();
      out += "}\n";
    }
  };
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    close_to(joint.parent);
    indent();
    out += joint.end_site ? "End Site" : (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name;
    out += '\n';
    indent();
    out += "{\n";
    open.push_back(int(j));
    indent();
    out += "OFFSET";
    for (int axis = 0; axis < 3; ++axis) {
      out += ' ';
      append_number(out, joint.offset[axis]);
    }
    out += '\n';
    if (!joint.end_site) {
      indent();
      out += "CHANNELS ";
      append_number(out, int(joint.channels.size()));
      for (BvhChannel channel : joint.channels) {
        out += ' ';
        out += bvh_channel_name(channel);
      }
      out += '\n';
    }
  }
  close_to(-1);
  out += "MOTION\nFrames: ";
  append_number(out, motion.frame_count);
  out += "\nFrame Time: ";
  append_number(out, motion.frame_time);
  out += '\n';
  for (double value : motion.values)
    if (!std::isfinite(value))
      throw Error(ErrorKind::kBadInput, "cannot write this BVH: a value is not finite");
  const std::size_t channels = std::size_t(motion.channel_count());
  for (int f = 0; f < motion.frame_count; ++f) {
    const double* values = motion.frame(f);
    for (std::size_t c = 0; c < channels; ++c) {
      if (c > 0) out += ' ';
      append_number(out, values[c]);
    }
    out += '\n';
  }
  return out;
}

void write_bvh(const std::filesystem::path& file, const BvhMotion& motion) {
  write_file_atomically(file, format_bvh(motion));
}

}  // namespace a3d
