// The FFmpeg functions the video encoder calls, loaded from libavformat.so.59,
// libavcodec.so.59, libavutil.so.57 and libswscale.so.6 the first time a video is written or
// its codecs are listed: no other command maps FFmpeg and its chain of codec libraries. The
// headers still give the structures' layouts and the macros, which the versioned sonames
// guarantee match. Private to a3d_media (video_encoder.cpp).
#pragma once

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace a3d {

#define A3D_FFMPEG_FUNCTION(name) decltype(&::name) name = nullptr
struct FfmpegApi {
  // libavutil
  A3D_FFMPEG_FUNCTION(av_strerror);
  A3D_FFMPEG_FUNCTION(av_d2q);
  A3D_FFMPEG_FUNCTION(av_opt_set_int);
  A3D_FFMPEG_FUNCTION(av_opt_set);
  A3D_FFMPEG_FUNCTION(av_frame_alloc);
  A3D_FFMPEG_FUNCTION(av_frame_free);
  A3D_FFMPEG_FUNCTION(av_frame_get_buffer);
  A3D_FFMPEG_FUNCTION(av_frame_make_writable);
  // libavcodec
  A3D_FFMPEG_FUNCTION(avcodec_find_encoder_by_name);
  A3D_FFMPEG_FUNCTION(avcodec_alloc_context3);
  A3D_FFMPEG_FUNCTION(avcodec_free_context);
  A3D_FFMPEG_FUNCTION(avcodec_open2);
  A3D_FFMPEG_FUNCTION(avcodec_parameters_from_context);
  A3D_FFMPEG_FUNCTION(avcodec_send_frame);
  A3D_FFMPEG_FUNCTION(avcodec_receive_packet);
  A3D_FFMPEG_FUNCTION(av_packet_alloc);
  A3D_FFMPEG_FUNCTION(av_packet_free);
  A3D_FFMPEG_FUNCTION(av_packet_rescale_ts);
  // libavformat
  A3D_FFMPEG_FUNCTION(av_guess_format);
  A3D_FFMPEG_FUNCTION(avformat_query_codec);
  A3D_FFMPEG_FUNCTION(avformat_alloc_output_context2);
  A3D_FFMPEG_FUNCTION(avformat_free_context);
  A3D_FFMPEG_FUNCTION(avformat_new_stream);
  A3D_FFMPEG_FUNCTION(avformat_write_header);
  A3D_FFMPEG_FUNCTION(av_interleaved_write_frame);
  A3D_FFMPEG_FUNCTION(av_write_trailer);
  A3D_FFMPEG_FUNCTION(avio_open);
  A3D_FFMPEG_FUNCTION(avio_closep);
  // libswscale
  A3D_FFMPEG_FUNCTION(sws_getContext);
  A3D_FFMPEG_FUNCTION(sws_scale);
  A3D_FFMPEG_FUNCTION(sws_freeContext);
};
#undef A3D_FFMPEG_FUNCTION

// The four libraries, opened and bound on the first call (thread-safe; a failed load is tried
// again on the next call). Throws SharedLibraryError (ErrorKind::kCannotWrite: the video cannot
// be written) naming the library or function that is missing.
const FfmpegApi& ffmpeg_api();

}  // namespace a3d
