// Biovision BVH motion capture, read and written as plain data (docs/formats.md, "BVH").
//
// A BvhMotion is the file as it stands: the joints of every hierarchy (ROOT) in file order,
// parents first, each End Site a joint of its own flagged end_site (named after its parent
// plus "_end", no channels, no children), and the MOTION numbers frame after frame, each
// frame's channels in file order. parse_bvh is strict: anything it cannot read for certain
// is a BvhError naming the file and line.
//
// Conventions (Blender's importer reads files the same way):
//   - a joint's local translation is its OFFSET, except that each position channel it has
//     replaces that axis of the OFFSET (the channel is where the joint sits in its parent's
//     frame, not a shift from the OFFSET);
//   - its local rotation is the product of its rotation channels in file order, angles in
//     degrees, counter-clockwise about the joint's own (turned) axes: for CHANNELS 3 Zrotation
//     Xrotation Yrotation, R = Rz * Rx * Ry and v' = R v (the first channel turns last);
//   - global: rotation = parent's rotation * R, position = parent's position + parent's
//     rotation * local translation; a root's parent is the identity.
// Frames are numbered from 0 (the first line after "Frame Time:").
#pragma once

#include "engine/text_file.h"

#include <filesystem>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace a3d {

struct Clip;
struct Skeleton;

// A BVH file that cannot be read; what() is "file:line: problem".
class BvhError : public TextFileError {
 public:
  using TextFileError::TextFileError;
};

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };
const char* bvh_channel_name(BvhChannel channel);  // "Xposition", ... as files spell them

struct BvhJoint {
  std::string name;
  int parent = -1;  // index into BvhMotion::joints; -1 for a ROOT
  glm::dvec3 offset{0.0};
  std::vector<BvhChannel> channels;  // file order; empty for an End Site
  bool end_site = false;
  int first_channel = 0;  // where its channels start within a frame's numbers
};

struct BvhMotion {
  std::vector<BvhJoint> joints;  // file order, parents before children
  double frame_time = 1.0 / 30.0;
  int frame_count = 0;
  int declared_frames = -1;    // "Frames:" when the file holds more frames than it says; else -1
  std::vector<double> values;  // frame_count * channel_count(), frame after frame

  int channel_count() const;
  // The channel_count() numbers of frame `index` (0 to frame_count - 1), unchecked.
  const double* frame(int index) const {
    return values.data() + std::size_t(index) * std::size_t(channel_count());
  }
  int find(const std::string& name) const;  // -1 when absent
  // Empty when consistent (parents before children, channel offsets, value count, a frame
  // time above 0), else what is wrong.
  std::string validate() const;
};

BvhMotion parse_bvh(std::string_view text, const std::filesystem::path& file);
BvhMotion read_bvh(const std::filesystem::path& file);

// Per joint at one frame, in the file's coordinates.
struct BvhTransform {
  glm::dvec3 position{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
};

// Relative to the parent, by the conventions above. Throws a3d::Error (internal) for a frame
// outside 0 .. frame_count - 1.
std::vector<BvhTransform> bvh_local_transforms(const BvhMotion& motion, int frame);
std::vector<BvhTransform> bvh_global_transforms(const BvhMotion& motion, int frame);
std::vector<glm::dvec3> bvh_joint_positions(const BvhMotion& motion, int frame);

// Our skeleton posed by `clip` as a BVH, one frame per clip frame (first to last), frame time
// 1 / frame rate. A root has 6 channels (Xposition Yposition Zposition Zrotation Xrotation
// Yrotation) and OFFSET 0 0 0, its position channels holding where it stands; other joints
// have 3 rotation channels (Zrotation Xrotation Yrotation) and OFFSET their rest position
// minus their parent's, or 6 like a root where the clip moves them or scales a joint above
// them. Each end joint gets an End Site half its bone long, along the bone. Reading the file
// back and posing it gives the joints where evaluate_pose and posed_joint_positions put them
// (bvh_joint_positions of BVH joint i = posed position of skeleton joint `skeleton_joint[i]`;
// -1 for an End Site). Throws a3d::Error (bad input) for a clip that does not validate.
BvhMotion bvh_from_clip(const Skeleton& skeleton, const Clip& clip,
                        std::vector<int>* skeleton_joint = nullptr);

// The text of a BVH file (tabs for indentation, "\n" line ends, numbers that read back bit
// for bit); throws a3d::Error (bad input) when motion.validate() is not empty.
std::string format_bvh(const BvhMotion& motion);
// Atomic, like every save (write_file_atomically).
void write_bvh(const std::filesystem::path& file, const BvhMotion& motion);

}  // namespace a3d
