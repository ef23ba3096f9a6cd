#include "skeleton/skeleton_io.h"

#include "engine/file_io.h"

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <unordered_set>

namespace a3d {

std::string format_skeleton(const Skeleton& skeleton, const JointLabels* labels) {
  const std::size_t n = skeleton.joints.size();
  const bool rests = skeleton.rest_rotations.size() == n && n > 0;
  if (labels && labels->labels.size() != n) labels = nullptr;
  std::string out =
      "# Animate3D skeleton: joints with parents before children, positions in mesh units\n";
  out += "animate3d_skeleton " + std::to_string(rests || labels ? 2 : 1) + "\n";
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
  if (rests || labels) {
    out += "rest_rotations " + std::to_string(rests ? n : 0) + "\n";
    if (rests) out += "# index w x y z: the bone's rest frame in the mesh's frame\n";
    for (std::size_t i = 0; rests && i < n; ++i) {
      const glm::dquat& q = skeleton.rest_rotations[i];
      out += "rest " + std::to_string(i);
      for (double v : {q.w, q.x, q.y, q.z}) {
        out += ' ';
        append_number(out, v);
      }
      out += '\n';
    }
    out += "labels " + std::to_string(labels ? n : 0) + "\n";
    if (labels) {
      out += "plan " + std::string(body_plan_name(labels->plan)) + " ";
      append_number(out, labels->confidence);
      out += "\nfacing";
      for (const glm::dvec3* v : {&labels->forward, &labels->left})
        for (int axis = 0; axis < 3; ++axis) {
          out += ' ';
          append_number(out, (*v)[axis]);
        }
      out += " " + (labels->facing_from.empty() ? std::string("-") : labels->facing_from) + "\n";
      out += "# index label side segment tip leg extra_of\n";
      auto at = [n](const auto& values, std::size_t i, long fallback) {
        return values.size() == n ? long(values[i]) : fallback;
      };
      for (std::size_t i = 0; i < n; ++i) {
        out += "label " + std::to_string(i) + " " + joint_label_name(labels->labels[i]) + " " +
               body_side_name(labels->sides.size() == n ? labels->sides[i] : BodySide::kCenter) +
               " " + std::to_string(at(labels->segments, i, 0)) + " " +
               std::to_string(at(labels->tips, i, 0)) + " " +
               std::to_string(at(labels->legs, i, 0)) + " " +
               std::to_string(at(labels->extra_of, i, -1)) + "\n";
      }
    }
  }
  out += "cut_bones " + std::to_string(skeleton.cut_bones.size()) + "\n";
  for (const auto& [a, b] : skeleton.cut_bones)
    out += "cut " + std::to_string(a) + " " + std::to_string(b) + "\n";
  out += "end\n";
  return out;
}

Skeleton parse_skeleton(std::string text, const std::filesystem::path& file,
                        std::optional<JointLabels>* labels_out) {
  if (labels_out) labels_out->reset();
  TextLineReader reader(std::move(text), file);
  const long version = reader.read_header({"animate3d_skeleton", "an Animate3D skeleton",
                                           "animate3d_skeleton VERSION", "skeleton format version",
                                           kSkeletonFormatVersion});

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

  if (version >= 2) {
    const long rest_count = reader.next_count("rest_rotations", "rest rotation count");
    if (rest_count != 0 && rest_count != joint_count)
      reader.fail("rest rotation count must be 0 or the joint count, " +
                  std::to_string(joint_count));
    for (long i = 0; i < rest_count; ++i) {
      reader.next_row("rest", 6, "a rest rotation", i);
      glm::dquat q(reader.number(2, "w"), reader.number(3, "x"), reader.number(4, "y"),
                   reader.number(5, "z"));
      const double length = glm::length(q);
      if (std::abs(length - 1.0) > 1e-6) reader.fail("a rest rotation must be a unit quaternion");
      skeleton.rest_rotations.push_back(q / length);
    }
    const long label_count = reader.next_count("labels", "label count");
    if (label_count != 0 && label_count != joint_count)
      reader.fail("label count must be 0 or the joint count, " + std::to_string(joint_count));
    if (label_count > 0) {
      JointLabels labels;
      labels.reset(std::size_t(joint_count));
      reader.next_record("plan");
      reader.expect_fields(3, "the plan");
      const std::optional<BodyPlan> plan = parse_body_plan(reader.token(1));
      if (!plan) reader.fail("unknown body plan '" + reader.token(1) + "'");
      labels.plan = *plan;
      labels.confidence = reader.number(2, "confidence");
      if (labels.confidence < 0.0 || labels.confidence > 1.0)
        reader.fail("confidence must lie between 0 and 1");
      reader.next_record("facing");
      reader.expect_fields(8, "the facing");
      for (int axis = 0; axis < 3; ++axis) {
        labels.forward[axis] = reader.number(1 + std::size_t(axis), "forward");
        labels.left[axis] = reader.number(4 + std::size_t(axis), "left");
      }
      if (reader.token(7) != "-") labels.facing_from = reader.token(7);
      for (long i = 0; i < label_count; ++i) {
        reader.next_row("label", 8, "a joint's label", i);
        const std::size_t j = std::size_t(i);
        const std::optional<JointLabel> label = parse_joint_label(reader.token(2));
        if (!label) reader.fail("unknown joint label '" + reader.token(2) + "'");
        const std::optional<BodySide> side = parse_body_side(reader.token(3));
        if (!side) reader.fail("unknown body side '" + reader.token(3) + "'");
        labels.labels[j] = *label;
        labels.sides[j] = *side;
        const long segment = reader.integer(4, "segment"), tip = reader.integer(5, "tip");
        const long leg = reader.integer(6, "leg"), extra_of = reader.integer(7, "extra_of");
        if (segment < 0 || segment > 3) reader.fail("segment must be 0 to 3");
        if (tip != 0 && tip != 1) reader.fail("tip must be 0 or 1");
        if (leg < 0 || leg > joint_count) reader.fail("leg number is out of range");
        if (extra_of < -1 || extra_of >= joint_count) reader.fail("extra_of must be -1 or a joint");
        labels.segments[j] = int(segment);
        labels.tips[j] = char(tip);
        labels.legs[j] = int(leg);
        labels.extra_of[j] = int(extra_of);
      }
      if (labels_out) *labels_out = std::move(labels);
    }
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

void write_skeleton(const std::filesystem::path& file, const Skeleton& skeleton,
                    const JointLabels* labels) {
  write_file_atomically(file, format_skeleton(skeleton, labels));
}

Skeleton read_skeleton(const std::filesystem::path& file, std::optional<JointLabels>* labels) {
  return parse_skeleton(read_text_file(file), file, labels);
}

}  // namespace a3d
