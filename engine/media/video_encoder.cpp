#include "engine/media/video_encoder.h"

#include "engine/file_io.h"
#include "engine/media/ffmpeg_api.h"
#include "engine/shared_library.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace a3d {
namespace {

using Clock = std::chrono::steady_clock;

// FFmpeg is loaded on the first call that needs it (engine/media/ffmpeg_api.h).
const FfmpegApi& ff() {
  return ffmpeg_api();
}

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string av_message(int error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  ff().av_strerror(error, text, sizeof text);
  return text;
}

// The encoders offered, in the order the user sees them.
struct Candidate {
  const char* name;
  bool lossless;
};
constexpr Candidate kCandidates[] = {
    {"mpeg4", false}, {"msmpeg4v2", false}, {"mjpeg", false},  {"libx264", false},
    {"ffv1", true},   {"huffyuv", true},    {"utvideo", true}, {"rawvideo", true},
};

bool lossless(const std::string& name) {
  for (const Candidate& c : kCandidates)
    if (name == c.name) return c.lossless;
  return false;
}

bool avi_holds(const AVCodec* codec) {
  const AVOutputFormat* avi = ff().av_guess_format("avi", nullptr, nullptr);
  return avi && ff().avformat_query_codec(avi, codec->id, FF_COMPLIANCE_NORMAL) == 1;
}

// Lossless codecs keep RGB when they can (colours exact); the others take 4:2:0, which every
// player reads (MJPEG's full-range variant).
AVPixelFormat pixel_format_for(const AVCodec* codec, bool keep_rgb) {
  const AVPixelFormat* formats = codec->pix_fmts;
  if (!formats) return AV_PIX_FMT_YUV420P;
  // MJPEG takes limited-range 4:2:0 only with a non-standard flag; its own is full range.
  if (codec->id == AV_CODEC_ID_MJPEG) return AV_PIX_FMT_YUVJ420P;
  auto offered = [&](AVPixelFormat f) {
    for (const AVPixelFormat* p = formats; *p != AV_PIX_FMT_NONE; ++p)
      if (*p == f) return true;
    return false;
  };
  const AVPixelFormat rgb[] = {AV_PIX_FMT_BGR0, AV_PIX_FMT_BGRA, AV_PIX_FMT_RGB24, AV_PIX_FMT_BGR24,
                               AV_PIX_FMT_GBRP};
  if (keep_rgb)
    for (AVPixelFormat f : rgb)
      if (offered(f)) return f;
  for (AVPixelFormat f : {AV_PIX_FMT_YUV420P, AV_PIX_FMT_YUVJ420P})
    if (offered(f)) return f;
  return formats[0];
}

}  // namespace

std::vector<VideoCodecInfo> list_avi_codecs() {
  std::vector<VideoCodecInfo> codecs;
  for (const Candidate& c : kCandidates) {
    const AVCodec* codec = ff().avcodec_find_encoder_by_name(c.name);
    if (codec && avi_holds(codec))
      codecs.push_back({c.name, codec->long_name ? codec->long_name : c.name, c.lossless});
  }
  return codecs;
}

std::string check_video_settings(const VideoSettings& s) {
  // Without FFmpeg nothing can be encoded; said here, so that every caller (the Record
  // dialog, `render`) shows it like any other reason.
  try {
    ffmpeg_api();
  } catch (const SharedLibraryError& error) {
    return error.what();
  }
  if (s.width < 16 || s.height < 16 || s.width > 8192 || s.height > 8192)
    return "the size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
           " is out of range (16 to 8192 a side)";
  if (s.width % 2 != 0 || s.height % 2 != 0)
    return "the size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
           " must be even on both sides (video codecs halve the colour resolution)";
  if (!(s.frame_rate >= 1.0 && s.frame_rate <= 240.0)) return "the frame rate must lie in 1 to 240";
  if (s.quality < 1 || s.quality > 100) return "the quality must lie in 1 to 100";
  for (const VideoCodecInfo& c : list_avi_codecs())
    if (c.name == s.codec) return {};
  std::string known;
  for (const VideoCodecInfo& c : list_avi_codecs()) known += (known.empty() ? "" : ", ") + c.name;
  return "codec '" + s.codec + "' is not one this FFmpeg can put in an AVI (" + known + ")";
}

