#pragma once
// Streaming decoder for any file libsndfile reads (wav, flac, ogg/vorbis, opus, mp3, aiff, ...):
// yields the signal downmixed to mono float in blocks, so memory stays bounded for long files.
//
// Not thread-safe per object; different decoders may run on different threads.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

struct sf_private_tag;

namespace t2s {

inline constexpr int kMinSampleRate = 8000;
inline constexpr int kMaxSampleRate = 192000;

struct AudioInfo {
  int sample_rate = 0;       // Hz, in [kMinSampleRate, kMaxSampleRate]
  int channels = 0;
  std::int64_t frames = 0;   // samples per channel (may be an estimate for mp3)
  std::string format;        // e.g. "WAV (Microsoft) / Signed 16 bit PCM"
  double duration() const { return sample_rate > 0 ? static_cast<double>(frames) / sample_rate : 0.0; }
};

class AudioDecoder {
 public:
  // Opens `path`. Throws InputError (naming the file) when it is missing, empty, not audio,
  // truncated, has no channels, or a sample rate outside 8-192 kHz.
  explicit AudioDecoder(const std::filesystem::path& path);
  ~AudioDecoder();
  AudioDecoder(const AudioDecoder&) = delete;
  AudioDecoder& operator=(const AudioDecoder&) = delete;

  const AudioInfo& info() const { return info_; }
  const std::filesystem::path& path() const { return path_; }

  // Reads up to `max_frames` frames, averages the channels, and replaces `mono` with them.
  // Returns false at the end of the file (then `mono` is empty). Throws InputError on a read error and on a
  // NaN or infinite sample (naming its time); warns once when the file holds fewer frames than its header says.
  bool read_mono(std::vector<float>& mono, std::size_t max_frames = 16384);
  // As read_mono, and also the side signal (first channel - second) / 2 for the vocal
  // separation's centre mask; `side` is left empty for a mono file.
  bool read_mid_side(std::vector<float>& mid, std::vector<float>& side, std::size_t max_frames = 16384);

  // Frames delivered so far.
  std::int64_t position() const { return position_; }

 private:
  std::filesystem::path path_;
  sf_private_tag* file_ = nullptr;
  AudioInfo info_;
  std::vector<float> interleaved_;
  std::int64_t position_ = 0;
  std::int64_t declared_frames_ = 0;  // what the header promises (a WAV's data chunk before libsndfile's clamp)
  bool short_warned_ = false;
};

// Opens and closes the file: its format, rate, channels and length.
AudioInfo probe_audio(const std::filesystem::path& path);

}  // namespace t2s
