cmake_minimum_required(VERSION 3.25)
project(Animate3D VERSION 0.1.0 LANGUAGES C CXX)

option(ANIMATE3D_GUI "Build the OpenGL application (off: libraries, CLI-free tests only)" ON)
option(ANIMATE3D_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ANIMATE3D_WERROR "Treat compiler warnings in our code as errors" OFF)
option(ANIMATE3D_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; no GUI, no tests)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

if(ANIMATE3D_FUZZ)
  # Every reader under libFuzzer with ASan and UBSan: the libraries get the coverage hooks
  # (fuzzer-no-link), the targets in tests/fuzz link libFuzzer's main. UB aborts, so that the
  # fuzzer sees it as a crash. The window and the unit tests are not built here.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ANIMATE3D_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang in a build folder of its own")
  endif()
  set(ANIMATE3D_GUI OFF CACHE BOOL "" FORCE)
  set(BUILD_TESTING OFF CACHE BOOL "" FORCE)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
elseif(ANIMATE3D_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings apply to our targets only; third-party headers come in as SYSTEM includes.
add_library(a3d_warnings INTERFACE)
# GCC 12 at -O2 reports maybe-uninitialized inside OpenMesh's property vectors (a known false
# positive after inlining libstdc++); it would otherwise fail every Release build.
target_compile_options(a3d_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                              $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
                                              $<$<BOOL:${ANIMATE3D_WERROR}>:-Werror>)

find_package(PkgConfig REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
set_target_properties(OpenMeshCore PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "/usr/include")

# Assets travel beside the executable (bin/../share/animate3d) in the build tree and when
# installed, so the app finds its sample wherever it is run from.
set(ANIMATE3D_ASSETS_OUT "${CMAKE_BINARY_DIR}/share/animate3d/assets")
file(COPY "${CMAKE_SOURCE_DIR}/assets/" DESTINATION "${ANIMATE3D_ASSETS_OUT}")

add_subdirectory(engine)
add_subdirectory(skeleton)
add_subdirectory(animation)
add_subdirectory(app)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(ANIMATE3D_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

install(DIRECTORY assets/ DESTINATION share/animate3d/assets)
