// Which parts of a model are the character's body, and which are accessories or props.
//
// Production characters come in pieces (engine/mesh_parts.h): a body, often itself several
// closed or open meshes (a robot's limbs, a shirt and trousers over a torso), plus eyes, teeth,
// buttons and hair cards, and props such as a spear, a shield or the base the figure stands on.
// Only the body gets joints. An accessory takes the skin weights of the body surface it lies on
// (skin_weights.h: a strap bends with the chest and shoulder under it); a prop is bound rigidly
// to the one joint that holds it, and find_part_collisions says what it cuts into at rest (a
// sword's grip through the fist holding it). The rule, in three steps (docs/algorithm.md, "Body,
// accessories and props"):
//
//   measure_part_shapes   each part's area, capped volume, radius (2 volume / area), principal
//                         extents and kind: a card (encloses no volume: its holes' caps would
//                         be most of its surface, so a hair card, eyelash strip or cape), a
//                         stick, a plate or a blob
//   find_part_contacts    which parts overlap, touch or come within a gap of each other, on a
//                         coarse grid laid over the whole model, and where
//   assign_part_roles     - a stick that is held (touched along its middle, or by a part more
//                           than three times as thick) and a plate with all the rest on one side
//                           of it (a display base, a shield) are props;
//                         - the other solid parts join through contacts whose gap is under the
//                           thinner part's radius (a robot's elbow), and the heaviest group is
//                           the body;
//                         - in the body, parts under `accessory_volume` of its volume are
//                           accessories unless they link larger parts (a vertebra between
//                           pelvis and chest stays);
//                         - cards are accessories, other groups accessories when small and
//                           props when not.
// The user can name the body instead (`animate3d rig --body`).
#pragma once

#include "engine/mesh_parts.h"
#include "engine/progress.h"
#include "engine/raw_mesh.h"
#include "skeleton/shape_frame.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <utility>
#include <vector>

namespace a3d {

enum class PartShapeKind { kCard, kStick, kPlate, kBlob };
const char* part_shape_name(PartShapeKind kind);  // "card", "stick", "plate", "blob"

struct PartShape {
  double area = 0.0;
  double volume = 0.0;     // enclosed by the part with its holes capped; 0 for a card
  double cap_area = 0.0;   // what capping its holes adds
  double radius = 0.0;     // 2 volume / area: a cylinder's radius, a box's inscribed ball's
  ShapeFrame frame;        // the part's own (shape_frame.h)
  glm::dvec3 centre{0.0};  // the middle of its box along the axes
  glm::dmat3 axes{1.0};    // principal axes, columns, largest extent first
  glm::dvec3 extent{0.0};  // along the axes, descending
  PartShapeKind kind = PartShapeKind::kBlob;
};

// `threads` as for ThreadTeam (0: one per hardware thread), here and below.
std::vector<PartShape> measure_part_shapes(const RawMesh& mesh, const MeshParts& parts,
                                           unsigned threads = 0);

struct PartContact {
  int a = -1, b = -1;  // a < b
  double gap = 0.0;    // in mesh units; 0 where they overlap or touch at the grid's resolution
};

struct PartContacts {
  std::vector<PartContact> pairs;               // sorted by (a, b)
  std::vector<std::vector<glm::dvec3>> points;  // per part: where it meets another solid part
  double voxel_size = 0.0;                      // of the grid the contacts were found on
};

// Parts are laid on one grid in the frame of the whole model, `resolution` voxels along its
// longest side: the solid of each part that is not a card and the voxels every part's surface
// passes through. Two parts are in contact where their voxels overlap or neighbour, or where
// they come within `max_gap` (mesh units) of each other through empty voxels.
PartContacts find_part_contacts(const RawMesh& mesh, const MeshParts& parts,
                                const std::vector<PartShape>& shapes, int resolution,
                                double max_gap, const Progress& progress = {},
                                unsigned threads = 0);

enum class PartRole { kBody, kAccessory, kProp };
const char* part_role_name(PartRole role);  // "body", "accessory", "prop"

struct PartRoleParams {
  double accessory_volume = 0.005;  // body parts under this share of the body's volume
  std::vector<int> body;            // the user's choice of body parts; empty: automatic
};

struct PartRoles {
  std::vector<PartRole> roles;       // per part
  std::vector<std::string> reasons;  // per part, in words for the user
  int body_parts() const;
};

// Throws a3d::Error (usage) when `params.body` names a part that does not exist. A mesh of
// no parts (every face lost to the clean-up) gets no roles.
PartRoles assign_part_roles(const RawMesh& mesh, const MeshParts& parts,
                            const std::vector<PartShape>& shapes, const PartContacts& contacts,
                            const PartRoleParams& params);

// The parts that part `part` collides with where it stands, ascending: those whose surface its
// own crosses (triangles_cross, engine/mesh_queries.h, on a bounding-box tree of the others'
// triangles), and those it lies wholly inside or that lie wholly inside it (a closed part's
// winding number at a corner of the other). What a prop held in a hand penetrates in the rest
// pose, for `animate3d rig --json` ("props"). Throws a3d::Error (usage) for no such part.
std::vector<int> find_part_collisions(const RawMesh& mesh, const MeshParts& parts, int part);

// All three steps on a clean mesh (engine/mesh_cleanup.h), contacts on a grid of
// `contact_resolution` (skipped for a model of one part, which is the body).
struct ModelParts {
  MeshParts parts;
  std::vector<PartShape> shapes;
  PartRoles roles;
};
constexpr int kContactResolution = 64;
ModelParts find_model_parts(const RawMesh& clean, const PartRoleParams& params,
                            int contact_resolution = kContactResolution,
                            const Progress& progress = {}, unsigned threads = 0);

}  // namespace a3d
