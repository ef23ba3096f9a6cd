# Engine unit tests: mesh reading and writing, the mesh report, crash-safe file writes.
a3d_add_unit_test(engine_mesh_io_test SOURCES mesh_io_test.cpp obj_look_test.cpp LIBS a3d_engine)
a3d_add_unit_test(engine_mesh_corruption_test SOURCES mesh_corruption_test.cpp LIBS a3d_engine)
a3d_add_unit_test(engine_mesh_test SOURCES mesh_test.cpp LIBS a3d_engine)
a3d_add_unit_test(engine_mesh_report_test SOURCES mesh_report_test.cpp LIBS a3d_engine)
a3d_add_unit_test(engine_file_io_test SOURCES file_io_test.cpp LIBS a3d_engine)
# camera_test.cpp belongs to the render work; the camera is plain math in a3d_engine.
a3d_add_unit_test(engine_camera_test SOURCES camera_test.cpp LIBS a3d_engine)
a3d_add_unit_test(engine_mesh_queries_test SOURCES mesh_queries_test.cpp LIBS a3d_engine)
a3d_add_unit_test(engine_mesh_repair_test SOURCES mesh_repair_test.cpp mesh_cleanup_test.cpp LIBS a3d_engine)
a3d_add_unit_test(engine_worker_test SOURCES worker_test.cpp LIBS a3d_engine)
# Libraries loaded on first use (FFmpeg, assimp, libcrypto): the errors when one is missing.
a3d_add_unit_test(engine_shared_library_test SOURCES shared_library_test.cpp LIBS a3d_engine)
a3d_add_unit_test(engine_text_file_test SOURCES text_file_test.cpp line_graph_test.cpp LIBS a3d_engine)
# AVI export, checked with ffprobe (Debian package ffmpeg, a test dependency only).
a3d_add_unit_test(engine_video_encoder_test SOURCES video_encoder_test.cpp LIBS a3d_media nlohmann_json::nlohmann_json)
# Scene formats through assimp, on the rigged characters of Debian's assimp-testmodels.
a3d_add_unit_test(engine_scene_import_test SOURCES scene_import_test.cpp LIBS a3d_engine)
# glTF in our own process against assimp's reading of the same files.
a3d_add_unit_test(engine_gltf_import_test SOURCES gltf_import_test.cpp LIBS a3d_engine a3d_look_character)
# Which way is up: what the file says, else the guess from the shape.
a3d_add_unit_test(engine_up_axis_test SOURCES up_axis_test.cpp LIBS a3d_engine)
