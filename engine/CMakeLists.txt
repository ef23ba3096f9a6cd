add_library(a3d_engine
  mesh.cpp
  file_io.cpp
  mesh_io.cpp
  up_axis.cpp
  scene_import.cpp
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
  gltf_writer.cpp
)
target_include_directories(a3d_engine PUBLIC "${CMAKE_SOURCE_DIR}")
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
# Scene formats (glTF, FBX, COLLADA, ...) for scene_import.cpp; private, so assimp's headers
# stay out of every other target.
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
target_link_libraries(a3d_engine PUBLIC OpenMeshCore glm::glm Threads::Threads PRIVATE nlohmann_json::nlohmann_json PkgConfig::STB PkgConfig::FFMPEG PkgConfig::ASSIMP a3d_warnings)

if(ANIMATE3D_GUI)
  add_subdirectory(render)
endif()
