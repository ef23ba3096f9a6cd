#include "skeleton/skeleton_io.h"

#include "engine/file_io.h"

#include <unordered_set>

namespace a3d {
namespace {}  // namespace

std::string format_skeleton(const Skeleton& skeleton) {
  std::string out =
      "# Animate3D skeleton: joints with parents before children, positions in mesh units\n";
  out += "animate3d_skeleton " + std::to_string(kSkeletonFormatVersion) + "\n";
  out += "joints " + std::to_string(skeleton.joints.size()) + "\n";
  out += "# index name parent x y z radius\n";
  for (std::size_t i = 0; i < skeleton.joints.size(); ++i) {
    const Joint& joint = skeleton.joints[i];
    out += "joint " + std::to_string(i) + " " + joint.name + " " + std::to_string(joint.parent);
    for (int axis = 0; axis < 3; ++axis) {
      out += ' ';
      append_number(out, joint.position[axis]);
    }
    out += ' ';
    append_number(out, joint.radius);
    out += '\n';
  }
  out += "cut_bones " + std::to_string(skeleton.cut_bones.size()) + "\n";
  for (const auto& [a, b] : skeleton.cut_bones)
    out += "cut " + std::to_string(a) + " " + std::to_string(b) + "\n";
  out += "end\n";
  return out;
}

Skeleton parse_skeleton(std::string text, const std::filesystem::path& file) {
  TextLineReader reader(std::move(text), file);
  reader.read_header({"animate3d_skeleton", "an Animate3D skeleton", "animate3d_skeleton VERSION",
                      "skeleton format version", kSkeletonFormatVersion});

  const long joint_count = reader.next_count("joints", "joint count");
  if (joint_count < 0 || joint_count > 100000)
    reader.fail("joint count " + std::to_string(joint_count) + " is out of range");

  Skeleton skeleton;
  std::unordered_set<std::string> names;
  for (long i = 0; i < joint_count; ++i) {
    reader.next_row("joint", 8, "a joint", i);
    Joint joint;
    joint.name = reader.token(2);
    if (!is_valid_joint_name(joint.name))
      reader.fail("joint name '" + joint.name + "' must be 1-64 letters, digits, '_', '.' or '-'");
    if (!names.insert(joint.name).second)
      reader.fail("joint name '" + joint.name + "' is used twice");
    const long parent = reader.integer(3, "parent");
    if (parent < -1 || parent >= i)
      reader.fail("parent " + std::to_string(parent) + " of joint " + std::to_string(i) +
                  " must be -1 or an earlier joint");
    joint.parent = int(parent);
    for (int axis = 0; axis < 3; ++axis)
      joint.position[axis] = reader.number(4 + std::size_t(axis), "position");
    joint.radius = reader.number(7, "radius");
    if (joint.radius < 0.0) reader.fail("radius must not be negative");
    skeleton.joints.push_back(joint);
  }

  const long cut_count = reader.next_count("cut_bones", "cut bone count");
  if (cut_count < 0 || cut_count > 100000) reader.fail("cut bone count is out of range");
  for (long i = 0; i < cut_count; ++i) {
    reader.next_record("cut");
    reader.expect_fields(3, "a cut bone");
    const long a = reader.integer(1, "joint"), b = reader.integer(2, "joint");
    if (a < 0 || b < 0 || a >= joint_count || b >= joint_count || a == b) {
      reader.fail("cut bone " + std::to_string(a) + "-" + std::to_string(b) +
                  " must join two different joints");
    }
    skeleton.cut_bones.emplace_back(int(a), int(b));
  }
  reader.expect_end();
  return skeleton;
}

void write_skeleton(const std::filesystem::path& file, const Skeleton& skeleton) {
  write_file_atomically(file, format_skeleton(skeleton));
}

Skeleton read_skeleton(const std::filesystem::path& file) {
  return parse_skeleton(read_text_file(file), file);
}

}  // namespace a3d
