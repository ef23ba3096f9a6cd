# The real meshes, malformed files and capture the tests and benchmarks read, gathered at
# configure time from Debian packages that .ci/install-deps installs, so a clone with nothing
# beside it tests the same files everywhere:
#   meshes/    CGAL 5.5.1's mesh data set (libcgal-demo: /usr/share/doc/libcgal-dev/data.tar.gz)
#   badinput/  malformed files real tools produce (assimp-testmodels)
#   motion/    a CMU motion capture in BVH (assimp-testmodels)
# and ANIMATE3D_ASSIMP_MODELS, the assimp test models themselves (game characters with rigs).
# ANIMATE3D_TEST_DATA_DIR may point at another folder of the same layout instead.
set(ANIMATE3D_CGAL_DATA "/usr/share/doc/libcgal-dev/data.tar.gz" CACHE FILEPATH
    "CGAL's data set (Debian package libcgal-demo)")
set(ANIMATE3D_ASSIMP_MODELS "/usr/share/assimp/models" CACHE PATH
    "assimp's test models (Debian package assimp-testmodels)")
set(ANIMATE3D_TEST_DATA_DIR "${CMAKE_BINARY_DIR}/test-data" CACHE PATH
    "Meshes, bad inputs and captures for the tests and benchmarks (made at configure time)")

set(a3d_test_meshes armadillo.off camel.off cow.off dino.off eight.off elephant-with-holes.off
    elephant.off femur.off hand.off homer.off knot.off man.off)
set(a3d_bad_inputs OBJ/box_UTF16BE.obj OBJ/box_without_lineending.obj OBJ/concave_polygon.obj
    OBJ/number_formats.obj OBJ/point_cloud.obj OBJ/testline.obj OFF/invalid.off)
set(a3d_motion BVH/01_01.bvh BVH/01_nn.bvh.source.txt)

if(ANIMATE3D_TEST_DATA_DIR STREQUAL "${CMAKE_BINARY_DIR}/test-data")
  if(NOT EXISTS "${ANIMATE3D_CGAL_DATA}" OR NOT IS_DIRECTORY "${ANIMATE3D_ASSIMP_MODELS}")
    message(FATAL_ERROR "The tests need Debian's libcgal-demo and assimp-testmodels "
                        "(${ANIMATE3D_CGAL_DATA}, ${ANIMATE3D_ASSIMP_MODELS}): run .ci/install-deps, "
                        "or configure with -DBUILD_TESTING=OFF")
  endif()
  set(meshes_dir "${ANIMATE3D_TEST_DATA_DIR}/meshes")
  set(missing FALSE)
  foreach(mesh IN LISTS a3d_test_meshes)
    if(NOT EXISTS "${meshes_dir}/${mesh}")
      set(missing TRUE)
    endif()
  endforeach()
  if(missing)
    set(unpacked "${CMAKE_BINARY_DIR}/test-data-unpacked")
    set(patterns "")
    foreach(mesh IN LISTS a3d_test_meshes)
      list(APPEND patterns "data/meshes/${mesh}")
    endforeach()
    file(ARCHIVE_EXTRACT INPUT "${ANIMATE3D_CGAL_DATA}" DESTINATION "${unpacked}"
         PATTERNS ${patterns})
    file(MAKE_DIRECTORY "${meshes_dir}")
    foreach(mesh IN LISTS a3d_test_meshes)
      file(COPY "${unpacked}/data/meshes/${mesh}" DESTINATION "${meshes_dir}")
    endforeach()
    file(REMOVE_RECURSE "${unpacked}")
  endif()
  foreach(file IN LISTS a3d_bad_inputs)
    file(COPY "${ANIMATE3D_ASSIMP_MODELS}/${file}" DESTINATION "${ANIMATE3D_TEST_DATA_DIR}/badinput")
  endforeach()
  foreach(file IN LISTS a3d_motion)
    file(COPY "${ANIMATE3D_ASSIMP_MODELS}/${file}" DESTINATION "${ANIMATE3D_TEST_DATA_DIR}/motion")
  endforeach()
endif()
