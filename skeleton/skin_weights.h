// Skin weights: how strongly each joint moves each vertex (pipeline stage 7).
//
// A joint moves the bones from it to its children, so the joints with children are the
// influences. compute_skin_weights measures, for every vertex, the geodesic distance through
// the solid's interior (26-connected voxel paths of 1, sqrt 2 and sqrt 3 voxels) from the
// vertex to each influence's bones:
//   1 one Dijkstra from all bones at once gives every voxel its nearest distance d1;
//   2 one Dijkstra per influence, stopped where its distance passes
//     cutoff = cutoff_factor * d1 + 2 voxels (beyond it the weight would be under a percent),
//     keeps each voxel's nearest few influences;
//   3 a vertex takes the inside voxels around it (distance + the step to the voxel), so a
//     bone it can only reach by leaving the body (the other leg) has no path at all;
//   4 weight ~ (d1 / d)^falloff times the path's locality (1 up to 1.5 times the straight line
//     to the influence's bones plus a voxel, fading to 0 at twice it plus two voxels, where the
//     straight way leaves the body: a boneless leg does not follow the other leg across the
//     gap; where every candidate's way leaves the body, the paths alone decide), the four largest
//     kept with the fifth's subtracted (so an influence fades out instead of dropping), then
//     `smoothing` rounds of averaging with the neighbouring vertices over the vertex's own
//     candidates, and normalised to sum to 1.
// A vertex with no inside voxel near it (a loose part with no volume or no bone) is bound to
// the nearest bone in straight-line distance and counted in `unbound_vertices`.
//
// Accessories (straps, belts, sleeves, eyes, hair) take no part in that: each of their vertices
// takes the weights of the nearest point of the body's surface, the weights of that triangle's
// corners blended by the point's barycentric coordinates (transfer_skin_weights; Blender's Data
// Transfer "nearest face interpolated", Maya's Copy Skin Weights), so they move with what they
// lie on.
//
// Rigid groups (props: a spear, a shield, a display base) move as one with a single joint:
// the one nearest through the inside to most of the group's vertices that touch the solid
// (within two voxels), or, where no joint takes half of them, the lowest common ancestor of
// those taking a fifth or more (a base under four feet follows the root); a group that touches
// nothing follows the bone nearest to it.
#pragma once

#include "engine/progress.h"
#include "engine/raw_mesh.h"
#include "skeleton/skeleton.h"
#include "skeleton/voxel_grid.h"

#include <array>
#include <string>
#include <vector>

namespace a3d {

constexpr int kMaxInfluences = 4;

struct VertexInfluences {
  std::array<int, kMaxInfluences> joint{-1, -1, -1, -1};  // -1: slot unused; used slots first
  std::array<float, kMaxInfluences> weight{0, 0, 0, 0};   // descending, sum 1
  int count() const;
};

struct SkinWeights {
  std::vector<VertexInfluences> vertices;  // one per mesh vertex
};

struct SkinWeightsParams {
  double falloff = 4.0;        // weight ~ (nearest distance / distance)^falloff
  double cutoff_factor = 3.0;  // an influence reaches this many times the nearest distance
  int smoothing = 6;           // rounds of neighbour averaging
  unsigned threads = 0;        // 0: one per hardware thread (the weights do not depend on it)
};

// Where each phase reports within compute_skin_weights' progress: phase k (1 to 4, as above;
// the rigid groups with phase 3) from kSkinWeightsPhaseStart[k - 1] to kSkinWeightsPhaseStart[k].
// Every phase reports as it goes and honours a cancel before the next one starts; phases 3
// and 4 report from their worker threads, so `on_update` must be safe to call from several at
// once.
constexpr std::array<float, 5> kSkinWeightsPhaseStart{0.0f, 0.1f, 0.8f, 0.85f, 1.0f};

struct SkinWeightsReport {
  int influences = 0;            // joints with children
  int unbound_vertices = 0;      // bound by straight-line distance (no voxel path)
  int rigid_vertices = 0;        // in rigid groups
  int transferred_vertices = 0;  // taking the weights of the nearest body surface
  // Share of all weight (a mean over vertices) on influences that are not geodesically local:
  // whose path through the inside is longer than twice the straight line to their bones plus
  // two voxels, i.e. the straight way there leaves the body.
  double bleed_fraction = 0.0;
  double smoothness_energy = 0.0;
  std::array<int, kMaxInfluences> influence_histogram{};  // vertices with 1, 2, 3, 4
  double avg_influences = 0.0;
  int max_influences = 0;
};

struct RigidGroups {
  std::vector<std::vector<int>> vertices;  // in: the vertices of each group
  std::vector<int> joints;                 // out: per group, the joint that moves it
};

// Vertices whose weights come from a surface of the same mesh rather than the solid.
struct TransferredVertices {
  std::vector<int> vertices;  // the accessories' vertices, none of them a corner of `surface`
  std::vector<int> surface;   // the triangles they take weights from (the body's)
};

// `inside` is the solid the skeleton came from; its grid must match. `rigid`, when given,
// names the vertices bound rigidly and receives their joints; `transferred`, when given (and
// its surface not empty), names the vertices that take the weights of the nearest point of its
// surface once the surface's own weights are done. Throws a3d::Error (bad input) for a skeleton
// with no bone, and Cancelled.
SkinWeights compute_skin_weights(const RawMesh& mesh, const Skeleton& skeleton,
                                 const VoxelGrid& grid, const std::vector<std::uint8_t>& inside,
                                 const SkinWeightsParams& params, const Progress& progress = {},
                                 SkinWeightsReport* report = nullptr, RigidGroups* rigid = nullptr,
                                 const TransferredVertices* transferred = nullptr);

// Weights for `targets` from the nearest point of the triangles `surface` of `mesh`, whose
// corners' weights in `weights` are final: per target, the corners' influences blended by the
// nearest point's barycentric coordinates, the four largest kept with the fifth's subtracted
// (as compute_skin_weights keeps them), normalised to sum to 1. Written into `weights` at the
// targets; the nearest points are found on a bounding-box tree (engine/mesh_queries.h), in
// parallel (`threads` as for ThreadTeam). Returns per target its distance to the surface.
// Does nothing when `surface` is empty.
std::vector<double> transfer_skin_weights(const RawMesh& mesh, const std::vector<int>& surface,
                                          const std::vector<int>& targets, SkinWeights& weights,
                                          unsigned threads = 0, const Progress& progress = {});

// Mean over the mesh's edges of the squared difference of the two ends' weight vectors.
double skin_weight_smoothness(const RawMesh& mesh, const SkinWeights& weights);

// Empty when every vertex has 1-4 influences on joints of `skeleton` with children, weights
// in [0, 1] summing to 1 within 1e-5, else what is wrong (for readers and tests).
std::string check_skin_weights(const SkinWeights& weights, const Skeleton& skeleton,
                               std::size_t vertex_count);

}  // namespace a3d
