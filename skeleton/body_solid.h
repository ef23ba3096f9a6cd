// Pipeline stage 1 for production assets: from a file's triangles to the one solid piece of
// body the skeleton is thinned from.
//
//   clean_mesh             weld split vertices, drop collapsed and repeated faces
//   find_mesh_parts        the model's separate pieces
//   measure_part_shapes,   body, accessories and props (part_roles.h)
//   find_part_contacts,
//   assign_part_roles
//   voxelize_solid         the body parts, holes capped, in the body's own frame
//   connect_solid          one piece: specks go, other pieces are bridged to the largest
//
// prepare_body_solid runs them in order; the rig and a weights recomputation share it, so
// both see the same solid.
#pragma once

#include "engine/mesh_cleanup.h"
#include "engine/mesh_parts.h"
#include "engine/progress.h"
#include "engine/raw_mesh.h"
#include "skeleton/part_roles.h"
#include "skeleton/voxel_grid.h"

#include <cstddef>
#include <vector>

namespace a3d {

struct ConnectReport {
  int pieces = 0;                // 26-connected pieces of the solid before
  int bridges = 0;               // pieces joined to the largest by a bridge
  std::size_t speck_voxels = 0;  // voxels of pieces too small to be body, dropped
};

// Makes the solid one 26-connected piece, so its skeleton is one tree: pieces smaller than
// `speck_share` of the solid (and than 64 voxels) are dropped, and every other piece is joined
// to the largest, nearest first, by a straight tube of `bridge_radius` voxels between the two
// voxels where a breadth-first search through the empty voxels from the largest piece meets it.
void connect_solid(SolidVoxels& solid, double bridge_radius = 1.5, double speck_share = 1e-3,
                   ConnectReport* report = nullptr);

// The grid the body is voxelized at when the user names none: `voxels_per_radius` voxels across
// the body's typical limb radius, 2 volume / area (a cylinder's radius; the mean over the
// surface), so a voxel is a fixed fraction of how thick the body is rather than of how long
// (docs/algorithm.md, "The grid"). Returned as voxels along `longest_extent`, within
// [kMinResolution, kMaxResolution].
constexpr int kMinResolution = 64;
constexpr int kMaxResolution = 128;
constexpr double kVoxelsPerRadius = 7.0;
constexpr double kWeightsVoxelsPerRadius = 9.0;
int automatic_resolution(double longest_extent, double volume, double area,
                         double voxels_per_radius = kVoxelsPerRadius);

struct BodySolidParams {
  int resolution = 0;  // voxels along the body's longest extent; 0: automatic_resolution
  double voxels_per_radius = kVoxelsPerRadius;    // for automatic_resolution
  double weld_tolerance = kDefaultWeldTolerance;  // of the diagonal
  int contact_resolution = kContactResolution;    // the grid the parts' contacts are found on
  PartRoleParams roles;
  unsigned threads = 0;  // for the stages' thread teams; 0: one per hardware thread
};

struct BodySolid {
  CleanMesh clean;
  MeshParts parts;  // of clean.mesh (find_model_parts)
  std::vector<PartShape> shapes;
  PartRoles roles;
  // The body's surface: clean.mesh's body triangles over all of its vertices, and the caps of
  // its holes (their centres appended as vertices). What the solid was made from, and what
  // "inside the body" means.
  RawMesh body;
  int holes_capped = 0;  // boundary loops of the body closed before voxelizing
  // Handles of the body's heaviest part when it is closed and manifold (the loops the body
  // keeps); -1 when unknown (open or non-manifold).
  int genus = -1;
  int resolution = 0;  // the one used
  ShapeFrame frame;    // of the body's surface, the grid's
  SolidVoxels solid;
  ConnectReport connect;
};

// Throws a3d::Error (usage) for a `params.roles.body` naming no part, and Cancelled. A body of
// no faces (none left after the clean-up) gets an empty solid (inside_count 0) and resolution 0.
BodySolid prepare_body_solid(const RawMesh& mesh, const BodySolidParams& params,
                             const Progress& progress = {});

// The automatic resolution for this body at `voxels_per_radius`.
int body_resolution(const BodySolid& body, double voxels_per_radius);

// The same body voxelized at another resolution, in the same frame, made one piece: the skin
// weights' solid, which must keep apart limbs a coarser skeleton grid may fuse.
SolidVoxels voxelize_body(const BodySolid& body, int resolution, const Progress& progress = {},
                          unsigned threads = 0);

}  // namespace a3d
