find_package(doctest REQUIRED)
include(test_data.cmake)

# One doctest main shared by every test executable.
add_library(a3d_test_main OBJECT test_main.cpp test_support.cpp synthetic_meshes.cpp)
target_link_libraries(a3d_test_main PUBLIC doctest::doctest a3d_engine PRIVATE a3d_warnings)
target_compile_definitions(a3d_test_main PUBLIC
  ANIMATE3D_TEST_DATA_DIR="${ANIMATE3D_TEST_DATA_DIR}"
  ANIMATE3D_ASSIMP_MODELS="${ANIMATE3D_ASSIMP_MODELS}"
  ANIMATE3D_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The tests' own PostgreSQL server (tests/postgres_server.h), for the library's store tests.
add_library(a3d_postgres_server STATIC postgres_server.cpp)
target_link_libraries(a3d_postgres_server PUBLIC a3d_store PRIVATE a3d_warnings)
target_include_directories(a3d_postgres_server PUBLIC ${CMAKE_SOURCE_DIR})

# The artist-rigged characters of assimp-testmodels, for a test and a benchmark.
add_library(a3d_artist_models STATIC artist_models.cpp)
target_link_libraries(a3d_artist_models PUBLIC a3d_engine PRIVATE a3d_warnings)

# A textured, vertex-coloured, two-mesh skinned character written as glTF by hand, for the
# export's round trip (tests/app) and its checks by the validator and Blender.
add_library(a3d_look_character STATIC look_character.cpp)
target_link_libraries(a3d_look_character PUBLIC a3d_skeleton PRIVATE a3d_media nlohmann_json::nlohmann_json a3d_warnings)
add_executable(make_look_character tools/make_look_character.cpp)
target_link_libraries(make_look_character PRIVATE a3d_look_character a3d_warnings)

# a3d_add_unit_test(NAME SOURCES... LIBS ...): a doctest executable registered with ctest
# under the label "unit" (the set the sanitizer build runs).
function(a3d_add_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE a3d_test_main ${ARG_LIBS} a3d_warnings)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS unit
    ENVIRONMENT "ANIMATE3D_SKIP_LOG=${CMAKE_BINARY_DIR}/skipped-test-cases.txt")
endfunction()

add_subdirectory(engine)
add_subdirectory(skeleton)
add_subdirectory(animation)
add_subdirectory(app)
add_subdirectory(cluster)
# Benchmarks build with the ordinary tree so they keep compiling; a sanitized tree has no use
# for them (and CGAL under ASan takes minutes to compile).
if(NOT ANIMATE3D_SANITIZE)
  add_subdirectory(bench)
endif()

# The bundled sample's rig and loop are made by this program (see assets/SOURCES.md);
# tests/animation check the shipped files are what it makes.
add_executable(make_sample_animation tools/make_sample_animation.cpp)
target_link_libraries(make_sample_animation PRIVATE a3d_animation a3d_warnings)

# A clip that exercises every kind of key on any skeleton (the export tests, the benchmark).
add_executable(make_test_clip tools/make_test_clip.cpp)
target_link_libraries(make_test_clip PRIVATE a3d_animation a3d_warnings)

# The made-up figures with five spread fingers a hand and with mittens, as OFF files (the
# fingers' measurements in docs/algorithm.md).
add_executable(make_fingered_figure tools/make_fingered_figure.cpp synthetic_meshes.cpp)
target_link_libraries(make_fingered_figure PRIVATE a3d_engine a3d_warnings)

# The fuzz runner's verdicts on stand-in targets: one that did not run its budget (missing,
# failing to start, stopping early) fails the run (tests/fuzz/run_fuzzers_test.sh).
add_test(NAME fuzz_runner_fails_a_target_that_did_not_run
  COMMAND sh "${CMAKE_SOURCE_DIR}/tests/fuzz/run_fuzzers_test.sh" "${CMAKE_CURRENT_BINARY_DIR}/fuzz-runner-test")
set_tests_properties(fuzz_runner_fails_a_target_that_did_not_run PROPERTIES
  PASS_REGULAR_EXPRESSION "all cases passed")

# One error base: every throw in the product is an a3d::Error with its kind (engine/error.h),
# so the command line's one mapping gives every failure its exit code. Any `throw std::...`
# left is listed, with its file and line.
add_test(NAME exit_codes_every_throw_is_an_a3d_error
  COMMAND sh -c "grep -rnE 'throw[[:space:]]+std::' app engine skeleton animation; echo \"grep exit $?\""
  WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
set_tests_properties(exit_codes_every_throw_is_an_a3d_error PROPERTIES
  PASS_REGULAR_EXPRESSION "^grep exit 1\n$")
