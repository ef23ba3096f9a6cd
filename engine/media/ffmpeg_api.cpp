#include "engine/media/ffmpeg_api.h"

#include "engine/shared_library.h"

namespace a3d {
namespace {

constexpr const char* kNeededFor = "writing a video";

FfmpegApi load_ffmpeg() {
  FfmpegApi api;
  // Dependencies first: libavformat's own loading would find its libavcodec anyway, but opening
  // them in this order names the library that is actually missing.
  const SharedLibrary util("libavutil.so.57", kNeededFor, ErrorKind::kCannotWrite);
  const SharedLibrary scale("libswscale.so.6", kNeededFor, ErrorKind::kCannotWrite);
  const SharedLibrary codec("libavcodec.so.59", kNeededFor, ErrorKind::kCannotWrite);
  const SharedLibrary format("libavformat.so.59", kNeededFor, ErrorKind::kCannotWrite);
#define A3D_BIND(library, name) library.bind(api.name, #name)
  A3D_BIND(util, av_strerror);
  A3D_BIND(util, av_d2q);
  A3D_BIND(util, av_opt_set_int);
  A3D_BIND(util, av_opt_set);
  A3D_BIND(util, av_frame_alloc);
  A3D_BIND(util, av_frame_free);
  A3D_BIND(util, av_frame_get_buffer);
  A3D_BIND(util, av_frame_make_writable);
  A3D_BIND(codec, avcodec_find_encoder_by_name);
  A3D_BIND(codec, avcodec_alloc_context3);
  A3D_BIND(codec, avcodec_free_context);
  A3D_BIND(codec, avcodec_open2);
  A3D_BIND(codec, avcodec_parameters_from_context);
  A3D_BIND(codec, avcodec_send_frame);
  A3D_BIND(codec, avcodec_receive_packet);
  A3D_BIND(codec, av_packet_alloc);
  A3D_BIND(codec, av_packet_free);
  A3D_BIND(codec, av_packet_rescale_ts);
  A3D_BIND(format, av_guess_format);
  A3D_BIND(format, avformat_query_codec);
  A3D_BIND(format, avformat_alloc_output_context2);
  A3D_BIND(format, avformat_free_context);
  A3D_BIND(format, avformat_new_stream);
  A3D_BIND(format, avformat_write_header);
  A3D_BIND(format, av_interleaved_write_frame);
  A3D_BIND(format, av_write_trailer);
  A3D_BIND(format, avio_open);
  A3D_BIND(format, avio_closep);
  A3D_BIND(scale, sws_getContext);
  A3D_BIND(scale, sws_scale);
  A3D_BIND(scale, sws_freeContext);
#undef A3D_BIND
  return api;
}

}  // namespace

const FfmpegApi& ffmpeg_api() {
  static const FfmpegApi api = load_ffmpeg();
  return api;
}

}  // namespace a3d
