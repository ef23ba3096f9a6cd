# animation/: poses, skinning, key frames and clips (no OpenGL, no UI).
add_library(a3d_animation
  pose.cpp
  skinning.cpp
  clip.cpp
  clip_edit.cpp
  clip_io.cpp
  bvh.cpp
  retarget.cpp
  file_rig.cpp
)
target_link_libraries(a3d_animation PUBLIC a3d_skeleton PRIVATE a3d_warnings)
