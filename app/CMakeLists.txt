add_subdirectory(document)

# The parts of the application that need no window: the command line (cli/), the log, the
# viewport's overlay names; over the document layer the window uses too.
add_library(a3d_app_core
  cli/cli.cpp
  viewport_overlays.cpp
  cli/cli_helpers.cpp
  cli/cli_mesh.cpp
  cli/cli_anim.cpp
  cli/cli_library.cpp
  cli/cli_window.cpp
  cli/cli_batch.cpp
  cli/cli_batch_slurm.cpp
  app_log.cpp
)
target_link_libraries(a3d_app_core PUBLIC a3d_document a3d_engine a3d_media a3d_skeleton a3d_store a3d_animation nlohmann_json::nlohmann_json PRIVATE a3d_warnings)
target_compile_definitions(a3d_app_core PRIVATE ANIMATE3D_VERSION="${PROJECT_VERSION}")

if(ANIMATE3D_GUI)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  pkg_check_modules(GLFW REQUIRED glfw3)
  # EGL (glvnd's libEGL) for `render` without a display; GLFW 3.3 has no display-less platform.
  find_package(OpenGL REQUIRED COMPONENTS EGL)
  # The window, as a library so its commands (open, rig) can be tested without one; a3d_media
  # for its video export and screenshots.
  add_library(a3d_gui STATIC
    gui/application.cpp
    gui/document_commands.cpp
    gui/edit_commands.cpp
    gui/document_history.cpp
    gui/clip_list.cpp
    gui/frame_pacing.cpp
    gui/script.cpp
    gui/viewport_tools.cpp
    gui/panels.cpp
    gui/widgets.cpp
    gui/menu_bar.cpp
    gui/operators.cpp
    gui/keymap.cpp
    gui/shortcuts.cpp
    gui/viewport_uploads.cpp
    gui/viewport_panel.cpp
    gui/outliner_panel.cpp
    gui/pipeline_panel.cpp
    gui/timeline_panel.cpp
    gui/log_panel.cpp
    gui/file_browser.cpp
    gui/video_export.cpp
    gui/render_command.cpp
    gui/render_context.cpp
    gui/window_libraries.cpp
    gui/project_commands.cpp
    gui/project_dialogs.cpp
    gui/record_dialog.cpp
    gui/gltf_dialog.cpp
    gui/preferences_dialog.cpp
    gui/motion_import.cpp
    gui/library_panel.cpp
    gui/parts_panel.cpp
  )
  # GLFW's and EGL's headers only: both are dlopen'ed when a window or an off-screen context is
  # made (gui/window_libraries.h).
  target_include_directories(a3d_gui SYSTEM PUBLIC ${GLFW_INCLUDE_DIRS})
  target_link_libraries(a3d_gui PUBLIC a3d_app_core a3d_store a3d_render a3d_media PkgConfig::IMGUI
                                       Threads::Threads ${CMAKE_DL_LIBS} PRIVATE a3d_warnings)
  add_executable(animate3d main.cpp)
  target_link_libraries(animate3d PRIVATE a3d_gui a3d_warnings)
  install(TARGETS animate3d RUNTIME DESTINATION bin)
endif()
