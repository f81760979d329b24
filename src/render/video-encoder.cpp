#include "think2sing/render/video-encoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <vector>

#include "think2sing/core/error.h"
#include "think2sing/core/log.h"

namespace t2s {
namespace {

// av_err2str is a C compound literal; this is its C++ form.
std::string av_error_text(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof(buf));
  return buf;
}

void check(int code, const char* what) {
  if (code < 0) throw InternalError(std::string("video encoder: ") + what + ": " + av_error_text(code));
}

}  // namespace

struct VideoEncoder::Impl {
  VideoEncoderSettings settings;
  AVFormatContext* format = nullptr;
  AVCodecContext* video = nullptr;
  AVCodecContext* audio = nullptr;
  AVStream* video_stream = nullptr;
  AVStream* audio_stream = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* video_frame = nullptr;
  AVFrame* audio_frame = nullptr;
  AVPacket* packet = nullptr;
  std::int64_t frames = 0;         // video pts
  std::int64_t samples = 0;        // audio samples received
  std::int64_t audio_pts = 0;      // audio samples sent to the encoder
  std::vector<float> pending;      // audio samples not yet a whole encoder frame
  bool finished = false;

  ~Impl() {
    if (format && format->pb) avio_closep(&format->pb);
    avformat_free_context(format);
    avcodec_free_context(&video);
    avcodec_free_context(&audio);
    sws_freeContext(sws);
    av_frame_free(&video_frame);
    av_frame_free(&audio_frame);
    av_packet_free(&packet);
  }

  // Sends `frame` (nullptr = flush) and writes every packet the encoder has ready.
  void encode(AVCodecContext* codec, AVStream* stream, AVFrame* frame) {
    check(avcodec_send_frame(codec, frame), "cannot encode a frame");
    for (;;) {
      const int r = avcodec_receive_packet(codec, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      check(r, "cannot encode a frame");
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(format, packet), "cannot write a packet");
    }
  }

  void send_audio_frame(const float* data, int count) {
    check(av_frame_make_writable(audio_frame), "cannot allocate an audio frame");
    audio_frame->nb_samples = count;
    std::copy_n(data, count, reinterpret_cast<float*>(audio_frame->data[0]));
    audio_frame->pts = audio_pts;
    audio_pts += count;
    encode(audio, audio_stream, audio_frame);
  }
};

VideoEncoder::VideoEncoder(const std::filesystem::path& path, const VideoEncoderSettings& s)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.settings = s;
  // libav's own chatter (x264's statistics, the muxer's passes) only with --verbose; its errors
  // reach the user through our exceptions.
  av_log_set_level(log_level() >= LogLevel::kDebug ? AV_LOG_INFO : AV_LOG_QUIET);
  if (s.width <= 0 || s.height <= 0 || s.width % 2 || s.height % 2) {
    throw UserError("video size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                    " must be positive and even (H.264, yuv420p)");
  }
  if (s.fps <= 0) throw UserError("video frame rate must be positive");
  check(avformat_alloc_output_context2(&m.format, nullptr, "mp4", path.c_str()), "cannot set up the MP4 muxer");
  const bool global_header = (m.format->oformat->flags & AVFMT_GLOBALHEADER) != 0;

  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (!h264) throw InternalError("video encoder: this libavcodec has no libx264 H.264 encoder");
  m.video = avcodec_alloc_context3(h264);
  m.video->width = s.width;
  m.video->height = s.height;
  m.video->time_base = AVRational{1, s.fps};
  m.video->framerate = AVRational{s.fps, 1};
  m.video->pix_fmt = AV_PIX_FMT_YUV420P;
  m.video->gop_size = 2 * s.fps;  // a key frame every 2 s: quick seeking in a browser
  m.video->thread_count = s.threads;
  // swscale's default RGB -> YUV matrix is BT.601, limited range; say so in the stream.
  m.video->colorspace = AVCOL_SPC_SMPTE170M;
  m.video->color_range = AVCOL_RANGE_MPEG;
  m.video->color_primaries = AVCOL_PRI_BT709;
  m.video->color_trc = AVCOL_TRC_IEC61966_2_1;
  if (global_header) m.video->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  check(av_opt_set(m.video->priv_data, "preset", s.preset.c_str(), 0), "unknown x264 preset");
  check(av_opt_set(m.video->priv_data, "crf", std::to_string(s.crf).c_str(), 0), "bad x264 crf");
  check(avcodec_open2(m.video, h264, nullptr), "cannot open the H.264 encoder");
  m.video_stream = avformat_new_stream(m.format, nullptr);
  if (!m.video_stream) throw InternalError("video encoder: cannot add a video stream");
  m.video_stream->time_base = m.video->time_base;
  m.video_stream->avg_frame_rate = m.video->framerate;
  check(avcodec_parameters_from_context(m.video_stream->codecpar, m.video), "cannot describe the video stream");

  m.video_frame = av_frame_alloc();
  m.video_frame->format = AV_PIX_FMT_YUV420P;
  m.video_frame->width = s.width;
  m.video_frame->height = s.height;
  check(av_frame_get_buffer(m.video_frame, 0), "cannot allocate a video frame");
  m.sws = sws_getContext(s.width, s.height, AV_PIX_FMT_RGB24, s.width, s.height, AV_PIX_FMT_YUV420P,
                         SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
  if (!m.sws) throw InternalError("video encoder: cannot set up RGB -> YUV conversion");

  if (s.audio_sample_rate > 0) {
    const AVCodec* aac = avcodec_find_encoder_by_name("aac");
    if (!aac) throw InternalError("video encoder: this libavcodec has no AAC encoder");
    m.audio = avcodec_alloc_context3(aac);
    m.audio->sample_fmt = AV_SAMPLE_FMT_FLTP;
    m.audio->sample_rate = s.audio_sample_rate;
    av_channel_layout_default(&m.audio->ch_layout, 1);
    m.audio->bit_rate = s.audio_bitrate;
    m.audio->time_base = AVRational{1, s.audio_sample_rate};
    if (global_header) m.audio->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    check(avcodec_open2(m.audio, aac, nullptr), "cannot open the AAC encoder");
    m.audio_stream = avformat_new_stream(m.format, nullptr);
    if (!m.audio_stream) throw InternalError("video encoder: cannot add an audio stream");
    m.audio_stream->time_base = m.audio->time_base;
    check(avcodec_parameters_from_context(m.audio_stream->codecpar, m.audio), "cannot describe the audio stream");
    m.audio_frame = av_frame_alloc();
    m.audio_frame->format = m.audio->sample_fmt;
    m.audio_frame->sample_rate = m.audio->sample_rate;
    m.audio_frame->nb_samples = m.audio->frame_size;
    check(av_channel_layout_copy(&m.audio_frame->ch_layout, &m.audio->ch_layout), "cannot set the channel layout");
    check(av_frame_get_buffer(m.audio_frame, 0), "cannot allocate an audio frame");
  }

  m.packet = av_packet_alloc();
  check(avio_open(&m.format->pb, path.c_str(), AVIO_FLAG_WRITE), ("cannot open '" + path.string() + "'").c_str());
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);
  const int r = avformat_write_header(m.format, &options);
  av_dict_free(&options);
  check(r, "cannot write the MP4 header");
}

