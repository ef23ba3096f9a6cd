find_package(OpenGL REQUIRED)
# a3d_render: OpenGL drawing of meshes and skeletons, only in the window build. Its textures
# and framebuffers trade in engine/media/image.h pictures, hence a3d_media.
add_library(a3d_render
  gl_program.cpp
  framebuffer.cpp
  scene_renderer.cpp
  skeleton_renderer.cpp
  texture.cpp
  opengl_library.cpp
)
# OpenGL's headers only: libGL.so.1 is dlopen'ed when a context is about to be made
# (opengl_library.h).
target_include_directories(a3d_render SYSTEM PUBLIC ${OPENGL_INCLUDE_DIR})
target_link_libraries(a3d_render PUBLIC a3d_engine a3d_media PRIVATE a3d_warnings)
