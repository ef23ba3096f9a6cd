# skeleton/: the thesis pipeline from mesh to control skeleton (no OpenGL, no UI).
add_library(a3d_skeleton
  shape_frame.cpp
  voxel_grid.cpp
  voxelize.cpp
  distance_transform.cpp
  thinning.cpp
  curve_graph.cpp
  prune.cpp
  joints.cpp
  joint_labels.cpp
  fingers.cpp
  rig_template.cpp
  skeleton.cpp
  skeleton_edit.cpp
  skeleton_io.cpp
  part_roles.cpp
  body_solid.cpp
  skeleton_metrics.cpp
  rig.cpp
  reeb_graph.cpp
  skin_weights.cpp
  weights_io.cpp
  shape_descriptor.cpp
  descriptor_bound.cpp
  skeleton_library.cpp
)
target_link_libraries(a3d_skeleton PUBLIC a3d_engine PRIVATE Threads::Threads a3d_warnings)

# Under the fuzzers (ANIMATE3D_FUZZ) the voxel-grid stages keep the sanitizers but lose the
# coverage hooks: they visit every voxel on every input, so their counters were most of each
# run's cost, and what a damaged file changes is what the readers, the clean-up, the parts and
# their roles do with it, which keep their hooks.
if(ANIMATE3D_FUZZ)
  set_source_files_properties(voxel_grid.cpp voxelize.cpp distance_transform.cpp thinning.cpp
                              curve_graph.cpp prune.cpp reeb_graph.cpp skin_weights.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-sanitize=fuzzer-no-link)
endif()
