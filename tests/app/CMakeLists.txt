find_package(nlohmann_json REQUIRED)
a3d_add_unit_test(app_core_test
  SOURCES cli_test.cpp cli_help_test.cpp cli_library_test.cpp settings_test.cpp file_listing_test.cpp app_log_test.cpp
          cli_clips_test.cpp
          project_test.cpp
  LIBS a3d_app_core a3d_postgres_server nlohmann_json::nlohmann_json)

# `animate3d batch`: its planning, and the command with children that fail, crash and hang.
a3d_add_unit_test(app_batch_test SOURCES batch_test.cpp cli_batch_test.cpp
  LIBS a3d_app_core nlohmann_json::nlohmann_json)

# The skeleton library's two stores, SQLite and PostgreSQL (a server the test starts), the same
# cases on both: concurrency, copies, upgrades and refusal of foreign files included.
a3d_add_unit_test(app_library_store_test SOURCES library_store_test.cpp
  LIBS a3d_store a3d_media a3d_postgres_server PkgConfig::SQLITE3)
if(ANIMATE3D_GUI)
  # libpq is opened with dlopen by a postgresql:// library only: the executable links it neither
  # directly nor through another library.
  add_test(NAME app_library_executable_links_no_libpq
    COMMAND sh -c "ldd \"$1\" > ldd.txt && grep -q libc.so ldd.txt && ! grep libpq ldd.txt"
            sh $<TARGET_FILE:animate3d>
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# The Slurm job files of `batch --slurm` and their submission (sbatch stood in for).
a3d_add_unit_test(app_batch_slurm_test SOURCES batch_slurm_test.cpp cli_batch_slurm_test.cpp
  LIBS a3d_app_core nlohmann_json::nlohmann_json)

if(ANIMATE3D_GUI)
  a3d_add_unit_test(app_gui_commands_test
    SOURCES gui_commands_test.cpp project_commands_test.cpp frame_pacing_test.cpp parts_panel_test.cpp
            clip_list_test.cpp
            keymap_test.cpp operators_test.cpp viewport_look_test.cpp render_context_test.cpp
    LIBS a3d_gui a3d_postgres_server)
  # Checks a screenshot shows something: the size asked for, many colours, a lit model in the
  # viewport. Used by the GUI tests and handy by hand.
  add_executable(image_check image_check.cpp)
  target_link_libraries(image_check PRIVATE a3d_media a3d_warnings)

  set(screenshot_dir "${CMAKE_BINARY_DIR}/test-output")
  set(run_gui "${CMAKE_CURRENT_SOURCE_DIR}/run_under_xvfb.sh")
  # a3d_outputs_of(PRODUCER FILES file... [CHECKS test...]): PRODUCER writes FILES, which the
  # CHECKS read. The files are removed first (a setup test of PRODUCER's), and the checks
  # need PRODUCER as a fixture: they run only after it ran and passed in the same ctest run
  # (ctest adds it when only a check is asked for), so no check reads a file an earlier run
  # left behind. DEPENDS alone only orders tests that happen to run together.
  function(a3d_outputs_of producer)
    cmake_parse_arguments(arg "" "" "FILES;CHECKS" ${ARGN})
    add_test(NAME ${producer}_removes_old_outputs COMMAND ${CMAKE_COMMAND} -E rm -rf ${arg_FILES})
    set_tests_properties(${producer}_removes_old_outputs PROPERTIES
      FIXTURES_SETUP ${producer}_clean LABELS gui)
    set_property(TEST ${producer} APPEND PROPERTY FIXTURES_REQUIRED ${producer}_clean)
    if(arg_CHECKS)
      set_property(TEST ${producer} APPEND PROPERTY FIXTURES_SETUP ${producer}_outputs)
      set_property(TEST ${arg_CHECKS} APPEND PROPERTY FIXTURES_REQUIRED ${producer}_outputs)
    endif()
  endfunction()
  # A pass pattern makes ctest ignore the exit code, so every pattern ends in the exit code the
  # wrapper prints (run_under_xvfb.sh: "exit code N"), and a command of several steps ends with
  # this, the exit code of them all (the first that failed).
  set(all_steps "; echo \"all steps: exit code $?\"")
  add_test(NAME gui_screenshot_shows_the_lit_sample
    COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d>
            open "${ANIMATE3D_TEST_DATA_DIR}/meshes/elephant.off"
            --screenshot "${screenshot_dir}/elephant.png" --frames 4 --size 1280x800)
  add_test(NAME gui_screenshot_is_not_blank
    COMMAND image_check "${screenshot_dir}/elephant.png" --size 1280x800)
  a3d_outputs_of(gui_screenshot_shows_the_lit_sample FILES "${screenshot_dir}/elephant.png"
                 CHECKS gui_screenshot_is_not_blank)
  add_test(NAME gui_rig_screenshot_shows_the_skeleton
    COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d>
            open "${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off" --rig --overlay control
            --screenshot "${screenshot_dir}/man-rig.png" --frames 2 --size 1280x800)
  set_tests_properties(gui_rig_screenshot_shows_the_skeleton PROPERTIES PASS_REGULAR_EXPRESSION "screenshot .*man-rig.png.*exit code 0")
  add_test(NAME gui_rig_screenshot_draws_bones COMMAND image_check "${screenshot_dir}/man-rig.png" --size 1280x800 --skeleton)
  a3d_outputs_of(gui_rig_screenshot_shows_the_skeleton FILES "${screenshot_dir}/man-rig.png"
                 CHECKS gui_rig_screenshot_draws_bones)
  # A game file (MilkShape 3D, through assimp) opens and rigs in the window like an OFF file.
  add_test(NAME gui_scene_file_opens_and_rigs
    COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d>
            open "${ANIMATE3D_ASSIMP_MODELS}/MS3D/Wuson.ms3d" --rig --overlay control,xray
            --screenshot "${screenshot_dir}/wuson-rig.png" --frames 2 --size 1280x800)
  set_tests_properties(gui_scene_file_opens_and_rigs PROPERTIES PASS_REGULAR_EXPRESSION "screenshot .*wuson-rig.png.*exit code 0")
  add_test(NAME gui_scene_file_rig_draws_bones COMMAND image_check "${screenshot_dir}/wuson-rig.png" --size 1280x800 --skeleton)
  a3d_outputs_of(gui_scene_file_opens_and_rigs FILES "${screenshot_dir}/wuson-rig.png"
                 CHECKS gui_scene_file_rig_draws_bones)
  # The Reeb-graph baseline drawn beside the model, in a picture of the 3D view alone.
  add_test(NAME gui_graph_overlay_shows_the_reeb_graph
    COMMAND sh -c "$<TARGET_FILE:animate3d> mrg '${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off' --graph-out '${screenshot_dir}/eight-mrg.obj' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off' --graph '${screenshot_dir}/eight-mrg.obj' --overlay graph,xray --viewport-only --screenshot '${screenshot_dir}/eight-mrg.png' --frames 2 --size 1280x800")
  set_tests_properties(gui_graph_overlay_shows_the_reeb_graph PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot .*eight-mrg.png.*exit code 0")
  add_test(NAME gui_graph_overlay_draws_the_graph COMMAND image_check "${screenshot_dir}/eight-mrg.png" --graph)
  a3d_outputs_of(gui_graph_overlay_shows_the_reeb_graph
                 FILES "${screenshot_dir}/eight-mrg.obj" "${screenshot_dir}/eight-mrg.png"
                 CHECKS gui_graph_overlay_draws_the_graph)
  # The hip joint limb6_1 starts the thigh's bone: red on the thigh, blue on the rest of the
  # body. limb6_1 is the name `animate3d rig man.off` gives man.off's right hip at the default
  # settings (read from the names it prints); change it here when the pipeline names the
  # man's joints differently.
  add_test(NAME gui_weight_heat_map_of_the_selected_joint
    COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d>
            open "${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off" --rig --select limb6_1 --overlay weights
            --viewport-only --screenshot "${screenshot_dir}/man-weights.png" --frames 2 --size 1280x800)
  set_tests_properties(gui_weight_heat_map_of_the_selected_joint PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot .*man-weights.png.*exit code 0")
  add_test(NAME gui_weight_heat_map_is_warm_and_cold COMMAND image_check "${screenshot_dir}/man-weights.png" --heat)
  a3d_outputs_of(gui_weight_heat_map_of_the_selected_joint FILES "${screenshot_dir}/man-weights.png"
                 CHECKS gui_weight_heat_map_is_warm_and_cold)
  add_test(NAME gui_select_of_an_unknown_joint_exits_2
    COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d>
            open "${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off" --rig --select no_such_joint
            --viewport-only --screenshot "${screenshot_dir}/man-no-joint.png" --frames 2)
  set_tests_properties(gui_select_of_an_unknown_joint_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "no joint named 'no_such_joint'.*exit code 2")
  add_test(NAME gui_opens_the_bundled_sample_with_no_arguments
    COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d>
            --screenshot "${screenshot_dir}/sample.png" --frames 2)
  set_tests_properties(gui_opens_the_bundled_sample_with_no_arguments PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot .*sample.png.*exit code 0")
  # The sample is a rigged character: its bones are drawn.
  add_test(NAME gui_bundled_sample_shows_its_rig
    COMMAND image_check "${screenshot_dir}/sample.png" --skeleton)
  a3d_outputs_of(gui_opens_the_bundled_sample_with_no_arguments FILES "${screenshot_dir}/sample.png"
                 CHECKS gui_bundled_sample_shows_its_rig)
  add_test(NAME gui_screenshot_of_an_unreadable_mesh_exits_2
    COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d>
            open "${ANIMATE3D_TEST_DATA_DIR}/badinput/invalid.off" --screenshot "${screenshot_dir}/bad.png")
  set_tests_properties(gui_screenshot_of_an_unreadable_mesh_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "invalid.off:6:.*exit code 2")
  # The bundled sample plays its loop: two frames of it, a bend apart, are two pictures.
  foreach(frame 1 13)
    add_test(NAME gui_sample_shows_frame_${frame}
      COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d>
              --frame ${frame} --viewport-only --screenshot "${screenshot_dir}/sample-frame-${frame}.png"
              --frames 2 --size 1280x800)
    set_tests_properties(gui_sample_shows_frame_${frame} PROPERTIES
      PASS_REGULAR_EXPRESSION "screenshot .*sample-frame-${frame}.png.*exit code 0" TIMEOUT 120 LABELS gui)
  endforeach()
  add_test(NAME gui_sample_frames_differ
    COMMAND image_check "${screenshot_dir}/sample-frame-13.png" --differs "${screenshot_dir}/sample-frame-1.png")
  foreach(frame 1 13)
    a3d_outputs_of(gui_sample_shows_frame_${frame} FILES "${screenshot_dir}/sample-frame-${frame}.png"
                   CHECKS gui_sample_frames_differ)
  endforeach()
  # A clip that cannot be read: file and line on stderr, exit code 2.
  add_test(NAME gui_screenshot_with_an_unreadable_animation_exits_2
    COMMAND sh -c "printf 'Animate3D2 1 keyframes\\nframe_rate 24\\nrange 1 10\\nextrapolation sideways\\n' > '${screenshot_dir}/bad.a3d' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${CMAKE_SOURCE_DIR}/assets/elephant.off' --skel '${CMAKE_SOURCE_DIR}/assets/elephant.skel' --weights '${CMAKE_SOURCE_DIR}/assets/elephant.weights' --anim '${screenshot_dir}/bad.a3d' --screenshot '${screenshot_dir}/bad-anim.png'")
  set_tests_properties(gui_screenshot_with_an_unreadable_animation_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "bad.a3d:4:.*exit code 2" TIMEOUT 120 LABELS gui)
  set_tests_properties(gui_screenshot_shows_the_lit_sample gui_opens_the_bundled_sample_with_no_arguments
                       gui_screenshot_of_an_unreadable_mesh_exits_2 gui_rig_screenshot_shows_the_skeleton
                       gui_graph_overlay_shows_the_reeb_graph gui_weight_heat_map_of_the_selected_joint
                       gui_select_of_an_unknown_joint_exits_2
                       PROPERTIES TIMEOUT 120 LABELS gui)

  # Scripts of user actions drive the real window: rig, select, pose, key, fix the rig, undo.
  set(scripts "${CMAKE_CURRENT_SOURCE_DIR}/scripts")
  add_test(NAME gui_script_poses_and_keys
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${scripts}/pose_and_key.txt' --size 1400x900")
  set_tests_properties(gui_script_poses_and_keys PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-selected.png.*exit code 0")
  add_test(NAME gui_script_screenshot_shows_the_posed_skeleton
    COMMAND image_check "${screenshot_dir}/script-posed.png" --size 1400x900 --skeleton)
  add_test(NAME gui_script_screenshot_shows_the_selection
    COMMAND image_check "${screenshot_dir}/script-selected.png" --skeleton --selected)
  # limb6_2: the knee pose_and_key.txt keys (the name `animate3d rig man.off` gives it at the
  # default settings; the script says how to change it).
  add_test(NAME gui_script_saves_the_keyed_clip
    COMMAND sh -c "$<TARGET_FILE:animate3d> anim info '${screenshot_dir}/script-knee.a3d'${all_steps}")
  set_tests_properties(gui_script_saves_the_keyed_clip PROPERTIES
    PASS_REGULAR_EXPRESSION "limb6_2.*all steps: exit code 0")
  a3d_outputs_of(gui_script_poses_and_keys
                 FILES "${screenshot_dir}/script-posed.png" "${screenshot_dir}/script-selected.png"
                       "${screenshot_dir}/script-knee.a3d"
                 CHECKS gui_script_screenshot_shows_the_posed_skeleton
                        gui_script_screenshot_shows_the_selection gui_script_saves_the_keyed_clip)
  # Several clips and motion import over keys (tests/app/scripts/clips.txt): Apply asks, each
  # answer and each clip-list change is one step Undo takes back; the screenshots are the
  # user guide's.
  add_test(NAME gui_script_keeps_keyed_clips_through_motion_import
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && cp '${ANIMATE3D_TEST_DATA_DIR}/motion/01_01.bvh' . && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${scripts}/clips.txt' --size 1400x900")
  set_tests_properties(gui_script_keeps_keyed_clips_through_motion_import PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-motion-choice.png.*screenshot script-clips.png.*exit code 0")
  add_test(NAME gui_script_clip_screenshots_show_the_window
    COMMAND sh -c "$<TARGET_FILE:image_check> '${screenshot_dir}/script-motion-choice.png' --size 1400x900 && $<TARGET_FILE:image_check> '${screenshot_dir}/script-clips.png' --size 1400x900 --skeleton${all_steps}")
  set_tests_properties(gui_script_clip_screenshots_show_the_window PROPERTIES
    PASS_REGULAR_EXPRESSION "all steps: exit code 0")
  # The window's export of those clips read by Blender's importer: an action for each.
  add_test(NAME gltf_blender_has_an_action_for_every_clip_the_window_exports
    COMMAND blender -b --factory-startup --python-exit-code 1
            --python "${CMAKE_CURRENT_SOURCE_DIR}/blender_clips_check.py" --
            "${screenshot_dir}/script-clips.glb" knee:48:24 01_01:2752:120 "knee copy:48:24")
  set_tests_properties(gltf_blender_has_an_action_for_every_clip_the_window_exports PROPERTIES
    PASS_REGULAR_EXPRESSION "3 clips, an action for each: ok" TIMEOUT 180 LABELS gltf)
  a3d_outputs_of(gui_script_keeps_keyed_clips_through_motion_import
                 FILES "${screenshot_dir}/script-motion-choice.png" "${screenshot_dir}/script-clips.png"
                       "${screenshot_dir}/script-clips.glb"
                 CHECKS gui_script_clip_screenshots_show_the_window
                        gltf_blender_has_an_action_for_every_clip_the_window_exports)
  # The File menu's actions from a script, through the operators the menus run: the sample
  # saved as a project and recorded (its loop: 48 frames at 24 fps), the Properties of a
  # selected joint and F3's search in screenshots.
  add_test(NAME gui_script_runs_the_menus_operators
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && rm -rf script-ops.a3dproj script-ops.avi && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> --script '${scripts}/operators.txt' && test -f script-ops.a3dproj/manifest.json && ${CMAKE_CURRENT_SOURCE_DIR}/check_avi.sh script-ops.avi mpeg4 48 24/1 320 240 && $<TARGET_FILE:image_check> script-properties.png && $<TARGET_FILE:image_check> script-search.png${all_steps}")
  set_tests_properties(gui_script_runs_the_menus_operators PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-search.png.*check_avi: script-ops.avi: avi.*all steps: exit code 0"
    TIMEOUT 180 LABELS gui)
  a3d_outputs_of(gui_script_runs_the_menus_operators
                 FILES "${screenshot_dir}/script-ops.a3dproj" "${screenshot_dir}/script-ops.avi"
                       "${screenshot_dir}/script-properties.png" "${screenshot_dir}/script-search.png")
  add_test(NAME gui_script_fixes_the_rig
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${scripts}/fix_rig.txt' --size 1400x900")
  set_tests_properties(gui_script_fixes_the_rig PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-rest.png.*exit code 0")
  # At rest, with the renamed knee selected: the bones and the knee's weights as a heat map.
  add_test(NAME gui_script_rest_shows_bones_and_the_knee_weights
    COMMAND image_check "${screenshot_dir}/script-rest.png" --skeleton --heat)
  a3d_outputs_of(gui_script_fixes_the_rig FILES "${screenshot_dir}/script-rest.png"
                 CHECKS gui_script_rest_shows_bones_and_the_knee_weights)
  add_test(NAME gui_logs_the_first_frame_after_start
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/cow.off' --script '${scripts}/first_frame.txt' --size 1280x800")
  set_tests_properties(gui_logs_the_first_frame_after_start PROPERTIES
    PASS_REGULAR_EXPRESSION "cow.off: 2904 vertices, 5804 faces, .* read in [0-9]+ ms.*first frame: [0-9]+ ms after start.*exit code 0"
    TIMEOUT 120 LABELS gui)
  add_test(NAME gui_script_paced_as_for_a_user
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${scripts}/paced_rig.txt' --size 1400x900")
  set_tests_properties(gui_script_paced_as_for_a_user PROPERTIES
    PASS_REGULAR_EXPRESSION "44 joints.*installed [0-9]+ ms after it started.*screenshot script-paced.png.*exit code 0")
  add_test(NAME gui_script_paced_screenshot_shows_the_skeleton
    COMMAND image_check "${screenshot_dir}/script-paced.png" --skeleton)
  a3d_outputs_of(gui_script_paced_as_for_a_user FILES "${screenshot_dir}/script-paced.png"
                 CHECKS gui_script_paced_screenshot_shows_the_skeleton)
  # The Parts list on a model of 18 parts (assimp's spider): the body chosen by hand, rigged,
  # the roles and bones checked, and a part highlighted in the viewport.
  add_test(NAME gui_script_chooses_the_body_parts
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_ASSIMP_MODELS}/FBX/spider.fbx' --script '${scripts}/parts.txt' --size 1400x900")
  set_tests_properties(gui_script_chooses_the_body_parts PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-parts-hover.png.*screenshot script-parts.png.*exit code 0")
  add_test(NAME gui_script_highlights_the_hovered_part
    COMMAND image_check "${screenshot_dir}/script-parts-hover.png" --highlight
            --differs "${screenshot_dir}/script-parts-plain.png")
  add_test(NAME gui_script_parts_screenshot_shows_the_skeleton
    COMMAND image_check "${screenshot_dir}/script-parts.png" --size 1400x900 --skeleton)
  a3d_outputs_of(gui_script_chooses_the_body_parts
                 FILES "${screenshot_dir}/script-parts-hover.png" "${screenshot_dir}/script-parts-plain.png"
                       "${screenshot_dir}/script-parts.png"
                 CHECKS gui_script_highlights_the_hovered_part
                        gui_script_parts_screenshot_shows_the_skeleton)
  # View > Up Axis: man.off stands on Z as found from its feet; choosing Y lays it on its back.
  add_test(NAME gui_script_stands_the_model_on_its_up_axis
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${scripts}/up_axis.txt' --size 1400x900")
  set_tests_properties(gui_script_stands_the_model_on_its_up_axis PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-up-y.png.*exit code 0")
  add_test(NAME gui_script_up_axis_screenshot_stands_upright
    COMMAND image_check "${screenshot_dir}/script-up-z.png" --upright
            --differs "${screenshot_dir}/script-up-y.png")
  # Refused for the reason asked about, not for any failure (a missing file fails too).
  add_test(NAME gui_script_y_up_screenshot_lies_down
    COMMAND sh -c "$<TARGET_FILE:image_check> '${screenshot_dir}/script-up-y.png' --upright${all_steps}")
  set_tests_properties(gui_script_y_up_screenshot_lies_down PROPERTIES
    PASS_REGULAR_EXPRESSION "script-up-y.png: no upright figure.*all steps: exit code 1")
  a3d_outputs_of(gui_script_stands_the_model_on_its_up_axis
                 FILES "${screenshot_dir}/script-up-z.png" "${screenshot_dir}/script-up-y.png"
                 CHECKS gui_script_up_axis_screenshot_stands_upright
                        gui_script_y_up_screenshot_lies_down)
  # View > Shading on an OBJ whose .mtl gives JPEG textures: material shading draws them,
  # solid does not, and the rigged, posed surface stays textured.
  add_test(NAME gui_script_material_shading_draws_textures
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_ASSIMP_MODELS}/OBJ/spider.obj' --script '${scripts}/material_shading.txt' --size 1400x900")
  set_tests_properties(gui_script_material_shading_draws_textures PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-shading-posed.png.*exit code 0")
  add_test(NAME gui_script_material_screenshot_is_textured
    COMMAND image_check "${screenshot_dir}/script-shading-material.png" --textured
            --differs "${screenshot_dir}/script-shading-solid.png")
  add_test(NAME gui_script_posed_material_screenshot_is_textured_and_moved
    COMMAND image_check "${screenshot_dir}/script-shading-posed.png" --textured
            --differs "${screenshot_dir}/script-shading-material.png")
  add_test(NAME gui_script_solid_screenshot_is_not_textured
    COMMAND sh -c "$<TARGET_FILE:image_check> '${screenshot_dir}/script-shading-solid.png' --textured${all_steps}")
  set_tests_properties(gui_script_solid_screenshot_is_not_textured PROPERTIES
    PASS_REGULAR_EXPRESSION "script-shading-solid.png: no textured surface.*all steps: exit code 1")
  a3d_outputs_of(gui_script_material_shading_draws_textures
                 FILES "${screenshot_dir}/script-shading-solid.png"
                       "${screenshot_dir}/script-shading-material.png"
                       "${screenshot_dir}/script-shading-posed.png"
                 CHECKS gui_script_material_screenshot_is_textured
                        gui_script_posed_material_screenshot_is_textured_and_moved
                        gui_script_solid_screenshot_is_not_textured)
  # A package made from the textured OBJ, opened with the source folder out of reach (a copy
  # of the model that is removed once packed): material shading still finds its textures.
  add_test(NAME gui_project_package_keeps_the_obj_textures
    COMMAND sh -c "rm -rf '${screenshot_dir}/textured-src' '${screenshot_dir}/textured.a3dproj' && mkdir -p '${screenshot_dir}/textured-src' && cp ${ANIMATE3D_ASSIMP_MODELS}/OBJ/spider.* ${ANIMATE3D_ASSIMP_MODELS}/OBJ/*.jpg '${screenshot_dir}/textured-src/' && cd '${screenshot_dir}' && $<TARGET_FILE:animate3d> project new textured-src/spider.obj --out textured.a3dproj && rm -rf textured-src && printf 'shading material\\nscreenshot script-package-material.png viewport\\n' > package-script.txt && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open textured.a3dproj --script package-script.txt --size 1400x900 && $<TARGET_FILE:image_check> script-package-material.png --textured${all_steps}")
  set_tests_properties(gui_project_package_keeps_the_obj_textures PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-package-material.png.*all steps: exit code 0"
    TIMEOUT 120 LABELS gui)
  # Joint labels and the naming presets as the Pipeline panel applies them, undoable.
  add_test(NAME gui_script_names_joints_from_their_labels
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${scripts}/joint_names.txt' --size 1400x900")
  set_tests_properties(gui_script_names_joints_from_their_labels PROPERTIES
    PASS_REGULAR_EXPRESSION "exit code 0")
  # The Pipeline panel's Template: the rig conformed to Mixamo's and then Unreal's skeleton.
  add_test(NAME gui_script_rigs_to_an_engine_template
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && rm -f script-template.png && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${scripts}/rig_template.txt' --size 1400x900 && $<TARGET_FILE:image_check> script-template.png${all_steps}")
  set_tests_properties(gui_script_rigs_to_an_engine_template PROPERTIES
    PASS_REGULAR_EXPRESSION "all steps: exit code 0")
  # File > Import Motion from a script: the CMU capture read, one row of the mapping changed,
  # applied and played on the rig the window made; paused before the screenshot so it shows
  # frame 700 however slowly a loaded machine draws (the 120 fps clip would walk out of view).
  add_test(NAME gui_script_imports_motion_capture
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && rm -f script-motion.png && printf 'rig\\nwait\\nimport-motion ${ANIMATE3D_TEST_DATA_DIR}/motion/01_01.bvh\\nmotion-source limb4_2 none\\napply-motion\\nexpect keys limb6_2 2752\\npause\\nframe 700\\nview all\\nscreenshot script-motion.png viewport\\n' > motion-script.txt && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script motion-script.txt --size 1400x900 && $<TARGET_FILE:image_check> script-motion.png${all_steps}")
  set_tests_properties(gui_script_imports_motion_capture PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-motion.png.*exit code 0.*all steps: exit code 0"
    FAIL_REGULAR_EXPRESSION "looks blank|looks empty|exit code [1-9]")
  # File > Import Motion from an animated scene file: the Wuson's walk picked among its clips
  # and applied on the Wuson rig the window made (the screenshot mid-stride); then a human
  # capture, whose body plan is not the Wuson's, applied only when forced.
  add_test(NAME gui_script_imports_a_scene_files_clip
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && rm -f script-scene-motion.png && printf 'rig\\nwait\\nimport-motion ${ANIMATE3D_ASSIMP_MODELS}/X/Testwuson.X\\nmotion-clip Wuson_Walk\\napply-motion\\nexpect keys root 109\\npause\\nframe 50\\nview all\\nscreenshot script-scene-motion.png viewport\\nimport-motion ${ANIMATE3D_TEST_DATA_DIR}/motion/01_01.bvh\\napply-motion force\\nmotion-choice replace\\nexpect keys root 2752\\nundo\\nexpect keys root 109\\nexpect clips Testwuson\\n' > scene-motion-script.txt && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_ASSIMP_MODELS}/MS3D/Wuson.ms3d' --script scene-motion-script.txt --size 1400x900 && $<TARGET_FILE:image_check> script-scene-motion.png${all_steps}")
  set_tests_properties(gui_script_imports_a_scene_files_clip PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-scene-motion.png.*exit code 0.*all steps: exit code 0"
    FAIL_REGULAR_EXPRESSION "looks blank|looks empty|exit code [1-9]")
  # A rigged game character: the file's own skeleton drawn beside ours.
  add_test(NAME gui_script_shows_the_artist_skeleton
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_ASSIMP_MODELS}/X/BCN_Epileptic.X' --script '${scripts}/artist_skeleton.txt' --size 1400x900")
  set_tests_properties(gui_script_shows_the_artist_skeleton PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-no-artist.png.*exit code 0")
  add_test(NAME gui_script_artist_screenshot_shows_both_skeletons
    COMMAND image_check "${screenshot_dir}/script-artist.png" --artist --skeleton)
  # Refused for the reason asked about, not for any failure (a missing file fails too).
  add_test(NAME gui_script_artist_overlay_turns_off
    COMMAND sh -c "$<TARGET_FILE:image_check> '${screenshot_dir}/script-no-artist.png' --artist${all_steps}")
  set_tests_properties(gui_script_artist_overlay_turns_off PROPERTIES
    PASS_REGULAR_EXPRESSION "script-no-artist.png: no artist skeleton drawn.*all steps: exit code 1")
  a3d_outputs_of(gui_script_shows_the_artist_skeleton
                 FILES "${screenshot_dir}/script-artist.png" "${screenshot_dir}/script-no-artist.png"
                       "${screenshot_dir}/guide-artist.png"
                 CHECKS gui_script_artist_screenshot_shows_both_skeletons
                        gui_script_artist_overlay_turns_off)
  add_test(NAME gui_script_with_a_bad_line_exits_2
    COMMAND sh -c "printf 'rig\\nfly away\\n' > '${screenshot_dir}/bad-script.txt' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${screenshot_dir}/bad-script.txt'")
  set_tests_properties(gui_script_with_a_bad_line_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "bad-script.txt:2: unknown command 'fly'.*exit code 2")
  add_test(NAME gui_script_with_a_failed_expect_exits_2
    COMMAND sh -c "printf 'rig\\nwait\\nexpect joints 99\\nquit\\n' > '${screenshot_dir}/expect-script.txt' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${screenshot_dir}/expect-script.txt'")
  set_tests_properties(gui_script_with_a_failed_expect_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "expect-script.txt:3: expected 99 joints, there are 44.*exit code 2")
  add_test(NAME gui_script_refusing_a_cycle_exits_2
    COMMAND sh -c "printf 'rig\\nwait\\nreparent root limb6_1\\n' > '${screenshot_dir}/cycle-script.txt' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${screenshot_dir}/cycle-script.txt'")
  set_tests_properties(gui_script_refusing_a_cycle_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "cycle-script.txt:3: Cannot parent root to limb6_1: .*cycle.*exit code 2")
  # Joints are deleted in the rest pose only, whoever asks: a script is refused as the X key and
  # the Rig menu are, with the same reason.
  add_test(NAME gui_script_deleting_a_joint_when_posed_exits_2
    COMMAND sh -c "printf 'rig\\nwait\\ndelete-joint limb6_3\\n' > '${screenshot_dir}/posed-delete-script.txt' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open '${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off' --script '${screenshot_dir}/posed-delete-script.txt'")
  set_tests_properties(gui_script_deleting_a_joint_when_posed_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "posed-delete-script.txt:3: Joints are deleted in the rest pose.*exit code 2")
  set_tests_properties(gui_script_poses_and_keys gui_script_fixes_the_rig
                       gui_script_paced_as_for_a_user gui_script_chooses_the_body_parts
                       gui_script_with_a_bad_line_exits_2 gui_script_with_a_failed_expect_exits_2
                       gui_script_refusing_a_cycle_exits_2 gui_script_deleting_a_joint_when_posed_exits_2
                       gui_script_stands_the_model_on_its_up_axis
                       gui_script_shows_the_artist_skeleton gui_script_names_joints_from_their_labels
                       gui_script_imports_motion_capture gui_script_material_shading_draws_textures
                       PROPERTIES TIMEOUT 120 LABELS gui)

  # The Record dialog's commands, step by step, in a hidden window's OpenGL context.
  add_executable(app_record_command_test record_command_test.cpp)
  target_link_libraries(app_record_command_test PRIVATE a3d_test_main a3d_gui a3d_warnings)
  add_test(NAME app_record_command_test
    COMMAND ${run_gui} "${screenshot_dir}/record-test" $<TARGET_FILE:app_record_command_test>)
  set_tests_properties(app_record_command_test PROPERTIES
    PASS_REGULAR_EXPRESSION "Status: SUCCESS.*exit code 0" TIMEOUT 120 LABELS gui)

  # `animate3d render`: a project of the sample (its loop: 48 frames at 24 fps) and a bare
  # mesh's turntable, read back with ffprobe and ffmpeg by check_avi.sh.
  set(check_avi "${CMAKE_CURRENT_SOURCE_DIR}/check_avi.sh")
  set(assets "${CMAKE_SOURCE_DIR}/assets")
  add_test(NAME render_records_a_project
    COMMAND sh -c "rm -rf '${screenshot_dir}/render-sample.a3dproj' && $<TARGET_FILE:animate3d> project new '${assets}/elephant.off' --skel '${assets}/elephant.skel' --weights '${assets}/elephant.weights' --anim '${assets}/elephant.a3d' -o '${screenshot_dir}/render-sample.a3dproj' && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> render '${screenshot_dir}/render-sample.a3dproj' -o '${screenshot_dir}/render-sample.avi' --size 320x240")
  set_tests_properties(render_records_a_project PROPERTIES
    PASS_REGULAR_EXPRESSION "render-sample.avi: 48 frames.*exit code 0" TIMEOUT 180 LABELS gui)
  add_test(NAME render_project_avi_is_what_was_asked
    COMMAND ${check_avi} "${screenshot_dir}/render-sample.avi" mpeg4 48 24/1 320 240)
  a3d_outputs_of(render_records_a_project FILES "${screenshot_dir}/render-sample.avi"
                 CHECKS render_project_avi_is_what_was_asked)
  # `batch --preview avi`: each asset's package recorded by `animate3d render` in a child,
  # with the render options batch passes on.
  # As on a farm node: no display and no X server; each preview draws through EGL.
  add_test(NAME batch_records_a_preview_per_asset
    COMMAND sh -c "rm -rf '${screenshot_dir}/batch-preview' && env -u DISPLAY $<TARGET_FILE:animate3d> batch '${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off' '${ANIMATE3D_TEST_DATA_DIR}/meshes/femur.off' -o '${screenshot_dir}/batch-preview' --preview avi --size 96x64 --fps 12 --codec ffv1 --view front --skeleton; echo \"exit code $?\"")
  set_tests_properties(batch_records_a_preview_per_asset PROPERTIES
    PASS_REGULAR_EXPRESSION "2 ok, 0 skipped, 0 failed.*exit code 0" TIMEOUT 180 LABELS gui)
  add_test(NAME batch_preview_avi_is_what_was_asked
    COMMAND ${check_avi} "${screenshot_dir}/batch-preview/femur/femur.avi" ffv1 48 12/1 96 64)
  a3d_outputs_of(batch_records_a_preview_per_asset FILES "${screenshot_dir}/batch-preview"
                 CHECKS batch_preview_avi_is_what_was_asked)
  add_test(NAME render_records_a_turntable_of_a_bare_mesh
    COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d> render
            "${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off" -o "${screenshot_dir}/turntable.avi"
            --size 160x120 --frames 1:24)
  set_tests_properties(render_records_a_turntable_of_a_bare_mesh PROPERTIES
    PASS_REGULAR_EXPRESSION "turntable.avi: 24 frames.*exit code 0" TIMEOUT 180 LABELS gui)
  add_test(NAME render_turntable_frames_differ
    COMMAND ${check_avi} "${screenshot_dir}/turntable.avi" mpeg4 24 24/1 160 120)
  a3d_outputs_of(render_records_a_turntable_of_a_bare_mesh FILES "${screenshot_dir}/turntable.avi"
                 CHECKS render_turntable_frames_differ)
  # Without a display `render` draws through EGL, with no X server at all; its frames are
  # those Xvfb's GLX draws, to within what software rasterisers differ by. The sample's loop
  # with its skeleton drawn, and a game file's turntable (MilkShape, through assimp).
  add_executable(pixel_difference pixel_difference.cpp)
  target_link_libraries(pixel_difference PRIVATE a3d_warnings)
  set(render_headless_check "${CMAKE_CURRENT_SOURCE_DIR}/render_headless_check.sh"
      $<TARGET_FILE:animate3d> $<TARGET_FILE:pixel_difference> ${run_gui} "${screenshot_dir}/headless")
  add_test(NAME render_without_a_display_draws_the_frames_xvfb_draws
    COMMAND ${render_headless_check} elephant "${assets}/elephant.off" --skel "${assets}/elephant.skel"
            --weights "${assets}/elephant.weights" --anim "${assets}/elephant.a3d" --skeleton --size 320x240)
  add_test(NAME render_without_a_display_draws_a_game_file_as_xvfb_does
    COMMAND ${render_headless_check} wuson "${ANIMATE3D_ASSIMP_MODELS}/MS3D/Wuson.ms3d"
            --size 240x180 --frames 1:24)
  set_tests_properties(render_without_a_display_draws_the_frames_xvfb_draws
                       render_without_a_display_draws_a_game_file_as_xvfb_does PROPERTIES
    PASS_REGULAR_EXPRESSION "mean absolute difference .*exit code 0" TIMEOUT 240 LABELS gui)
  # Where neither EGL platform can start (here: no EGL vendor library), `render` says so for
  # each, exits 3 and leaves no file.
  add_test(NAME render_without_any_opengl_names_each_platform
    COMMAND sh -c "rm -f '${screenshot_dir}/no-opengl.avi'; env -u DISPLAY __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json $<TARGET_FILE:animate3d> render '${assets}/elephant.off' -o '${screenshot_dir}/no-opengl.avi' --frames 1:4; echo \"exit code $?\"; test -e '${screenshot_dir}/no-opengl.avi' && echo 'a file was left'")
  set_tests_properties(render_without_any_opengl_names_each_platform PROPERTIES
    PASS_REGULAR_EXPRESSION "cannot start OpenGL off screen: EGL \\(surfaceless\\): .*; EGL \\(device\\): .*exit code 3"
    FAIL_REGULAR_EXPRESSION "a file was left" LABELS gui)
  # `render`'s exit codes come from the one mapping every command goes through: a mesh that
  # cannot be read is bad input (2), an output that cannot be made cannot be written (3), and
  # Ctrl-C while recording is a cancel (5); none leaves a file.
  add_test(NAME render_exit_code_2_for_a_mesh_it_cannot_read
    COMMAND sh -c "rm -f '${screenshot_dir}/bad-input.avi'; env -u DISPLAY $<TARGET_FILE:animate3d> render '${ANIMATE3D_TEST_DATA_DIR}/badinput/invalid.off' -o '${screenshot_dir}/bad-input.avi'; echo \"exit code $?\"; test -e '${screenshot_dir}/bad-input.avi' && echo 'a file was left'")
  set_tests_properties(render_exit_code_2_for_a_mesh_it_cannot_read PROPERTIES
    PASS_REGULAR_EXPRESSION "animate3d: [^\n]*invalid.off[^\n]*\n.*exit code 2"
    FAIL_REGULAR_EXPRESSION "a file was left" LABELS gui)
  add_test(NAME render_exit_code_3_for_an_output_it_cannot_write
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && touch '${screenshot_dir}/a-file' && env -u DISPLAY LIBGL_ALWAYS_SOFTWARE=1 $<TARGET_FILE:animate3d> render '${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off' -o '${screenshot_dir}/a-file/out.avi' --size 64x48 --frames 1:2; echo \"exit code $?\"")
  set_tests_properties(render_exit_code_3_for_an_output_it_cannot_write PROPERTIES
    PASS_REGULAR_EXPRESSION "animate3d: [^\n]*a-file/out.avi[^\n]*\n.*exit code 3" LABELS gui)
  add_test(NAME render_exit_code_5_when_stopped_by_ctrl_c
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/render_cancel_check.sh" "${screenshot_dir}/cancel"
            $<TARGET_FILE:animate3d> "${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off")
  set_tests_properties(render_exit_code_5_when_stopped_by_ctrl_c PROPERTIES
    PASS_REGULAR_EXPRESSION "animate3d: render stopped by Interrupt \\(signal 2\\) after [0-9]+ of 20000 frames; nothing was written to [^\n]*cancelled.avi\n.*exit code 5"
    FAIL_REGULAR_EXPRESSION "left: " TIMEOUT 180 LABELS gui)

  # Start-up: the heavy libraries are dlopen'ed where they are needed (engine/shared_library.h)
  # and never mapped by the commands that do not need them, as the dynamic loader's own log
  # (LD_DEBUG=files) shows for the process and the children it forks.
  set(lazy_check "${CMAKE_CURRENT_SOURCE_DIR}/lazy_libraries_check.sh" "${screenshot_dir}/lazy")
  set(ffmpeg_libraries "libavformat.so.59 libavcodec.so.59 libavutil.so.57 libswscale.so.6")
  set(window_libraries "libglfw.so.3 libGL.so.1 libEGL.so.1 libX11.so.6")
  set(crypto_libraries "libcrypto.so.3 libpq.so.5")
  set(heavy_libraries "${ffmpeg_libraries} libassimp.so.5 ${window_libraries} ${crypto_libraries}")
  add_test(NAME startup_version_maps_no_heavy_library
    COMMAND ${lazy_check} version "${heavy_libraries}" "" $<TARGET_FILE:animate3d> --version)
  add_test(NAME startup_info_maps_no_heavy_library
    COMMAND ${lazy_check} info "${heavy_libraries}" ""
            $<TARGET_FILE:animate3d> info "${ANIMATE3D_TEST_DATA_DIR}/meshes/cow.off")
  add_test(NAME startup_rig_maps_no_heavy_library
    COMMAND ${lazy_check} rig "${heavy_libraries}" ""
            $<TARGET_FILE:animate3d> rig "${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off"
            --out "${screenshot_dir}/lazy/rig")
  add_test(NAME startup_render_loads_ffmpeg_for_the_video
    COMMAND env -u DISPLAY LIBGL_ALWAYS_SOFTWARE=1
            ${lazy_check} render "libassimp.so.5 libglfw.so.3 libpq.so.5"
            "${ffmpeg_libraries} libGL.so.1 libEGL.so.1"
            $<TARGET_FILE:animate3d> render "${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off"
            -o "${screenshot_dir}/lazy/eight.avi" --size 64x48 --frames 1:2)
  add_test(NAME startup_window_loads_glfw_and_opengl
    COMMAND ${run_gui} "${screenshot_dir}" ${lazy_check} window
            "${ffmpeg_libraries} libassimp.so.5 ${crypto_libraries}"
            "libglfw.so.3 libGL.so.1 libX11.so.6"
            $<TARGET_FILE:animate3d> open "${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off"
            --screenshot "${screenshot_dir}/lazy/window.png" --frames 2 --size 320x240)
  add_test(NAME startup_scene_import_loads_assimp
    COMMAND ${lazy_check} scene "${ffmpeg_libraries} ${window_libraries} ${crypto_libraries}"
            "libassimp.so.5"
            $<TARGET_FILE:animate3d> info "${ANIMATE3D_ASSIMP_MODELS}/MS3D/Wuson.ms3d")
  # glTF is read in this process by the engine's own reader: no assimp.
  add_test(NAME startup_gltf_read_maps_no_assimp
    COMMAND ${lazy_check} gltf "${heavy_libraries}" ""
            $<TARGET_FILE:animate3d> info "${ANIMATE3D_ASSIMP_MODELS}/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb")
  add_test(NAME startup_batch_loads_libcrypto_for_its_digests
    COMMAND sh -c "rm -rf '${screenshot_dir}/lazy/batch' && '${CMAKE_CURRENT_SOURCE_DIR}/lazy_libraries_check.sh' '${screenshot_dir}/lazy' batch '${ffmpeg_libraries} libassimp.so.5 ${window_libraries}' libcrypto.so.3 $<TARGET_FILE:animate3d> batch '${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off' -o '${screenshot_dir}/lazy/batch'")
  # Where FFmpeg is missing (here: libavcodec hidden under an empty file, in a mount namespace
  # of the test's own), `render` names the library and the file, exits 3 and leaves no file.
  add_test(NAME startup_render_without_ffmpeg_names_the_library
    COMMAND unshare -rm sh -c "mkdir -p '${screenshot_dir}/lazy' && rm -f '${screenshot_dir}/lazy/no-ffmpeg.avi'; mount --bind /dev/null \"$(readlink -f \"$(ldconfig -p | awk '/libavcodec.so.59 /{print $NF; exit}')\")\" || exit 9; env -u DISPLAY LIBGL_ALWAYS_SOFTWARE=1 $<TARGET_FILE:animate3d> render '${ANIMATE3D_TEST_DATA_DIR}/meshes/eight.off' -o '${screenshot_dir}/lazy/no-ffmpeg.avi' --size 64x48 --frames 1:2; echo \"exit code $?\"; test -e '${screenshot_dir}/lazy/no-ffmpeg.avi' && echo 'a file was left'")
  set_tests_properties(startup_render_without_ffmpeg_names_the_library PROPERTIES
    PASS_REGULAR_EXPRESSION "no-ffmpeg.avi: cannot load libavcodec.so.59, which writing a video needs: .*exit code 3"
    FAIL_REGULAR_EXPRESSION "a file was left" LABELS gui)
  set_tests_properties(startup_version_maps_no_heavy_library startup_info_maps_no_heavy_library
                       startup_rig_maps_no_heavy_library startup_render_loads_ffmpeg_for_the_video
                       startup_window_loads_glfw_and_opengl startup_scene_import_loads_assimp
                       startup_gltf_read_maps_no_assimp
                       startup_batch_loads_libcrypto_for_its_digests
                       PROPERTIES PASS_REGULAR_EXPRESSION "maps [0-9]+ libraries.*exit code 0"
                       TIMEOUT 120 LABELS gui)

  # The Record dialog and the recovery offer, as the user sees them.
  add_test(NAME gui_record_dialog_screenshot
    COMMAND ${run_gui} "${screenshot_dir}" $<TARGET_FILE:animate3d> --dialog record --pause
            --screenshot "${screenshot_dir}/record-dialog.png" --frames 3 --size 1400x900)
  set_tests_properties(gui_record_dialog_screenshot PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot .*record-dialog.png.*exit code 0" TIMEOUT 120 LABELS gui)
  add_test(NAME gui_record_dialog_shows_a_dialog
    COMMAND image_check "${screenshot_dir}/record-dialog.png" --size 1400x900 --dialog)
  a3d_outputs_of(gui_record_dialog_screenshot FILES "${screenshot_dir}/record-dialog.png"
                 CHECKS gui_record_dialog_shows_a_dialog)
  # File > Preferences with a team library's location that a hand-written settings.json names.
  set(preferences_run "${screenshot_dir}/preferences-run")
  add_test(NAME gui_preferences_dialog_screenshot
    COMMAND sh -c "rm -rf '${preferences_run}' && mkdir -p '${preferences_run}/config/animate3d' && printf '{\"library\": \"postgresql://studio@db.example/characters\"}' > '${preferences_run}/config/animate3d/settings.json' && A3D_GUI_STATE='${preferences_run}' ${run_gui} '${preferences_run}' $<TARGET_FILE:animate3d> open '${assets}/elephant.off' --dialog preferences --screenshot '${screenshot_dir}/preferences-dialog.png' --frames 3 --size 1400x900")
  set_tests_properties(gui_preferences_dialog_screenshot PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot .*preferences-dialog.png.*exit code 0"
    FAIL_REGULAR_EXPRESSION "settings.json: ignored" TIMEOUT 120 LABELS gui)
  add_test(NAME gui_preferences_dialog_shows_a_dialog
    COMMAND image_check "${screenshot_dir}/preferences-dialog.png" --size 1400x900 --dialog)
  a3d_outputs_of(gui_preferences_dialog_screenshot FILES "${screenshot_dir}/preferences-dialog.png"
                 CHECKS gui_preferences_dialog_shows_a_dialog)
  # A recovery package left by a run that did not exit cleanly (made here by hand).
  set(recovery "${screenshot_dir}/recovery-run/data/animate3d/recovery")
  add_test(NAME gui_recovery_offer_screenshot
    COMMAND sh -c "rm -rf '${screenshot_dir}/recovery-run' && mkdir -p '${recovery}' && $<TARGET_FILE:animate3d> project new '${assets}/elephant.off' -o '${recovery}/elephant.a3dproj' && printf '{\"format\":\"animate3d_recovery\",\"version\":1,\"name\":\"elephant.a3dproj\",\"original\":\"\",\"mesh_file\":\"\",\"time\":\"2024-05-01 10:42\",\"unix_time\":1714560000}' > '${recovery}/elephant.json' && A3D_GUI_STATE='${screenshot_dir}/recovery-run' ${run_gui} '${screenshot_dir}/recovery-run' $<TARGET_FILE:animate3d> --pause --screenshot '${screenshot_dir}/recovery-offer.png' --frames 3 --size 1400x900 && test -d '${recovery}/elephant.a3dproj' && echo 'offer kept'")
  set_tests_properties(gui_recovery_offer_screenshot PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot .*recovery-offer.png.*exit code 0.*offer kept" TIMEOUT 120 LABELS gui)
  add_test(NAME gui_recovery_offer_shows_a_dialog
    COMMAND image_check "${screenshot_dir}/recovery-offer.png" --size 1400x900 --dialog)
  a3d_outputs_of(gui_recovery_offer_screenshot FILES "${screenshot_dir}/recovery-offer.png"
                 CHECKS gui_recovery_offer_shows_a_dialog)

  add_test(NAME cli_version_prints_the_version
    COMMAND sh -c "$<TARGET_FILE:animate3d> --version${all_steps}")
  set_tests_properties(cli_version_prints_the_version PROPERTIES
    PASS_REGULAR_EXPRESSION "^animate3d ${PROJECT_VERSION}.*all steps: exit code 0")
  add_test(NAME cli_info_of_an_unreadable_file_exits_2
    COMMAND sh -c "$<TARGET_FILE:animate3d> info '${ANIMATE3D_TEST_DATA_DIR}/badinput/point_cloud.obj'; echo \"exit code $?\"")
  set_tests_properties(cli_info_of_an_unreadable_file_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "point_cloud.obj: no faces: .*points only.*exit code 2")
endif()

# glTF export: the joint rests and clip conversion against our own skinning, and the round
# trip through the assimp importer (weights read with assimp itself).
pkg_check_modules(ASSIMP_FOR_TESTS REQUIRED IMPORTED_TARGET assimp)
a3d_add_unit_test(app_gltf_export_test SOURCES gltf_export_test.cpp
  LIBS a3d_app_core a3d_look_character nlohmann_json::nlohmann_json PkgConfig::ASSIMP_FOR_TESTS)

if(ANIMATE3D_GUI)
  # The export checked by real clients (docs/formats.md, "glTF 2.0 export"): the Khronos
  # glTF-Validator on every shared mesh with its rig and a clip, and Blender's importer and
  # armature deform against `animate3d pose`. node, the validator and blender come from
  # .ci/install-deps; when one is missing the test fails rather than passing unseen.
  # Where .ci/install-deps puts it: /opt/animate3d-tools, or under $HOME when /opt is closed.
  set(validator_default "/opt/animate3d-tools/node_modules/gltf-validator")
  if(NOT EXISTS "${validator_default}" AND EXISTS "$ENV{HOME}/.cache/animate3d/tools/node_modules/gltf-validator")
    set(validator_default "$ENV{HOME}/.cache/animate3d/tools/node_modules/gltf-validator")
  endif()
  set(ANIMATE3D_GLTF_VALIDATOR "${validator_default}" CACHE PATH
      "The npm package gltf-validator (installed by .ci/install-deps)")
  set(gltf_check "${CMAKE_CURRENT_SOURCE_DIR}/gltf_export_check.sh")
  set(gltf_out "${CMAKE_BINARY_DIR}/test-output/gltf")
  # One test per mesh of the named set (tests/test_data.cmake), not per file a glob finds, so
  # a missing mesh fails its test instead of taking it away unseen.
  foreach(mesh_name IN LISTS a3d_test_meshes)
    set(mesh_file "${ANIMATE3D_TEST_DATA_DIR}/meshes/${mesh_name}")
    get_filename_component(mesh "${mesh_file}" NAME_WE)
    add_test(NAME gltf_validator_accepts_${mesh}
      COMMAND ${gltf_check} validate "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
              "${CMAKE_CURRENT_SOURCE_DIR}/gltf_validate.js" "${mesh_file}")
    set_tests_properties(gltf_validator_accepts_${mesh} PROPERTIES
      ENVIRONMENT "ANIMATE3D_GLTF_VALIDATOR=${ANIMATE3D_GLTF_VALIDATOR}" TIMEOUT 120 LABELS gltf)
  endforeach()
  # Motion from an FBX without skin as Blender writes it (Mixamo's "without skin" downloads).
  add_test(NAME motion_from_blender_fbx_without_skin
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/motion_fbx_check.sh" "${CMAKE_BINARY_DIR}/test-output/motion-fbx"
            $<TARGET_FILE:animate3d> "${CMAKE_CURRENT_SOURCE_DIR}/blender_mixamo_fbx.py"
            "${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off")
  set_tests_properties(motion_from_blender_fbx_without_skin PROPERTIES
    TIMEOUT 180 LABELS gltf PASS_REGULAR_EXPRESSION "motion from the FBX without skin: ok")
  add_test(NAME gltf_blender_deforms_man_as_we_do
    COMMAND ${gltf_check} blender "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_gltf_check.py" "${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off")
  add_test(NAME gltf_blender_deforms_the_elephant_sample_as_we_do
    COMMAND ${gltf_check} blender "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_gltf_check.py" "${CMAKE_SOURCE_DIR}/assets/elephant.off"
            "${CMAKE_SOURCE_DIR}/assets/elephant.skel" "${CMAKE_SOURCE_DIR}/assets/elephant.weights"
            "${CMAKE_SOURCE_DIR}/assets/elephant.a3d")
  # man.off is Z-up (he lies on his back in a Y-up viewer): --up z stands him up in Blender.
  add_test(NAME gltf_blender_deforms_man_turned_z_up_as_we_do
    COMMAND ${gltf_check} blender "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_gltf_check.py" "${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off")
  set_tests_properties(gltf_blender_deforms_man_turned_z_up_as_we_do PROPERTIES ENVIRONMENT "A3D_EXPORT_UP=z")
  set_tests_properties(gltf_blender_deforms_man_as_we_do gltf_blender_deforms_the_elephant_sample_as_we_do
                       gltf_blender_deforms_man_turned_z_up_as_we_do
    PROPERTIES TIMEOUT 180 LABELS gltf)
  # A file's own rig (--file-rig) exported: the validator, and Blender's bones and actions.
  foreach(entry "Testwuson:X/Testwuson.X:46:3" "animation_with_skeleton:FBX/animation_with_skeleton.fbx:17:1")
    string(REPLACE ":" ";" fields "${entry}")
    list(GET fields 0 label)
    list(GET fields 1 file)
    list(GET fields 2 joints)
    list(GET fields 3 clips)
    add_test(NAME file_rig_export_passes_the_validator_and_blender_${label}
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/file_rig_check.sh" "${CMAKE_BINARY_DIR}/test-output/file-rig"
              $<TARGET_FILE:animate3d> "${CMAKE_CURRENT_SOURCE_DIR}/gltf_validate.js"
              "${ANIMATE3D_ASSIMP_MODELS}/${file}" ${joints} ${clips})
    set_tests_properties(file_rig_export_passes_the_validator_and_blender_${label} PROPERTIES
      ENVIRONMENT "ANIMATE3D_GLTF_VALIDATOR=${ANIMATE3D_GLTF_VALIDATOR}" TIMEOUT 180 LABELS gltf
      PASS_REGULAR_EXPRESSION "file rig of ${label}: ok")
  endforeach()

  # The look kept (docs/formats.md, "glTF 2.0 export"): the hand-written textured,
  # vertex-coloured, two-mesh character with its skin (tests/look_character.h), rigged by its
  # own weights, and assimp's BoxTextured sample alone, each exported as .glb and as .gltf
  # with its image beside it: the validator reports nothing, Blender finds the same meshes,
  # names, UV maps, colours and images as in the source.
  add_test(NAME gltf_look_character_written
    COMMAND make_look_character "${gltf_out}/look-character")
  set_tests_properties(gltf_look_character_written PROPERTIES FIXTURES_SETUP gltf_look_character)
  add_test(NAME gltf_look_kept_on_the_textured_two_mesh_character
    COMMAND ${gltf_check} look "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_gltf_look_check.py"
            "${gltf_out}/look-character/character.gltf"
            "${gltf_out}/look-character/character.skel" "${gltf_out}/look-character/character.weights")
  set_tests_properties(gltf_look_kept_on_the_textured_two_mesh_character PROPERTIES
    FIXTURES_REQUIRED gltf_look_character)
  add_test(NAME gltf_look_kept_on_the_embedded_image_character
    COMMAND ${gltf_check} look "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_gltf_look_check.py"
            "${gltf_out}/look-character/character.glb"
            "${gltf_out}/look-character/character.skel" "${gltf_out}/look-character/character.weights")
  set_tests_properties(gltf_look_kept_on_the_embedded_image_character PROPERTIES
    FIXTURES_REQUIRED gltf_look_character)
  add_test(NAME gltf_look_kept_on_box_textured
    COMMAND ${gltf_check} look "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_gltf_look_check.py"
            "${ANIMATE3D_ASSIMP_MODELS}/glTF2/BoxTextured-glTF/BoxTextured.gltf")
  # The whole trip of a game asset: the character's own rig and both its clips taken into a
  # project (`project new --file-rig`), the project exported, its look and clips still there.
  add_test(NAME gltf_look_and_clips_kept_through_a_project_of_the_files_rig
    COMMAND ${gltf_check} look "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_gltf_look_check.py"
            "${gltf_out}/look-character/character.gltf" --file-rig)
  set_tests_properties(gltf_look_and_clips_kept_through_a_project_of_the_files_rig PROPERTIES
    FIXTURES_REQUIRED gltf_look_character)
  set_tests_properties(gltf_look_kept_on_the_textured_two_mesh_character
                       gltf_look_kept_on_the_embedded_image_character gltf_look_kept_on_box_textured
                       gltf_look_and_clips_kept_through_a_project_of_the_files_rig
    PROPERTIES TIMEOUT 180 LABELS gltf PASS_REGULAR_EXPRESSION "look kept: ok"
               ENVIRONMENT "ANIMATE3D_GLTF_VALIDATOR=${ANIMATE3D_GLTF_VALIDATOR}")

  # Engine templates (docs/formats.md, "Engine templates"): a conformed rig passes the
  # validator on every template (man.off), and on the other bipeds of the test data (the CGAL
  # armadillo and dino, assimp's BCN_Epileptic.X and human.zae) for the Y-along Mixamo and the
  # X-along Unreal convention; Blender imports the template's bone names and deforms as we do.
  set(template_validator_tests "")
  foreach(template mixamo unreal unity vrm rigify)
    list(APPEND template_validator_tests "man.off:${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off:${template}")
  endforeach()
  foreach(template mixamo unreal)
    foreach(biped "armadillo.off:${ANIMATE3D_TEST_DATA_DIR}/meshes/armadillo.off"
                  "dino.off:${ANIMATE3D_TEST_DATA_DIR}/meshes/dino.off"
                  "BCN_Epileptic.X:${ANIMATE3D_ASSIMP_MODELS}/X/BCN_Epileptic.X"
                  "human.zae:${ANIMATE3D_ASSIMP_MODELS}/Collada/human.zae")
      list(APPEND template_validator_tests "${biped}:${template}")
    endforeach()
  endforeach()
  foreach(entry ${template_validator_tests})
    string(REPLACE ":" ";" fields "${entry}")
    list(GET fields 0 label)
    list(GET fields 1 file)
    list(GET fields 2 template)
    string(REGEX REPLACE "\\.[^.]*$" "" label "${label}")
    add_test(NAME gltf_validator_accepts_${label}_conformed_to_${template}
      COMMAND ${gltf_check} validate "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
              "${CMAKE_CURRENT_SOURCE_DIR}/gltf_validate.js" "${file}")
    set_tests_properties(gltf_validator_accepts_${label}_conformed_to_${template} PROPERTIES
      ENVIRONMENT "ANIMATE3D_GLTF_VALIDATOR=${ANIMATE3D_GLTF_VALIDATOR};A3D_EXPORT_TEMPLATE=${template}"
      TIMEOUT 120 LABELS gltf)
  endforeach()
  foreach(template mixamo unreal rigify)
    add_test(NAME gltf_blender_deforms_man_conformed_to_${template}_as_we_do
      COMMAND ${gltf_check} blender "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
              "${CMAKE_CURRENT_SOURCE_DIR}/blender_gltf_check.py" "${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off")
    set_tests_properties(gltf_blender_deforms_man_conformed_to_${template}_as_we_do PROPERTIES
      ENVIRONMENT "A3D_EXPORT_TEMPLATE=${template}" TIMEOUT 180 LABELS gltf)
  endforeach()
  # The template's rest frames turned with the rest by --up z.
  add_test(NAME gltf_blender_deforms_man_conformed_to_mixamo_turned_z_up_as_we_do
    COMMAND ${gltf_check} blender "${gltf_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_gltf_check.py" "${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off")
  set_tests_properties(gltf_blender_deforms_man_conformed_to_mixamo_turned_z_up_as_we_do PROPERTIES
    ENVIRONMENT "A3D_EXPORT_TEMPLATE=mixamo;A3D_EXPORT_UP=z" TIMEOUT 180 LABELS gltf)

  # BVH export read by Blender 3.4's BVH importer (docs/formats.md, "BVH"): one bone per joint,
  # the action over the file's frames, the bone heads where `anim joints` puts our joints.
  # man.off rigged with a clip that turns, moves and scales (position channels below the
  # root), and the bundled elephant with its loop.
  set(bvh_check "${CMAKE_CURRENT_SOURCE_DIR}/bvh_blender_check.sh")
  set(bvh_out "${CMAKE_BINARY_DIR}/test-output/bvh")
  add_test(NAME bvh_blender_reads_man_as_we_pose_him
    COMMAND ${bvh_check} "${bvh_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_bvh_check.py" "${ANIMATE3D_TEST_DATA_DIR}/meshes/man.off")
  add_test(NAME bvh_blender_reads_the_elephant_sample_as_we_pose_it
    COMMAND ${bvh_check} "${bvh_out}" $<TARGET_FILE:animate3d> $<TARGET_FILE:make_test_clip>
            "${CMAKE_CURRENT_SOURCE_DIR}/blender_bvh_check.py" "${CMAKE_SOURCE_DIR}/assets/elephant.off"
            "${CMAKE_SOURCE_DIR}/assets/elephant.skel" "${CMAKE_SOURCE_DIR}/assets/elephant.a3d")
  set_tests_properties(bvh_blender_reads_man_as_we_pose_him
                       bvh_blender_reads_the_elephant_sample_as_we_pose_it PROPERTIES
    TIMEOUT 180 LABELS gltf)

  # A project of three clips (the elephant's walk, the walk with fewer keys, and a motion
  # retargeted into it) exported by `animate3d export PROJECT`: Blender finds an action for each.
  set(clips_out "${CMAKE_BINARY_DIR}/test-output/clips")
  set(elephant_rig "--skel '${CMAKE_SOURCE_DIR}/assets/elephant.skel' --weights '${CMAKE_SOURCE_DIR}/assets/elephant.weights'")
  add_test(NAME gltf_blender_has_an_action_for_every_clip_of_a_project
    COMMAND sh -c "rm -rf '${clips_out}' && mkdir -p '${clips_out}' && cd '${clips_out}' && $<TARGET_FILE:animate3d> anim reduce '${CMAKE_SOURCE_DIR}/assets/elephant.a3d' --tolerance 0.05 -o walk.a3d && $<TARGET_FILE:animate3d> anim export-bvh '${CMAKE_SOURCE_DIR}/assets/elephant.a3d' --skel '${CMAKE_SOURCE_DIR}/assets/elephant.skel' -o trot.bvh && $<TARGET_FILE:animate3d> project new '${CMAKE_SOURCE_DIR}/assets/elephant.off' ${elephant_rig} --anim '${CMAKE_SOURCE_DIR}/assets/elephant.a3d' --anim walk.a3d -o three.a3dproj && $<TARGET_FILE:animate3d> retarget trot.bvh -o three.a3dproj && $<TARGET_FILE:animate3d> export three.a3dproj -o three.glb && blender -b --factory-startup --python-exit-code 1 --python '${CMAKE_CURRENT_SOURCE_DIR}/blender_clips_check.py' -- three.glb elephant:48:24 walk:48:24 trot:48:24${all_steps}")
  set_tests_properties(gltf_blender_has_an_action_for_every_clip_of_a_project PROPERTIES
    PASS_REGULAR_EXPRESSION "3 clips, an action for each: ok.*all steps: exit code 0"
    TIMEOUT 180 LABELS gltf)
endif()

if(ANIMATE3D_GUI)
  # File > Export glTF from a script in the real window; the Khronos validator then accepts both
  # files (node and the validator as for the export tests above).
  add_test(NAME gui_script_exports_gltf
    COMMAND sh -c "mkdir -p '${screenshot_dir}' && cd '${screenshot_dir}' && rm -f script-sample.glb script-sample-no-clip.gltf && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> --script '${scripts}/export_gltf.txt' --size 1280x800 && node '${CMAKE_CURRENT_SOURCE_DIR}/gltf_validate.js' script-sample.glb && node '${CMAKE_CURRENT_SOURCE_DIR}/gltf_validate.js' script-sample-no-clip.gltf${all_steps}")
  set_tests_properties(gui_script_exports_gltf PROPERTIES
    ENVIRONMENT "ANIMATE3D_GLTF_VALIDATOR=${ANIMATE3D_GLTF_VALIDATOR}"
    PASS_REGULAR_EXPRESSION "Exported .*script-sample.glb: 2775 vertices, 43 joints, 1 animations.*script-sample-no-clip.gltf: 0 errors, 0 warnings.*all steps: exit code 0"
    FAIL_REGULAR_EXPRESSION "exit code [1-9]|[1-9][0-9]* (errors|warnings)"
    TIMEOUT 120 LABELS gui)
  # That .glb imported again in the window: its skeleton shows beside the one rigged now.
  add_test(NAME gui_script_reimports_the_gltf_with_its_skeleton
    COMMAND sh -c "cd '${screenshot_dir}' && rm -f script-glb-artist.png && ${run_gui} '${screenshot_dir}' $<TARGET_FILE:animate3d> open script-sample.glb --script '${scripts}/reimport_gltf.txt' --size 1400x900 && $<TARGET_FILE:image_check> script-glb-artist.png --artist --skeleton${all_steps}")
  set_tests_properties(gui_script_reimports_the_gltf_with_its_skeleton PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot script-glb-artist.png.*exit code 0.*all steps: exit code 0"
    FAIL_REGULAR_EXPRESSION "exit code [1-9]|no artist skeleton|no skeleton"
    TIMEOUT 120 LABELS gui)
  # The export removes its own old files before it runs (above); the reimport needs it.
  set_tests_properties(gui_script_exports_gltf PROPERTIES FIXTURES_SETUP gui_script_exports_gltf_outputs)
  set_tests_properties(gui_script_reimports_the_gltf_with_its_skeleton PROPERTIES
    FIXTURES_REQUIRED gui_script_exports_gltf_outputs)
endif()
