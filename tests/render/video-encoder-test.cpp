// The MP4 writer: files that libavformat reopens with the streams, sizes and frame counts written.
#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <cmath>

#include "test-support.h"
#include "think2sing/core/error.h"
#include "think2sing/render/video-encoder.h"

namespace t2s {
namespace {

struct Probe {
  int video_streams = 0, audio_streams = 0;
  int width = 0, height = 0, sample_rate = 0;
  std::string video_codec, audio_codec;
  std::int64_t video_packets = 0, audio_packets = 0;
};

Probe probe(const std::filesystem::path& path) {
  Probe p;
  AVFormatContext* fmt = nullptr;
  EXPECT_EQ(avformat_open_input(&fmt, path.c_str(), nullptr, nullptr), 0) << path;
  if (!fmt) return p;
  EXPECT_GE(avformat_find_stream_info(fmt, nullptr), 0);
  for (unsigned i = 0; i < fmt->nb_streams; ++i) {
    const AVCodecParameters* par = fmt->streams[i]->codecpar;
    if (par->codec_type == AVMEDIA_TYPE_VIDEO) {
      ++p.video_streams;
      p.width = par->width;
      p.height = par->height;
      p.video_codec = avcodec_get_name(par->codec_id);
    } else if (par->codec_type == AVMEDIA_TYPE_AUDIO) {
      ++p.audio_streams;
      p.sample_rate = par->sample_rate;
      p.audio_codec = avcodec_get_name(par->codec_id);
    }
  }
  AVPacket* pkt = av_packet_alloc();
  while (av_read_frame(fmt, pkt) >= 0) {
    const auto type = fmt->streams[pkt->stream_index]->codecpar->codec_type;
    (type == AVMEDIA_TYPE_VIDEO ? p.video_packets : p.audio_packets) += 1;
    av_packet_unref(pkt);
  }
  av_packet_free(&pkt);
  avformat_close_input(&fmt);
  return p;
}

RgbImage gradient(int w, int h, int t) {
  RgbImage img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      auto* p = img.at(x, y);
      p[0] = static_cast<std::uint8_t>(x * 4 + t);
      p[1] = static_cast<std::uint8_t>(y * 4);
      p[2] = static_cast<std::uint8_t>(128 + t);
    }
  }
  return img;
}

TEST(VideoEncoder, WritesH264FramesThatLibavformatReadsBack) {
  const auto path = test::scratch_dir("video-encoder") / "silent.bin";  // the container does not follow the name
  VideoEncoderSettings s;
  s.width = 64;
  s.height = 48;
  s.fps = 30;
  {
    VideoEncoder enc(path, s);
    for (int t = 0; t < 17; ++t) enc.write_frame(gradient(64, 48, t));
    EXPECT_EQ(enc.frames_written(), 17);
    enc.finish();
  }
  const Probe p = probe(path);
  EXPECT_EQ(p.video_streams, 1);
  EXPECT_EQ(p.audio_streams, 0);
  EXPECT_EQ(p.video_codec, "h264");
  EXPECT_EQ(p.width, 64);
  EXPECT_EQ(p.height, 48);
  EXPECT_EQ(p.video_packets, 17);
}

TEST(VideoEncoder, MuxesAnAacTrack) {
  const auto path = test::scratch_dir("video-encoder-audio") / "tone.mp4";
  VideoEncoderSettings s;
  s.width = 32;
  s.height = 32;
  s.fps = 25;
  s.audio_sample_rate = 48000;
  {
    VideoEncoder enc(path, s);
    std::vector<float> tone(1920);  // one video frame of audio at 25 fps
    for (int t = 0; t < 25; ++t) {
      for (std::size_t i = 0; i < tone.size(); ++i) tone[i] = 0.3f * static_cast<float>(std::sin(0.05 * (t * 1920.0 + i)));
      enc.write_frame(gradient(32, 32, t));
      enc.write_audio(tone.data(), tone.size());
    }
    EXPECT_EQ(enc.audio_samples_written(), 48000);
    enc.finish();
  }
  const Probe p = probe(path);
  EXPECT_EQ(p.video_streams, 1);
  EXPECT_EQ(p.audio_streams, 1);
  EXPECT_EQ(p.audio_codec, "aac");
  EXPECT_EQ(p.sample_rate, 48000);
  EXPECT_EQ(p.video_packets, 25);
  // 1 s of audio in 1024-sample AAC frames (plus the encoder's priming frame).
  EXPECT_GE(p.audio_packets, 47);
  EXPECT_LE(p.audio_packets, 49);
}

TEST(VideoEncoder, RejectsOddSizesAndWrongFrames) {
  const auto dir = test::scratch_dir("video-encoder-errors");
  VideoEncoderSettings s;
  s.width = 33;
  s.height = 32;
  EXPECT_THROW(VideoEncoder(dir / "odd.mp4", s), UserError);
  s.width = 32;
  VideoEncoder enc(dir / "ok.mp4", s);
  EXPECT_THROW(enc.write_frame(RgbImage(16, 16)), InternalError);
  const float x = 0.0f;
  EXPECT_THROW(enc.write_audio(&x, 1), InternalError);  // no audio track
}

TEST(VideoEncoder, LibavFailuresAreInternalErrorsWithLibavsMessage) {
  VideoEncoderSettings s;
  s.width = 32;
  s.height = 32;
  try {
    VideoEncoder enc("/nonexistent-dir/x.mp4", s);
    FAIL() << "opened a file in a missing directory";
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
  s.preset = "no-such-preset";
  EXPECT_THROW(VideoEncoder(test::scratch_dir("video-encoder-preset") / "p.mp4", s), InternalError);
}

}  // namespace
}  // namespace t2s
