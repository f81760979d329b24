#include "think2sing/audio/feature-extractor.h"

#include <algorithm>

#include "think2sing/audio/audio-decoder.h"
#include "think2sing/audio/loudness.h"
#include "think2sing/audio/resampler.h"
#include "think2sing/audio/vocal-separation.h"

namespace t2s {

FeatureExtractor::FeatureExtractor(double fps, const PitchConfig& pitch, bool with_pitch)
    : buffer_(kHalfWindow, 0.0f),  // zeros before the first sample
      buffer_start_(-kHalfWindow),
      with_pitch_(with_pitch),
      mel_(MelConfig{}),
      pitch_(pitch),
      onset_(MelConfig{}.bands),
      pooler_(fps, MelConfig{}.bands),
      mel_frame_(MelConfig{}.bands) {}

void FeatureExtractor::run_hop() {
  const std::int64_t centre = next_hop_ * kHop;
  const float* at_centre = buffer_.data() + (centre - buffer_start_);
  const int mel_half = mel_.config().window / 2;
  mel_.compute(at_centre - mel_half, mel_frame_.data());
  HopFeature hop;
  hop.loudness_dbfs = static_cast<float>(rms_dbfs(at_centre - mel_half, static_cast<std::size_t>(2 * mel_half)));
  const PitchEstimate p = with_pitch_ ? pitch_.estimate(at_centre - pitch_.config().window / 2) : PitchEstimate{};
  hop.f0_hz = static_cast<float>(p.f0_hz);
  hop.voicing = static_cast<float>(p.confidence);
  hop.onset_strength = onset_.next(mel_frame_.data());
  hops_.push_back(hop);
  if (keep_hop_mel_) hop_mel_.insert(hop_mel_.end(), mel_frame_.begin(), mel_frame_.end());
  pooler_.add(hop, mel_frame_.data());
  ++next_hop_;
}

void FeatureExtractor::process(const float* samples, std::size_t n) {
  buffer_.insert(buffer_.end(), samples, samples + n);
  total_samples_ += static_cast<std::int64_t>(n);
  const std::int64_t buffer_end = buffer_start_ + static_cast<std::int64_t>(buffer_.size());
  while (next_hop_ * kHop + kHalfWindow <= buffer_end) run_hop();
  // Drop samples no later window needs (amortised: only when a good chunk is dead).
  const std::int64_t keep_from = next_hop_ * kHop - kHalfWindow;
  if (keep_from - buffer_start_ > 8192) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + (keep_from - buffer_start_));
    buffer_start_ = keep_from;
  }
}

void FeatureExtractor::finish() {
  // Hops whose centre lies inside the signal; pad with zeros after the end.
  const std::int64_t hops = total_samples_ > 0 ? (total_samples_ - 1) / kHop + 1 : 0;
  buffer_.resize(buffer_.size() + 2 * kHalfWindow, 0.0f);
  while (next_hop_ < hops) run_hop();
  frames_ = pooler_.finish(duration());
}

void extract_features(AudioDecoder& decoder, FeatureExtractor& features, const Progress& progress, std::string_view message) {
  Resampler resampler(decoder.info().sample_rate, kAnalysisSampleRate);
  std::vector<float> block, resampled;
  const std::int64_t total = std::max<std::int64_t>(decoder.info().frames, 1);
  bool more = true;
  while (more) {
    more = decoder.read_mono(block);
    resampled.clear();
    resampler.process(block, !more, resampled);
    features.process(resampled.data(), resampled.size());
    progress(std::min(decoder.position(), total), total, message);
  }
  features.finish();
}

void extract_separated_features(AudioDecoder& decoder, FeatureExtractor& vocal, FeatureExtractor* mix,
                                const Progress& progress, std::string_view message) {
  const bool stereo = decoder.info().channels >= 2;
  Resampler mid_rate(decoder.info().sample_rate, kAnalysisSampleRate);
  Resampler side_rate(decoder.info().sample_rate, kAnalysisSampleRate);
  VocalSeparator separator;
  std::vector<float> mid, side, mid16, side16, estimate;
  const std::int64_t total = std::max<std::int64_t>(decoder.info().frames, 1);
  bool more = true;
  while (more) {
    more = decoder.read_mid_side(mid, side);
    mid16.clear();
    side16.clear();
    mid_rate.process(mid, !more, mid16);
    if (stereo) side_rate.process(side, !more, side16);
    side16.resize(stereo ? mid16.size() : 0, 0.0f);  // the two converters' outputs may differ by a sample
    if (mix) mix->process(mid16.data(), mid16.size());
    estimate.clear();
    separator.process(mid16.data(), stereo ? side16.data() : nullptr, mid16.size(), estimate);
    vocal.process(estimate.data(), estimate.size());
    progress(std::min(decoder.position(), total), total, message);
  }
  estimate.clear();
  separator.finish(estimate);
  vocal.process(estimate.data(), estimate.size());
  vocal.finish();
  if (mix) mix->finish();
}

void extract_stem_features(AudioDecoder& stem, std::int64_t samples, FeatureExtractor& features,
                           const Progress& progress, std::string_view message) {
  Resampler resampler(stem.info().sample_rate, kAnalysisSampleRate);
  std::vector<float> block, resampled;
  const std::int64_t total = std::max<std::int64_t>(stem.info().frames, 1);
  bool more = true;
  while (more && features.samples_seen() < samples) {
    more = stem.read_mono(block);
    resampled.clear();
    resampler.process(block, !more, resampled);
    const auto room = static_cast<std::size_t>(samples - features.samples_seen());
    features.process(resampled.data(), std::min(room, resampled.size()));
    progress(std::min(stem.position(), total), total, message);
  }
  const std::vector<float> silence(4096, 0.0f);
  while (features.samples_seen() < samples) {
    const auto n = static_cast<std::size_t>(std::min<std::int64_t>(4096, samples - features.samples_seen()));
    features.process(silence.data(), n);
  }
  features.finish();
}

}  // namespace t2s
