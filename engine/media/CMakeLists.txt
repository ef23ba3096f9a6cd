# engine/media/ (a3d_media): PNG files, AVI video and mesh thumbnails. Its own library so that
# FFmpeg and stb (private to it) stay off the link and include lines of the engine, the skeleton
# pipeline, the animation code and their tests; whatever writes pictures or video links it.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# FFmpeg's headers only: the libraries are dlopen'ed when a video is written (ffmpeg_api.h), so
# nothing links them and commands that write no video never map them.
pkg_check_modules(FFMPEG REQUIRED libavformat libavcodec libswscale libavutil)
add_library(a3d_media
  image.cpp
  thumbnail.cpp
  ffmpeg_api.cpp
  video_encoder.cpp
)
target_include_directories(a3d_media SYSTEM PRIVATE ${FFMPEG_INCLUDE_DIRS})
target_link_libraries(a3d_media PUBLIC a3d_engine PRIVATE PkgConfig::STB a3d_warnings)
