# Poses and skinning on made-up shapes and shared meshes.
a3d_add_unit_test(animation_skinning_test SOURCES skinning_test.cpp LIBS a3d_animation)
# Key-frame clips, their edits and the .a3d files.
a3d_add_unit_test(animation_clip_test SOURCES clip_test.cpp LIBS a3d_animation)
