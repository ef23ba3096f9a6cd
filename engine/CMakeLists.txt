# engine/: meshes (plain RawMesh and the OpenMesh TriMesh), mesh files and scene import, mesh
# reports and repair, the camera, strict text files, jobs. No OpenGL, no video, no images:
# everything above it (skeleton/, animation/, their tests) links it alone.
add_library(a3d_engine
  raw_mesh.cpp
  mesh.cpp
  loaded_mesh.cpp
  file_io.cpp
  mesh_io.cpp
  mesh_side_files.cpp
  up_axis.cpp
  scene_import.cpp
  assimp_api.cpp
  scene_graph.cpp
  gltf_import.cpp
  mesh_report.cpp
  mesh_queries.cpp
  mesh_repair.cpp
  mesh_cleanup.cpp
  mesh_parts.cpp
  line_graph.cpp
  camera.cpp
  text_file.cpp
  worker.cpp
  gltf_writer.cpp
  sha256.cpp
  lowercase.cpp
  shared_library.cpp
  stop_signals.cpp
)
target_include_directories(a3d_engine PUBLIC "${CMAKE_SOURCE_DIR}")
target_include_directories(a3d_engine SYSTEM PRIVATE ${OPENSSL_INCLUDE_DIR})
# Scene formats (glTF, FBX, COLLADA, ...) for scene_import.cpp; private, so assimp's headers
# stay out of every other target. It stays in a3d_engine because mesh_io.cpp's
# read_mesh_file, which every mesh reader goes through, hands those formats to it. Its headers
# only: libassimp.so.5 is dlopen'ed when a scene file is read (assimp_api.h).
pkg_check_modules(ASSIMP REQUIRED assimp)
target_include_directories(a3d_engine SYSTEM PRIVATE ${ASSIMP_INCLUDE_DIRS})
# tiny_gltf.h (Debian libtinygltf-dev), compiled into gltf_import.cpp: glTF read in our process.
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
target_include_directories(a3d_engine SYSTEM PRIVATE "${TINYGLTF_INCLUDE_DIR}")
# OpenSSL's libcrypto for the SHA-256 digests a batch tells changed inputs by (sha256.cpp):
# its headers only, the library is dlopen'ed on the first digest.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(a3d_engine PUBLIC OpenMeshCore glm::glm Threads::Threads ${CMAKE_DL_LIBS}
                                 PRIVATE nlohmann_json::nlohmann_json a3d_warnings)

add_subdirectory(media)
if(ANIMATE3D_GUI)
  add_subdirectory(render)
endif()