struct VideoEncoder::State {
  std::filesystem::path file, temporary;
  VideoSettings settings;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  SwsContext* scaler = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  int frames = 0;
  bool open = false;
  bool committed = false;
  VideoEncoderTimings timings;

  ~State() {
    // Whatever stopped the export (an error in the constructor, abort, destruction), the
    // temporary file goes: nothing half-written is left beside the target either.
    if (!committed && !temporary.empty()) {
      if (format && format->pb) ff().avio_closep(&format->pb);
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
    }
    if (scaler) ff().sws_freeContext(scaler);
    // Each guarded: a constructor that failed before FFmpeg was loaded must not load it here.
    if (frame) ff().av_frame_free(&frame);
    if (packet) ff().av_packet_free(&packet);
    if (codec) ff().avcodec_free_context(&codec);
    if (format) {
      if (format->pb) ff().avio_closep(&format->pb);
      ff().avformat_free_context(format);
    }
  }

  [[noreturn]] void fail(const std::string& what, int error) const {
    throw VideoError(file.string() + ": " + what + ": " + av_message(error));
  }

  // Sends one frame (null: flush) and writes every packet that comes out.
  void encode(AVFrame* input) {
    int result = ff().avcodec_send_frame(codec, input);
    if (result < 0) fail("the encoder refused a frame", result);
    for (;;) {
      result = ff().avcodec_receive_packet(codec, packet);
      if (result == AVERROR(EAGAIN) || result == AVERROR_EOF) return;
      if (result < 0) fail("encoding failed", result);
      ff().av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      result = ff().av_interleaved_write_frame(format, packet);
      if (result < 0) fail("cannot write", result);
    }
  }
};

VideoEncoder::VideoEncoder(const std::filesystem::path& file, const VideoSettings& settings)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.file = file;
  s.settings = settings;
  try {
    ffmpeg_api();
  } catch (const SharedLibraryError& error) {
    throw VideoError(file.string() + ": " + error.what());
  }
  if (const std::string problem = check_video_settings(settings); !problem.empty())
    throw VideoError(file.string() + ": " + problem);
  try {
    s.temporary = reserve_temporary_beside(file);
  } catch (const FileError& error) {
    throw VideoError(error.what());
  }
  int result = ff().avformat_alloc_output_context2(&s.format, nullptr, "avi", s.temporary.c_str());
  if (result < 0 || !s.format) s.fail("cannot start an AVI file", result);
  const AVCodec* codec = ff().avcodec_find_encoder_by_name(settings.codec.c_str());
  s.stream = ff().avformat_new_stream(s.format, nullptr);
  s.codec = ff().avcodec_alloc_context3(codec);
  s.frame = ff().av_frame_alloc();
  s.packet = ff().av_packet_alloc();
  if (!s.stream || !s.codec || !s.frame || !s.packet) s.fail("out of memory", AVERROR(ENOMEM));

  const AVRational rate = ff().av_d2q(settings.frame_rate, 100000);
  s.codec->width = settings.width;
  s.codec->height = settings.height;
  s.codec->time_base = av_inv_q(rate);
  s.codec->framerate = rate;
  s.codec->pix_fmt = pixel_format_for(codec, lossless(settings.codec));
  // AVI has no field for reordered frames: B-frames would play out of order in some players.
  s.codec->max_b_frames = 0;
  s.codec->gop_size = std::max(1, int(std::lround(settings.frame_rate)));
  if (!lossless(settings.codec)) {
    if (settings.codec == "libx264") {
      ff().av_opt_set_int(s.codec->priv_data, "crf",
                          std::lround(51.0 * (100 - settings.quality) / 99.0), 0);
      ff().av_opt_set(s.codec->priv_data, "preset", "fast", 0);
    } else {
      // MPEG-4, MS MPEG-4 and MJPEG: a fixed quantiser from 2 (best) to 31 (smallest).
      s.codec->flags |= AV_CODEC_FLAG_QSCALE;
      s.codec->global_quality =
          FF_QP2LAMBDA * int(std::lround(2.0 + 29.0 * (100 - settings.quality) / 99.0));
    }
  }
  if (s.format->oformat->flags & AVFMT_GLOBALHEADER) s.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  result = ff().avcodec_open2(s.codec, codec, nullptr);
  if (result < 0) s.fail("cannot open the " + settings.codec + " encoder", result);
  result = ff().avcodec_parameters_from_context(s.stream->codecpar, s.codec);
  if (result < 0) s.fail("cannot describe the stream", result);
  s.stream->time_base = s.codec->time_base;
  s.stream->avg_frame_rate = rate;

  s.frame->format = s.codec->pix_fmt;
  s.frame->width = settings.width;
  s.frame->height = settings.height;
  result = ff().av_frame_get_buffer(s.frame, 0);
  if (result < 0) s.fail("out of memory", result);
  s.scaler = ff().sws_getContext(settings.width, settings.height, AV_PIX_FMT_RGBA, settings.width,
                                 settings.height, s.codec->pix_fmt, SWS_BILINEAR, nullptr, nullptr,
                                 nullptr);
  if (!s.scaler) s.fail("cannot convert RGBA frames", AVERROR(EINVAL));

  result = ff().avio_open(&s.format->pb, s.temporary.c_str(), AVIO_FLAG_WRITE);
  if (result < 0) s.fail("cannot write", result);
  result = ff().avformat_write_header(s.format, nullptr);
  if (result < 0) s.fail("cannot write the AVI header", result);
  s.open = true;
}

