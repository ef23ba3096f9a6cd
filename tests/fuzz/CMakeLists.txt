# libFuzzer targets, one per reader (configured with ANIMATE3D_FUZZ, see the top-level
# CMakeLists.txt and `make fuzz`), and a seed corpus per reader made at configure time from
# the test data: build-fuzz/fuzz/<reader>/seeds (the fuzzers' own finds go to .../corpus).
include(../test_data.cmake)

set(a3d_fuzz_root "${CMAKE_BINARY_DIR}/fuzz")
add_custom_target(fuzzers)

# a3d_fuzz_target(READER SOURCE LIBS...): bin/fuzz_READER.
function(a3d_fuzz_target reader source)
  add_executable(fuzz_${reader} ${source})
  target_link_libraries(fuzz_${reader} PRIVATE ${ARGN} a3d_warnings)
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${reader})
endfunction()

# a3d_fuzz_seeds(READER MAX_BYTES FILES...): copies each file of at most MAX_BYTES into the
# reader's seed folder, named after its path so that files of the same name stay apart.
# libFuzzer cuts a seed longer than the run's -max_len to that length (the motion captures:
# their hierarchy and first frames).
function(a3d_fuzz_seeds reader max_bytes)
  set(dir "${a3d_fuzz_root}/${reader}/seeds")
  file(MAKE_DIRECTORY "${dir}" "${a3d_fuzz_root}/${reader}/corpus")
  foreach(file IN LISTS ARGN)
    file(SIZE "${file}" bytes)
    if(bytes GREATER max_bytes)
      continue()
    endif()
    get_filename_component(parent "${file}" DIRECTORY)
    get_filename_component(parent "${parent}" NAME)
    get_filename_component(name "${file}" NAME)
    configure_file("${file}" "${dir}/${parent}_${name}" COPYONLY)
  endforeach()
endfunction()

# a3d_fuzz_words(READER FILES...): the reader's dictionary from its test data, for the formats
# with no dictionary of their own: the words (identifiers of 3 to 32 characters) of the files'
# text, or of the strings in a binary one (FBX's node names, COLLADA's elements), at most 400,
# into BUILD/fuzz/READER/words.dict, which run_fuzzers.sh hands to libFuzzer.
function(a3d_fuzz_words reader)
  set(words "")
  foreach(file IN LISTS ARGN)
    file(STRINGS "${file}" strings LENGTH_MINIMUM 3 LIMIT_INPUT 262144)
    foreach(text IN LISTS strings)
      string(REGEX MATCHALL "[A-Za-z_][A-Za-z0-9_]+" found "${text}")
      foreach(word IN LISTS found)
        string(LENGTH "${word}" length)
        if(length GREATER_EQUAL 3 AND length LESS_EQUAL 32)
          list(APPEND words "${word}")
        endif()
      endforeach()
    endforeach()
    list(REMOVE_DUPLICATES words)
  endforeach()
  list(LENGTH words count)
  if(count GREATER 400)
    list(SUBLIST words 0 400 words)
  endif()
  list(TRANSFORM words PREPEND "\"")
  list(TRANSFORM words APPEND "\"")
  list(JOIN words "\n" text)
  file(WRITE "${a3d_fuzz_root}/${reader}/words.dict" "${text}\n")
endfunction()

# Files under `root` whose extension is `extension` in any case.
function(a3d_files_with_extension out root extension)
  file(GLOB_RECURSE all LIST_DIRECTORIES false "${root}/*")
  set(found "")
  foreach(file IN LISTS all)
    get_filename_component(ext "${file}" LAST_EXT)
    string(TOLOWER "${ext}" ext)
    if(ext STREQUAL extension)
      list(APPEND found "${file}")
    endif()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

set(models "${ANIMATE3D_ASSIMP_MODELS}")
set(data "${ANIMATE3D_TEST_DATA_DIR}")
set(seeds "${CMAKE_CURRENT_SOURCE_DIR}/seeds")

a3d_fuzz_target(off fuzz_off.cpp a3d_skeleton)
a3d_files_with_extension(off_files "${models}" ".off")
file(GLOB off_meshes "${data}/meshes/*.off" "${data}/badinput/*.off")
a3d_fuzz_seeds(off 65536 ${off_files} ${off_meshes})

a3d_fuzz_target(obj fuzz_obj.cpp a3d_skeleton)
a3d_files_with_extension(obj_files "${models}" ".obj")
file(GLOB obj_bad "${data}/badinput/*.obj")
a3d_fuzz_seeds(obj 65536 ${obj_files} ${obj_bad})

