# Poses and skinning on made-up shapes and shared meshes.
a3d_add_unit_test(animation_skinning_test SOURCES skinning_test.cpp LIBS a3d_animation)
# Key-frame clips, their edits and the .a3d files.
a3d_add_unit_test(animation_clip_test SOURCES clip_test.cpp LIBS a3d_animation)
add_dependencies(animation_clip_test make_sample_animation)
target_compile_definitions(animation_clip_test PRIVATE
  ANIMATE3D_MAKE_SAMPLE="$<TARGET_FILE:make_sample_animation>")
# BVH motion capture: the reader, the joints it poses, our clips written as BVH and read back.
a3d_add_unit_test(animation_bvh_test SOURCES bvh_test.cpp LIBS a3d_animation)
# Motion capture onto rigs: labels from names and shape, the mapping, bone angles, overrides.
a3d_add_unit_test(animation_retarget_test SOURCES retarget_test.cpp LIBS a3d_app_core a3d_animation)
# The file's own rig: skeleton, skin and clips taken as they are, and again from our export.
a3d_add_unit_test(animation_file_rig_test SOURCES file_rig_test.cpp LIBS a3d_app_core a3d_animation)
