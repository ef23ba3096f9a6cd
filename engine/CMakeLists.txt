add_library(a3d_engine
  mesh.cpp
  file_io.cpp
  mesh_io.cpp
  mesh_report.cpp
  mesh_queries.cpp
  mesh_repair.cpp
  mesh_cleanup.cpp
  mesh_parts.cpp
  line_graph.cpp
  video_encoder.cpp
  thumbnail.cpp
  camera.cpp
  image.cpp
  text_file.cpp
  worker.cpp
)
target_include_directories(a3d_engine PUBLIC "${CMAKE_SOURCE_DIR}")
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
target_link_libraries(a3d_engine PUBLIC OpenMeshCore glm::glm Threads::Threads PRIVATE PkgConfig::STB PkgConfig::FFMPEG a3d_warnings)

if(ANIMATE3D_GUI)
  add_subdirectory(render)
endif()
