# app/document/: what the window and the command line both work on, with no window and no
# command line: projects, the library's stores, settings, reports, the glTF export, the
# retarget command, batches, file listings and a file's own rig.

# The skeleton library's stores, SQLite and PostgreSQL: their own small library so that
# skeleton/ stays free of SQL (engine/, below skeleton/, cannot hold skeleton types).
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET GLOBAL sqlite3)
# libpq's header only: the library itself is opened with dlopen when a postgresql:// library is
# (libpq.h), so nothing links it.
pkg_check_modules(LIBPQ REQUIRED libpq)
add_library(a3d_store library_store.cpp skeleton_library_store.cpp postgres_library_store.cpp
                      libpq.cpp)
target_include_directories(a3d_store SYSTEM PRIVATE ${LIBPQ_INCLUDE_DIRS})
target_link_libraries(a3d_store PUBLIC a3d_skeleton PRIVATE PkgConfig::SQLITE3
                      a3d_warnings)


# a3d_media for the thumbnails, PNG files and video settings the projects and exports use.
add_library(a3d_document
  batch.cpp
  batch_slurm.cpp
  settings.cpp
  file_listing.cpp
  rig_report.cpp
  retarget_command.cpp
  project.cpp
  gltf_export.cpp
  file_rig_import.cpp
)
target_link_libraries(a3d_document PUBLIC a3d_engine a3d_media a3d_skeleton a3d_store a3d_animation
                                   nlohmann_json::nlohmann_json PRIVATE a3d_warnings)
