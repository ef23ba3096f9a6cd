# Skeleton unit tests: shape frame, voxelization, distance transform, thinning.
a3d_add_unit_test(skeleton_voxel_test
  SOURCES skeleton_voxel_test.cpp
  LIBS a3d_skeleton)
# Pruning, branches, joints, hierarchy and the .skel format, on hand-made skeletons.
a3d_add_unit_test(skeleton_graph_test SOURCES skeleton_graph_test.cpp skeleton_io_test.cpp LIBS a3d_skeleton)
# The whole pipeline on made-up shapes with known answers and on every shared mesh.
a3d_add_unit_test(skeleton_rig_test SOURCES rig_test.cpp LIBS a3d_skeleton)
# The multiresolution Reeb graph baseline.
a3d_add_unit_test(skeleton_reeb_graph_test SOURCES reeb_graph_test.cpp LIBS a3d_skeleton)
# Skin weights and the .weights format.
a3d_add_unit_test(skeleton_skin_weights_test SOURCES skin_weights_test.cpp LIBS a3d_skeleton)
# The skeleton library's descriptor, similarity and reuse/average/compute decision.
a3d_add_unit_test(skeleton_library_test SOURCES skeleton_library_test.cpp LIBS a3d_skeleton)
# Rest-pose edits: rename, move, delete, split, reparent, and the weights that follow them.
a3d_add_unit_test(skeleton_edit_test SOURCES skeleton_edit_test.cpp LIBS a3d_skeleton)
# Production characters: split vertices, parts, accessories, props, gaps (made-up parts on a
# real scan, and the game models of assimp's test set).
a3d_add_unit_test(skeleton_production_test SOURCES production_assets_test.cpp LIBS a3d_skeleton)
# Accessories weighted from the body surface under them (a sash on man.off as the arm lifts),
# props rigid with their rest collisions reported.
a3d_add_unit_test(skeleton_accessories_test SOURCES accessories_test.cpp
  LIBS a3d_app_core a3d_animation a3d_skeleton)
# CD-J2J, limb-tip recall and the skeleton counts the artist benchmark reports.
a3d_add_unit_test(skeleton_metrics_test SOURCES skeleton_metrics_test.cpp LIBS a3d_skeleton)
# The artist-rigged game characters of assimp-testmodels, at the defaults.
a3d_add_unit_test(skeleton_artist_models_test SOURCES artist_models_test.cpp
  LIBS a3d_artist_models a3d_animation a3d_skeleton)
# Joint labels (pelvis, arms, legs, head, tail, sides) and naming presets on real characters.
a3d_add_unit_test(skeleton_joint_labels_test SOURCES joint_labels_test.cpp LIBS a3d_skeleton)
# Body plans on made-up characters with known answers: bipeds in three poses, a robot of
# touching boxes, a kilted soldier, a long quadruped, a spider.
a3d_add_unit_test(skeleton_body_plans_test SOURCES body_plans_test.cpp LIBS a3d_skeleton)
# Engine templates: the tables of docs/formats.md, conformed bipeds (hand-made with fingers,
# and the test data's), their bone roll, the refusals, and .skel version 2.
a3d_add_unit_test(skeleton_rig_template_test SOURCES rig_template_test.cpp LIBS a3d_skeleton)
# Fingers: hands refined on a finer grid, finger chains grafted and labelled.
a3d_add_unit_test(skeleton_fingers_test SOURCES fingers_test.cpp LIBS a3d_skeleton)
# The descriptor summary's bytes and its bound on the similarity, on real meshes and random
# perturbations.
a3d_add_unit_test(skeleton_descriptor_bound_test
  SOURCES descriptor_bound_test.cpp ../descriptor_variants.cpp LIBS a3d_skeleton)
