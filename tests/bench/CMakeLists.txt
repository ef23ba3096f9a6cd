# Benchmarks are built with everything else (so they keep compiling) but are not tests:
# run them by hand on a Release build, e.g. build-bench/bin/bench_mesh_io.
add_executable(bench_mesh_io bench_mesh_io.cpp)
target_link_libraries(bench_mesh_io PRIVATE a3d_engine OpenMeshCore a3d_warnings)
target_compile_definitions(bench_mesh_io PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_subdivide: a shared mesh cut finer, for a production-sized mesh in the window's
# benchmarks (tests/bench/window_rig.sh, docs/benchmarks.md).
add_executable(bench_subdivide bench_subdivide.cpp)
target_link_libraries(bench_subdivide PRIVATE a3d_engine a3d_warnings)

# bench_rig: the skeleton pipeline against CGAL's mean-curvature-flow skeleton. CGAL and
# Eigen are a benchmark-only dependency (apt-get install libcgal-dev libeigen3-dev), never
# linked into the application or the tests; without them the benchmark builds anyway and
# prints only our figures.
add_executable(bench_rig bench_rig.cpp)
target_link_libraries(bench_rig PRIVATE a3d_skeleton a3d_warnings)
target_compile_definitions(bench_rig PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}"
                                             ANIMATE3D_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# bench_results: docs/results.md (the MRG baseline, ours and CGAL side by side); run it
# through tests/bench/make_results.sh, which also renders the pictures (`make results`).
add_executable(bench_results bench_results.cpp)
target_link_libraries(bench_results PRIVATE a3d_skeleton a3d_media a3d_warnings)
target_compile_definitions(bench_results PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")
# CGAL 5 otherwise warns at the end of configuring about the build type of every target.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL QUIET)
find_package(Eigen3 3.1 QUIET NO_MODULE)
if(CGAL_FOUND AND TARGET Eigen3::Eigen)
  # Its own library, so CGAL's heavy headers are parsed once, by cgal_peer.cpp alone. CGAL's
  # and Eigen's imported targets bring their include directories as SYSTEM, which keeps
  # their warnings out of -Wall -Wextra -Wpedantic.
  add_library(a3d_bench_cgal_peer STATIC cgal_peer.cpp)
  target_include_directories(a3d_bench_cgal_peer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(a3d_bench_cgal_peer PRIVATE CGAL::CGAL Eigen3::Eigen a3d_warnings
                                            PUBLIC a3d_engine)
  # The MCF skeleton solves its Laplacian with Eigen only when CGAL knows Eigen is there.
  target_compile_definitions(a3d_bench_cgal_peer PRIVATE CGAL_EIGEN3_ENABLED)
  # An unoptimised CGAL would make any ratio meaningless; Release's own -O3 is kept, other
  # configurations (the Debug and sanitizer trees) still get an optimised peer.
  target_compile_options(a3d_bench_cgal_peer PRIVATE
                         $<$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>:-O2>)
  foreach(peer_user bench_rig bench_results)
    target_link_libraries(${peer_user} PRIVATE a3d_bench_cgal_peer)
    target_compile_definitions(${peer_user} PRIVATE ANIMATE3D_BENCH_WITH_CGAL
                                                    ANIMATE3D_BENCH_CGAL_VERSION="${CGAL_VERSION}")
  endforeach()
  message(STATUS "bench_rig: CGAL ${CGAL_VERSION} found, the peer is compiled in")
else()
  message(STATUS "bench_rig: CGAL or Eigen3 not found, bench_rig times only our pipeline")
endif()

# bench_voxel_stages: shape frame, voxelization, distance transform and thinning, per mesh
# and resolution, with the end-point counts of each thinning rule on elephant.off.
add_executable(bench_voxel_stages bench_voxel_stages.cpp)
target_link_libraries(bench_voxel_stages PRIVATE a3d_skeleton a3d_warnings)
target_compile_definitions(bench_voxel_stages PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_large_mesh: reading and RigJob's voxelize stage with its pieces, for the large mesh.
add_executable(bench_large_mesh bench_large_mesh.cpp)
target_link_libraries(bench_large_mesh PRIVATE a3d_skeleton a3d_warnings)
target_compile_definitions(bench_large_mesh PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_skinning: skeleton plus skin weights per shared mesh, and skinning throughput.
add_executable(bench_skinning bench_skinning.cpp)
target_link_libraries(bench_skinning PRIVATE a3d_animation a3d_warnings)
target_compile_definitions(bench_skinning PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_accessories: accessory weights from the nearest body surface for 10k and 100k vertices,
# and a held prop's rest-pose collisions (docs/benchmarks.md, "Accessory weights").
add_executable(bench_accessories bench_accessories.cpp ../synthetic_meshes.cpp)
target_link_libraries(bench_accessories PRIVATE a3d_skeleton a3d_warnings)
target_compile_definitions(bench_accessories PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_library: matching against a 1000-model skeleton library next to the full pipeline.
add_executable(bench_library bench_library.cpp)
target_link_libraries(bench_library PRIVATE a3d_store a3d_warnings)
target_compile_definitions(bench_library PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_export: AVI export of a 300-frame man.off animation, phase by phase, beside FFmpeg's
# own encoder on the same frames. Needs the window library (an OpenGL context): run it under
# xvfb-run on a machine without a display.
if(ANIMATE3D_GUI)
  add_executable(bench_export bench_export.cpp)
  target_link_libraries(bench_export PRIVATE a3d_gui a3d_warnings)
  target_compile_definitions(bench_export PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")
  # bench_project: File > Save As of man.off with its rig, and the unsaved-changes fingerprint.
  add_executable(bench_project bench_project.cpp)
  target_link_libraries(bench_project PRIVATE a3d_gui a3d_warnings)
  target_compile_definitions(bench_project PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")
endif()

# bench_artist: our rigs against the artists' skeletons in Debian's assimp-testmodels (CD-J2J,
# limb-tip recall, joint counts); run through tests/bench/make_artist_pictures.sh for the
# pictures (`make artist`).
add_executable(bench_artist bench_artist.cpp)
target_link_libraries(bench_artist PRIVATE a3d_artist_models a3d_skeleton a3d_media a3d_warnings)
target_compile_definitions(bench_artist PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_grid: skeleton quality and speed against the automatic grid's voxels per limb radius.
add_executable(bench_grid bench_grid.cpp)
target_link_libraries(bench_grid PRIVATE a3d_skeleton a3d_warnings)
target_compile_definitions(bench_grid PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_bvh: the BVH reader on the CMU capture 01_01 and on longer captures made of its lines.
add_executable(bench_bvh bench_bvh.cpp)
target_link_libraries(bench_bvh PRIVATE a3d_animation a3d_skeleton a3d_engine a3d_warnings)
target_compile_definitions(bench_bvh PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_library_pruned: the library's ranking over 10k models from their summaries against
# the full scan of every descriptor, in memory (docs/benchmarks.md, "Pruned ranking").
add_executable(bench_library_pruned bench_library_pruned.cpp ../descriptor_variants.cpp
                                    ../synthetic_meshes.cpp)
target_link_libraries(bench_library_pruned PRIVATE a3d_skeleton a3d_warnings)
target_compile_definitions(bench_library_pruned PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")

# bench_library_store: library match's ranking over 10k models on SQLite and on PostgreSQL (a
# server of its own), pruned against reading every entry (docs/benchmarks.md).
add_executable(bench_library_store bench_library_store.cpp ../descriptor_variants.cpp
                                   ../synthetic_meshes.cpp)
target_link_libraries(bench_library_store PRIVATE a3d_store a3d_postgres_server a3d_warnings)
target_compile_definitions(bench_library_store PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}")
# bench_weights: the skin weights stage alone, on every shared mesh and assimp character;
# tests/bench/weights_vs_blender.sh runs it beside Blender's bone heat.
add_executable(bench_weights bench_weights.cpp)
target_link_libraries(bench_weights PRIVATE a3d_skeleton a3d_warnings)
target_compile_definitions(bench_weights PRIVATE ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}"
                                                 ANIMATE3D_ASSIMP_MODELS="${ANIMATE3D_ASSIMP_MODELS}")