VideoEncoder::~VideoEncoder() = default;

void VideoEncoder::write_frame(const RgbImage& frame) {
  Impl& m = *impl_;
  if (m.finished) throw InternalError("video encoder: write_frame after finish");
  if (frame.width != m.settings.width || frame.height != m.settings.height) {
    throw InternalError("video encoder: frame is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                        ", the video " + std::to_string(m.settings.width) + "x" + std::to_string(m.settings.height));
  }
  check(av_frame_make_writable(m.video_frame), "cannot allocate a video frame");
  const std::uint8_t* src[1] = {frame.pixels.data()};
  const int stride[1] = {frame.width * 3};
  sws_scale(m.sws, src, stride, 0, frame.height, m.video_frame->data, m.video_frame->linesize);
  m.video_frame->pts = m.frames++;
  m.encode(m.video, m.video_stream, m.video_frame);
}

void VideoEncoder::write_audio(const float* samples, std::size_t count) {
  Impl& m = *impl_;
  if (!m.audio) throw InternalError("video encoder: write_audio without an audio track");
  if (m.finished) throw InternalError("video encoder: write_audio after finish");
  m.samples += static_cast<std::int64_t>(count);
  m.pending.insert(m.pending.end(), samples, samples + count);
  const auto frame = static_cast<std::size_t>(m.audio->frame_size);
  std::size_t used = 0;
  for (; m.pending.size() - used >= frame; used += frame) m.send_audio_frame(m.pending.data() + used, static_cast<int>(frame));
  m.pending.erase(m.pending.begin(), m.pending.begin() + static_cast<std::ptrdiff_t>(used));
}

void VideoEncoder::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  if (m.audio) {
    if (!m.pending.empty()) {
      // The last frame may be short when the encoder allows it; otherwise pad it with silence.
      const bool small_last = (m.audio->codec->capabilities & AV_CODEC_CAP_SMALL_LAST_FRAME) != 0;
      if (!small_last) m.pending.resize(static_cast<std::size_t>(m.audio->frame_size), 0.0f);
      m.send_audio_frame(m.pending.data(), static_cast<int>(m.pending.size()));
      m.pending.clear();
    }
    m.encode(m.audio, m.audio_stream, nullptr);
  }
  m.encode(m.video, m.video_stream, nullptr);
  check(av_write_trailer(m.format), "cannot finish the MP4 file");
  check(avio_closep(&m.format->pb), "cannot close the MP4 file");
  m.finished = true;
}

std::int64_t VideoEncoder::frames_written() const { return impl_->frames; }
std::int64_t VideoEncoder::audio_samples_written() const { return impl_->samples; }

}  // namespace t2s
