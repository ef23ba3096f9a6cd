# Poses and skinning on made-up shapes and shared meshes.
a3d_add_unit_test(animation_skinning_test SOURCES skinning_test.cpp LIBS a3d_animation)
