// The whole skeleton pipeline as one job: a mesh in, a control skeleton out, and every
// stage's output kept for the viewport and for tests.
//
//   1 voxelize     clean-up, parts, body / accessories / props, the body's solid in its own
//                  frame, holes capped, one piece (body_solid.h, part_roles.h)
//   2 distance     exact Euclidean distance transform
//   3 thin         one-voxel-thick curve skeleton
//   4 prune        thesis pruning, tunnels, spurs              (prune.h)
//   5 joints       smoothing, chord-to-point distance, radius  (joints.h)
//   6 hierarchy    root, parents, names, loops cut             (skeleton.h)
//   7 fingers      each hand found by the labels voxelized again on a finer grid, its
//                  finger chains grafted where the fingers are apart (fingers.h)
//   8 weights      skin weights through the solid's interior, accessories taking the body's
//                  from its surface under them, props rigid
//                  (skin_weights.h), handed back per file vertex
//
// RigJob::Validate says what is wrong with the inputs; Run reports progress, each stage in its
// own range (kRigStageStart), and throws Cancelled within 100 ms of the cancel being set; a
// cancel is honoured by the stage it arrives in. Progress may be reported from worker threads
// (the skin weights'). The results are the same for any thread count (RigParams::threads).
#pragma once

#include "engine/error.h"
#include "engine/raw_mesh.h"
#include "skeleton/body_solid.h"
#include "skeleton/curve_graph.h"
#include "skeleton/fingers.h"
#include "skeleton/joints.h"
#include "skeleton/prune.h"
#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"
#include "skeleton/voxel_skeleton.h"

#include <array>
#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

