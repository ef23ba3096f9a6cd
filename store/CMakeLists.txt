# store/: the skeleton library's SQLite database. Its own library so skeleton/ stays free of
# SQL and engine/ (below skeleton/) need not know skeleton types.
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
add_library(a3d_store skeleton_library_store.cpp)
target_link_libraries(a3d_store PUBLIC a3d_skeleton PRIVATE PkgConfig::SQLITE3 a3d_warnings)
