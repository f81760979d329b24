#pragma once
// MP4 writer through libavformat: H.264 video (libx264, yuv420p) from RGB frames and, optionally,
// an AAC audio track (libavcodec's native `aac`) from mono float samples. Frames and samples are
// encoded as they arrive, so memory stays bounded however long the video is.
//
// The caller interleaves the two: after each frame, the audio up to that frame's end, so the
// muxer never buffers much. libav stays out of this header.
//
// Not thread-safe per object.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "think2sing/render/png-writer.h"

namespace t2s {

struct VideoEncoderSettings {
  int width = 512;                    // pixels, even
  int height = 512;                   // pixels, even
  int fps = 30;                       // frames per second
  int audio_sample_rate = 0;          // Hz; 0 = no audio track
  int crf = 20;                       // x264 constant rate factor (lower = better, bigger)
  std::string preset = "veryfast";    // x264 speed preset
  int audio_bitrate = 128000;         // bits per second
  int threads = 0;                    // x264 threads; 0 = libx264's choice
};

class VideoEncoder {
 public:
  // Opens `path` and writes the header. The container is always MP4, whatever the file name (so an
  // AtomicFile's temporary path works). Throws InternalError with libav's message when an encoder
  // is missing or libav fails, UserError for a bad size.
  VideoEncoder(const std::filesystem::path& path, const VideoEncoderSettings& settings);
  // Without finish() the file is left incomplete (the caller's AtomicFile removes it).
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // The next frame (settings.width x settings.height), shown for 1/fps s.
  void write_frame(const RgbImage& frame);
  // The next `count` mono samples in [-1, 1] at settings.audio_sample_rate (InternalError when the
  // encoder has no audio track).
  void write_audio(const float* samples, std::size_t count);
  // Flushes both encoders and writes the trailer (moov atom moved to the front: +faststart).
  void finish();

  std::int64_t frames_written() const;
  std::int64_t audio_samples_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace t2s
