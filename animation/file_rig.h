// The rig a scene file brings, taken as it is instead of rigging (`--file-rig`, the Pipeline
// panel's "Use the file's rig"): the artist's skeleton, skin and clips, or ours from an
// earlier export.
//
// Joints: the file's skeleton (FileSkeleton, engine/mesh_io.h: the bone nodes, the nodes
// between them, the bone tails), in the file's order, at their rest positions, each with its
// node's global rest rotation as Skeleton::rest_rotations, so that an export writes the file's
// own bone frames back. Names are the file's, with any character outside A-Z a-z 0-9 _ . - :
// turned into `_`, cut to 64, and a repeated name given `_2`, `_3`, ... (what the .skel and
// .a3d formats accept). A weighted joint with no child (a leaf bone: glTF files seldom write
// tails) gets one, `NAME_end`, as far beyond it along its parent's bone as that bone is long
// (for a root leaf: along its rest frame's +Y by a tenth of the skeleton's extent, at least
// 1e-3), because a joint moves the bones to its children and needs one to carry weight.
// Reading such a rig's export again gives the tail as a node of its own, so the joints stay
// the same.
//
// Weights: the file's skin (FileSkeleton::weights), the kMaxInfluences largest per vertex kept
// and normalised again (a vertex with more is counted in a warning).
//
// Clips: each of the file's animations (SceneMotion, read by read_scene_motion from the same
// file) as a Clip on these joints, with no retargeting: a key at every sampled frame (linear,
// frame 1 the animation's time 0, at its rate), so the clip poses the skeleton exactly as the
// file's node animation does at those frames. With G_j the joint's global transform in the
// file (at rest and at the frame), its skinning transform is S_j = G_j(frame) G_j(rest)^-1 and
// its key is the local part S_parent^-1 S_j = T(p_j + t_j) R_j Sc_j T(-p_j) (animation/pose.h).
// Joints are matched to the motion's by the file's names; one the motion lacks (a tail we added)
// follows its parent. A joint that never leaves its rest gets no track.
#pragma once

#include "animation/clip.h"
#include "engine/error.h"
#include "engine/mesh_io.h"
#include "engine/scene_import.h"
#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace a3d {

struct FileClip {
  std::string name;  // the animation's name as the file spells it ("animation N" when empty)
  Clip clip;
};

struct FileRig {
  Skeleton skeleton;
  SkinWeights weights;          // one per vertex of the file's mesh
  std::vector<FileClip> clips;  // the file's animations, in its order
  std::vector<std::string> warnings;
};

// The file cannot give a rig of its own: no bones, or vertices no bone weighs.
class FileRigError : public Error {
 public:
  explicit FileRigError(const std::string& what) : Error(ErrorKind::kBadInput, what) {}
};

// The joint names a file's rig gives the file's node names (above): valid and unique.
std::vector<std::string> file_joint_names(const std::vector<std::string>& file_names);

// `skeleton` and `vertex_count` from read_scene (ImportedScene::skeleton and its mesh's
// vertex count), `motion` from read_scene_motion of the same file; `file` names it in messages.
// Throws FileRigError "FILE: problem" when the file has no bones, or when some vertices carry no
// weight (a mesh without bones that hangs from no joint).
FileRig file_rig_from_scene(const FileSkeleton& skeleton, std::size_t vertex_count,
                            const SceneMotion& motion, const std::filesystem::path& file);

}  // namespace a3d