namespace a3d {

// A closed range of whole numbers (or of reals): what a parameter may be, for its check, its
// command-line help and the control that offers it.
struct IntRange {
  int min = 0, max = 0;
  constexpr bool contains(int value) const { return value >= min && value <= max; }
};
struct RealRange {
  double min = 0.0, max = 0.0;
  constexpr bool contains(double value) const { return value >= min && value <= max; }
};
// "0.05 to 0.95", "0 to 100": for messages and help.
std::string range_text(const IntRange& range);
std::string range_text(const RealRange& range);

// RigParams::resolution when given (0 asks for the automatic grid, kMinResolution to
// kMaxResolution from the body's thickness).
constexpr IntRange kResolutionRange{16, 512};
// The window's slider offers the part of that range worth dragging through: coarser grids lose
// limbs, finer ones take seconds; the command line takes the whole range.
constexpr IntRange kResolutionSliderRange{32, 384};
constexpr RealRange kVoxelsPerRadiusRange{1.0, 64.0};  // voxels_per_radius and the weights'
// The parameters the window offers as sliders: each range is what RigJob::Validate accepts,
// what `animate3d help rig` prints and what the slider spans.
constexpr RealRange kThresholdRange{0.05, 0.95};     // RigParams::threshold
constexpr RealRange kSpurLengthRange{0.0, 8.0};      // RigParams::spur_length, x radius
constexpr RealRange kMinLimbVolumeRange{0.0, 0.05};  // RigParams::min_limb_volume, of the body
constexpr RealRange kWeightFalloffRange{0.5, 16.0};  // SkinWeightsParams::falloff
constexpr IntRange kWeightSmoothingRange{0, 100};    // SkinWeightsParams::smoothing rounds

// RigParams::fingers when not given: `--fingers auto`.
constexpr FingerMode kDefaultFingerMode = FingerMode::kAuto;

struct RigParams {
  int resolution = 0;  // voxels along the body's longest extent; 0: from its thickness
  double voxels_per_radius = kVoxelsPerRadius;  // the automatic grid: voxels per limb radius
  // The skin weights' automatic grid: finer, so limbs that touch (an elephant's front legs)
  // stay apart for the paths through the inside.
  double weights_voxels_per_radius = kWeightsVoxelsPerRadius;
  double threshold = 0.5;    // joint threshold on normalised chord-to-point distance (0.4-0.6)
  double spur_length = 1.5;  // spurs shorter than this times the junction radius go
  double min_limb_volume = 0.0025;  // end branches standing for less of the body's volume go
  double blunt_limb_volume = 0.01;  // solid no branch's balls reach, restored as a limb above this
  double loop_length =
      8.0;  // without a known genus: loops shorter than this times their radius are tunnels
  bool radius_cue = true;    // knees and elbows at narrowings of straight limbs
  double radius_dip = 0.15;  // how much narrower, as a fraction
  bool skin_weights = true;  // stage 7; off leaves RigResult::weights empty
  SkinWeightsParams weights;
  double weld_tolerance = kDefaultWeldTolerance;  // of the diagonal (engine/mesh_cleanup.h)
  double accessory_volume = 0.005;  // body parts under this share of the body are accessories
  double max_bone_length = 0.19;    // of the body's longest extent: longer bones are split
  double max_bone_radii = 14.0;     // and bones longer than this many times their radius
  int min_joints = 12;          // a figure (four limb tips or more) gets at least this many joints
  int max_joints = 60;          // and no skeleton more (limit_joint_count)
  std::vector<int> body_parts;  // the user's body parts (`rig --body`); empty: automatic
  FingerMode fingers = kDefaultFingerMode;  // `--fingers`: hands refined for fingers, or not
  // The mesh's up direction, for the labels that find the hands; zero: guess_up_axis's.
  glm::dvec3 up{0.0};
  unsigned threads = 0;  // for every stage's thread team; 0: one per hardware thread
};
constexpr unsigned kMaxRigThreads = 256;  // RigJob::Validate refuses more

enum class RigStage {
  kVoxelize,
  kDistance,
  kThin,
  kPrune,
  kJoints,
  kHierarchy,
  kFingers,
  kWeights
};
constexpr int kRigStageCount = 8;
const char* rig_stage_name(RigStage stage);  // "voxelize", "distance_transform", ...

// Where each stage reports within RigJob::Run's progress: stage s from kRigStageStart[s] to
// kRigStageStart[s + 1], equal shares.
constexpr std::array<float, kRigStageCount + 1> kRigStageStart = [] {
  std::array<float, kRigStageCount + 1> start{};
  for (int s = 0; s <= kRigStageCount; ++s) start[std::size_t(s)] = float(s) / kRigStageCount;
  return start;
}();

// The stage an overall fraction of Run's progress falls in, and how far that stage is (0-1);
// a stage's end is the next one's start.
struct RigStageFraction {
  RigStage stage = RigStage::kVoxelize;
  float fraction = 0.0f;
};
RigStageFraction rig_stage_at(float overall);

struct RigResult {
  BodySolid body;             // the clean mesh, its parts and their roles, the body's solid
  SolidVoxels weights_solid;  // the weights' own solid; empty when they used body.solid
  VoxelGrid grid;             // body.solid.grid
  CurveSkeleton thinned;
  CurveSkeleton pruned;
  BranchedRegionStats branched_regions;
  int spurs_removed = 0;
  int limbs_restored = 0;
  int loops_closed = 0;
  BranchGraph branches;  // of the pruned skeleton
  JointGraph joint_graph;
  Skeleton skeleton;
  int joints_moved_inside = 0;  // joints the surface did not enclose, moved along their bone
  FingerReport fingers;         // the hands refined and the finger chains grafted
  SkinWeights weights;          // per vertex of the input mesh
  SkinWeightsReport weights_report;
  // Per part: the joint moving a prop, or carrying most of an accessory's weights; -1 for body.
  std::vector<int> part_joints;
  std::array<double, kRigStageCount> stage_ms{};
  // What the weights were bound through (and are computed again through after an edit).
  const SolidVoxels& binding_solid() const {
    return weights_solid.inside.empty() ? body.solid : weights_solid;
  }
  double total_ms = 0.0;
};

// The input cannot be rigged (it encloses no volume at this resolution, say).
class RigError : public Error {
 public:
  explicit RigError(const std::string& what) : Error(ErrorKind::kBadInput, what) {}
};

// Stage 1 as the skin weights see it: the body, at the weights' grid (the parameters it reads:
// resolution, weights_voxels_per_radius, weld tolerance, accessory volume, body parts,
// threads). What the weights need to be computed again for a rig read from files, which keeps
// no solid.
BodySolid voxelize_for_rig(const RawMesh& mesh, const RigParams& params,
                           const Progress& progress = {});

// Stage 7 alone: smooth weights for the body's vertices through its solid, every accessory
// taking the weights of the body's surface nearest it (transfer_skin_weights; rigid, as a prop,
// when there is no body surface), every prop moved by one joint (per part in `part_joints`,
// with each accessory's strongest joint; -1 for body parts), handed back per vertex of the
// input mesh (a vertex the file splits in two gets one set of weights; one no
// face uses follows the nearest bone). `body` must come from that mesh.
// `solid` is what the weights' paths run through: body.solid, or the body voxelized again.
SkinWeights bind_skin(const RawMesh& mesh, const BodySolid& body, const SolidVoxels& solid,
                      const Skeleton& skeleton, const SkinWeightsParams& params,
                      const Progress& progress = {}, SkinWeightsReport* report = nullptr,
                      std::vector<int>* part_joints = nullptr);

// Stage 7 on `result` as it stands: after the skeleton was changed (conformed to an engine
// template, rig_template.h), the weights are computed for its joints through the rig's own
// body, voxelized again at the weights' grid where that differs (kept in weights_solid).
void bind_rig_weights(const RawMesh& mesh, const RigParams& params, RigResult& result,
                      const Progress& progress = {});

struct RigJob {
  const RawMesh* mesh = nullptr;
  RigParams params;

  // Empty when the job can run, else what is wrong, in words for the user.
  std::string Validate() const;
  // Throws a3d::Error (bad input) when Validate() fails, RigError when the mesh turns out to
  // hold nothing to rig, and Cancelled.
  RigResult Run(const Progress& progress = {}) const;
};

}  // namespace a3d
