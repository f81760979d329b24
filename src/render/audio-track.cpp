#include "audio-track.h"

#include <algorithm>

namespace t2s {
namespace {
int video_audio_rate(int input_rate) { return input_rate == 44100 ? 44100 : 48000; }
}  // namespace

AudioTrack::AudioTrack(const std::filesystem::path& path)
    : decoder_(path), rate_(video_audio_rate(decoder_.info().sample_rate)), resampler_(decoder_.info().sample_rate, rate_) {}

void AudioTrack::read(std::size_t count, std::vector<float>& out) {
  out.clear();
  while (out.size() < count) {
    if (ready_pos_ == ready_.size()) {
      ready_.clear();
      ready_pos_ = 0;
      if (ended_) break;
      const bool more = decoder_.read_mono(block_);
      ended_ = !more;
      resampler_.process(block_, ended_, ready_);
      continue;
    }
    const std::size_t take = std::min(count - out.size(), ready_.size() - ready_pos_);
    out.insert(out.end(), ready_.begin() + static_cast<std::ptrdiff_t>(ready_pos_),
               ready_.begin() + static_cast<std::ptrdiff_t>(ready_pos_ + take));
    ready_pos_ += take;
  }
  out.resize(count, 0.0f);  // silence after the end of the file
}

}  // namespace t2s