# The scene formats, one target each so that assimp is told the format as our import tells
# it (the extension is the hint); glb and gltf drive our own glTF reader.
foreach(format IN ITEMS glb gltf fbx dae x smd ms3d ply stl)
  a3d_fuzz_target(${format} fuzz_scene.cpp a3d_skeleton)
  target_compile_definitions(fuzz_${format} PRIVATE A3D_FUZZ_EXTENSION=".${format}")
  if(format STREQUAL "glb" OR format STREQUAL "gltf")
    # glTF is read in our process (engine/gltf_import.h): the target drives that reader.
    target_compile_definitions(fuzz_${format} PRIVATE A3D_FUZZ_GLTF)
  endif()
  a3d_files_with_extension(scene_files "${models}" ".${format}")
  file(GLOB format_regressions "${CMAKE_CURRENT_SOURCE_DIR}/regressions/*.${format}")
  a3d_fuzz_seeds(${format} 262144 ${scene_files} ${format_regressions})
  if(NOT format MATCHES "^(glb|gltf)$")  # glTF has its own dictionary
    a3d_fuzz_words(${format} ${scene_files})
  endif()
endforeach()

# Imported scenes, damaged (scene_bytes.h), through the clean-up, parts and roles. Its seeds are
# made when it is built (make_scene_seeds): made-up models of several parts, the small meshes
# of the test data and the damaged files of regressions/.
a3d_fuzz_target(parts fuzz_parts.cpp a3d_skeleton)
add_executable(make_scene_seeds make_scene_seeds.cpp ../synthetic_meshes.cpp)
target_link_libraries(make_scene_seeds PRIVATE a3d_engine a3d_warnings)
file(GLOB regressions "${CMAKE_CURRENT_SOURCE_DIR}/regressions/*")
file(GLOB small_meshes "${data}/meshes/*.off")
set(parts_seeds "${a3d_fuzz_root}/parts/seeds")
file(MAKE_DIRECTORY "${a3d_fuzz_root}/parts/corpus")
add_custom_command(OUTPUT "${parts_seeds}/made_up_body.bin"
  COMMAND make_scene_seeds "${parts_seeds}" 4096 ${small_meshes} ${regressions}
  DEPENDS make_scene_seeds ${regressions} VERBATIM)
add_custom_target(fuzz_parts_seeds DEPENDS "${parts_seeds}/made_up_body.bin")
add_dependencies(fuzz_parts fuzz_parts_seeds)

a3d_fuzz_target(bvh fuzz_bvh.cpp a3d_animation)
a3d_files_with_extension(bvh_files "${models}" ".bvh")
file(GLOB bvh_hand "${seeds}/bvh/*")
a3d_fuzz_seeds(bvh 4194304 ${bvh_files} ${bvh_hand})

a3d_fuzz_target(skel fuzz_skel.cpp a3d_skeleton)
file(GLOB skel_hand "${seeds}/skel/*")
a3d_fuzz_seeds(skel 1048576 "${CMAKE_SOURCE_DIR}/assets/elephant.skel" ${skel_hand})

# Descriptor summaries as a library store holds them (seeds: cow's and hand's).
a3d_fuzz_target(summary fuzz_summary.cpp a3d_skeleton)
file(GLOB summary_hand "${seeds}/summary/*")
a3d_fuzz_seeds(summary 65536 ${summary_hand})

a3d_fuzz_target(weights fuzz_weights.cpp a3d_skeleton)
target_compile_definitions(fuzz_weights PRIVATE
  A3D_FUZZ_SKELETON="${CMAKE_SOURCE_DIR}/assets/elephant.skel")
file(GLOB weights_hand "${seeds}/weights/*")
a3d_fuzz_seeds(weights 1048576 "${CMAKE_SOURCE_DIR}/assets/elephant.weights" ${weights_hand})

a3d_fuzz_target(a3d fuzz_clip.cpp a3d_animation)
file(GLOB clip_hand "${seeds}/a3d/*")
a3d_fuzz_seeds(a3d 1048576 "${CMAKE_SOURCE_DIR}/assets/elephant.a3d" ${clip_hand})

a3d_fuzz_target(manifest fuzz_manifest.cpp a3d_app_core)
file(GLOB manifest_hand "${seeds}/manifest/*")
a3d_fuzz_seeds(manifest 1048576 ${manifest_hand})
