find_package(OpenGL REQUIRED)
add_library(a3d_render
  gl_program.cpp
  framebuffer.cpp
  scene_renderer.cpp
  skeleton_renderer.cpp
  texture.cpp
)
target_link_libraries(a3d_render PUBLIC a3d_engine OpenGL::GL PRIVATE a3d_warnings)
