# The skeleton library's SQLite file, concurrency and refusal of foreign files included.
a3d_add_unit_test(store_skeleton_library_test SOURCES skeleton_library_store_test.cpp LIBS a3d_store)
