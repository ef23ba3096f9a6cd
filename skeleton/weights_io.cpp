#include "skeleton/weights_io.h"

#include "engine/file_io.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace a3d {

std::string format_skin_weights(const SkinWeights& weights, const Skeleton& skeleton) {
  // The joints the weights use, in skeleton order, numbered for this file.
  std::vector<int> file_index(skeleton.joints.size(), -1);
  std::vector<int> used;
  for (const VertexInfluences& v : weights.vertices)
    for (int k = 0; k < v.count(); ++k) file_index[std::size_t(v.joint[std::size_t(k)])] = 0;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    if (file_index[j] == 0) {
      file_index[j] = int(used.size());
      used.push_back(int(j));
    }
  std::string out =
      "# Animate3D skin weights: per vertex up to 4 joints and weights that sum to 1\n";
  out += "animate3d_weights " + std::to_string(kWeightsFormatVersion) + "\n";
  out += "vertices " + std::to_string(weights.vertices.size()) + "\n";
  out += "joints " + std::to_string(used.size()) + "\n";
  for (std::size_t i = 0; i < used.size(); ++i)
    out += "joint " + std::to_string(i) + " " + skeleton.joints[std::size_t(used[i])].name + "\n";
  out += "# w vertex count joint weight [joint weight ...], joints numbered as above\n";
  // About 60 bytes a vertex; each record appended in place, no string made per vertex.
  out.reserve(out.size() + 64 * weights.vertices.size() + 8);
  for (std::size_t v = 0; v < weights.vertices.size(); ++v) {
    const VertexInfluences& vi = weights.vertices[v];
    out += "w ";
    append_number(out, long(v));
    out += ' ';
    append_number(out, vi.count());
    for (int k = 0; k < vi.count(); ++k) {
      out += ' ';
      append_number(out, long(file_index[std::size_t(vi.joint[std::size_t(k)])]));
      out += ' ';
      append_number(out, vi.weight[std::size_t(k)]);
    }
    out += '\n';
  }
  out += "end\n";
  return out;
}

SkinWeights parse_skin_weights(std::string text, const std::filesystem::path& file,
                               const Skeleton& skeleton) {
  // The shortest weight record, "w 0 1 0 1\n", takes 10 bytes: a vertex count the file cannot
  // hold must not reserve gigabytes (a 70-byte file claiming 99999999 vertices asked for 3 GB).
  const std::size_t plausible_vertices = text.size() / 10 + 1;
  TextLineReader reader(std::move(text), file);
  reader.read_header({"animate3d_weights", "Animate3D skin weights", "animate3d_weights VERSION",
                      "weights format version", kWeightsFormatVersion});

  const long vertex_count = reader.next_count("vertices", "vertex count");
  if (vertex_count < 0 || vertex_count > 100000000) reader.fail("vertex count is out of range");

  const long joint_count = reader.next_count("joints", "joint count");
  if (joint_count < 0 || joint_count > long(skeleton.joints.size()))
    reader.fail("joint count " + std::to_string(joint_count) +
                " is out of range (the skeleton has " + std::to_string(skeleton.joints.size()) +
                " joints)");
  std::unordered_map<std::string, int> by_name;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    by_name.emplace(skeleton.joints[j].name, int(j));
  const std::vector<int> children = skeleton.child_counts();
  std::vector<int> skeleton_joint;
  for (long i = 0; i < joint_count; ++i) {
    reader.next_row("joint", 3, "a joint", i);
    const auto found = by_name.find(reader.token(2));
    if (found == by_name.end())
      reader.fail("joint '" + reader.token(2) + "' is not in the skeleton");
    if (children[std::size_t(found->second)] == 0)
      reader.fail("joint '" + reader.token(2) +
                  "' has no bone to move (no children in the skeleton)");
    skeleton_joint.push_back(found->second);
  }

  SkinWeights weights;
  weights.vertices.reserve(std::min(std::size_t(vertex_count), plausible_vertices));
  for (long v = 0; v < vertex_count; ++v) {
    reader.next_record("w");
    if (reader.size() < 3) reader.fail("a weight record needs a vertex and a count");
    if (reader.integer(1, "vertex") != v)
      reader.fail("vertex " + reader.token(1) + " is out of order (expected " + std::to_string(v) +
                  ")");
    const long count = reader.integer(2, "influence count");
    if (count < 1 || count > kMaxInfluences)
      reader.fail("a vertex needs 1 to " + std::to_string(kMaxInfluences) + " influences, not " +
                  std::to_string(count));
    reader.expect_fields(3 + 2 * std::size_t(count), "this weight record");
    VertexInfluences& vi = weights.vertices.emplace_back();
    double sum = 0.0;
    for (long k = 0; k < count; ++k) {
      const long joint = reader.integer(3 + 2 * std::size_t(k), "joint");
      if (joint < 0 || joint >= joint_count)
        reader.fail("joint " + std::to_string(joint) + " is not in the joint table");
      const double weight = reader.number(4 + 2 * std::size_t(k), "weight");
      if (!(weight >= 0.0 && weight <= 1.0)) reader.fail("a weight must lie in [0, 1]");
      for (long other = 0; other < k; ++other)
        if (vi.joint[std::size_t(other)] == skeleton_joint[std::size_t(joint)])
          reader.fail("joint " + std::to_string(joint) + " is listed twice");
      vi.joint[std::size_t(k)] = skeleton_joint[std::size_t(joint)];
      vi.weight[std::size_t(k)] = float(weight);
      sum += weight;
    }
    if (std::abs(sum - 1.0) > 1e-5)
      reader.fail("the weights sum to " + std::to_string(sum) + ", not 1");
  }
  reader.expect_end();
  return weights;
}

void write_skin_weights(const std::filesystem::path& file, const SkinWeights& weights,
                        const Skeleton& skeleton) {
  write_file_atomically(file, format_skin_weights(weights, skeleton));
}

SkinWeights read_skin_weights(const std::filesystem::path& file, const Skeleton& skeleton) {
  return parse_skin_weights(read_text_file(file), file, skeleton);
}

}  // namespace a3d