VideoEncoder::~VideoEncoder() {
  if (state_ && state_->open) abort();
}

void VideoEncoder::add_frame(const std::uint8_t* rgba) {
  State& s = *state_;
  if (!s.open) throw VideoError(s.file.string() + ": the video is already closed");
  auto start = Clock::now();
  int result = ff().av_frame_make_writable(s.frame);
  if (result < 0) s.fail("out of memory", result);
  const std::uint8_t* source[1] = {rgba};
  const int stride[1] = {4 * s.settings.width};
  ff().sws_scale(s.scaler, source, stride, 0, s.settings.height, s.frame->data, s.frame->linesize);
  s.frame->pts = s.frames;
  s.frame->quality = s.codec->global_quality;  // the fixed quantiser is read per frame
  s.timings.conversion_ms += ms_since(start);
  start = Clock::now();
  s.encode(s.frame);
  s.timings.encoding_ms += ms_since(start);
  ++s.frames;
}

void VideoEncoder::finish() {
  State& s = *state_;
  if (!s.open) throw VideoError(s.file.string() + ": the video is already closed");
  try {
    const auto start = Clock::now();
    s.encode(nullptr);  // every frame still inside the encoder comes out
    const int result = ff().av_write_trailer(s.format);
    if (result < 0) s.fail("cannot write the AVI index", result);
    ff().avio_closep(&s.format->pb);
    s.timings.encoding_ms += ms_since(start);
    commit_temporary(s.temporary, s.file);
    s.committed = true;
    s.open = false;
  } catch (const FileError& error) {
    abort();
    throw VideoError(error.what());
  } catch (...) {
    abort();
    throw;
  }
}

void VideoEncoder::abort() {
  State& s = *state_;
  s.open = false;
  if (s.format && s.format->pb) ff().avio_closep(&s.format->pb);
  std::error_code ignored;
  std::filesystem::remove(s.temporary, ignored);
}

int VideoEncoder::frames_written() const {
  return state_->frames;
}

const VideoEncoderTimings& VideoEncoder::timings() const {
  return state_->timings;
}

}  // namespace a3d
