#pragma once
// The soundtrack of a preview video: a user's audio file decoded to mono (audio/ decoder),
// resampled to 44.1 or 48 kHz, read in exact sample counts and padded with silence after its end
// (the caller stops reading at the video's end, which trims it).
//
// Not thread-safe per object.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "think2sing/audio/audio-decoder.h"
#include "think2sing/audio/resampler.h"

namespace t2s {

class AudioTrack {
 public:
  // Throws the decoder's InputError for an unreadable file.
  explicit AudioTrack(const std::filesystem::path& path);

  // 44100 when the file is at 44.1 kHz, else 48000.
  int sample_rate() const { return rate_; }

  // Replaces `out` with the next `count` samples in [-1, 1].
  void read(std::size_t count, std::vector<float>& out);

 private:
  AudioDecoder decoder_;
  int rate_;
  Resampler resampler_;
  std::vector<float> ready_;   // resampled, not yet read
  std::size_t ready_pos_ = 0;
  std::vector<float> block_;
  bool ended_ = false;
};

}  // namespace t2s
