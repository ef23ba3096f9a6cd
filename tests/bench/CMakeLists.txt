# Benchmarks are built with everything else (so they keep compiling) but are not tests:
# run them by hand on a Release build, e.g. build-bench/bin/bench_mesh_io.
add_executable(bench_mesh_io bench_mesh_io.cpp)
target_link_libraries(bench_mesh_io PRIVATE a3d_engine OpenMeshCore a3d_warnings)
target_compile_definitions(bench_mesh_io PRIVATE ANIMATE3D_SHARED_DIR="${ANIMATE3D_SHARED_DIR}")
