#pragma once
// Streaming front end of the analysis: 16 kHz mono samples in, per-hop detector outputs
// (f0, voicing, loudness, onset strength; 10 ms hop) and pooled frame features out.
// Every detector sees a window centred on the hop time t_j = j * 10 ms (zero-padded at
// both ends), so all features share one time grid without latency corrections.
//
// Memory: a window of 1024 samples plus the outputs (a few hundred bytes per second).
// Not thread-safe per object.
#include <cstdint>
#include <string_view>
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/audio/mel-spectrogram.h"
#include "think2sing/audio/onset-strength.h"
#include "think2sing/audio/pitch-tracker.h"
#include "think2sing/core/progress.h"

namespace t2s {

class FeatureExtractor {
 public:
  // with_pitch = false skips the pitch tracker (f0 and voicing stay 0): for beat tracking only.
  explicit FeatureExtractor(double fps = kDefaultMotionFps, const PitchConfig& pitch = {}, bool with_pitch = true);

  // Feeds 16 kHz mono samples.
  void process(const float* samples, std::size_t n);
  // Ends the stream; afterwards hops() and take_frames() hold the results.
  void finish();

  std::int64_t samples_seen() const { return total_samples_; }
  double duration() const { return static_cast<double>(total_samples_) / kSampleRate; }
  const std::vector<HopFeature>& hops() const { return hops_; }
  // Also keeps every hop's log-mel (MelConfig{}.bands values per hop, 32 KB per second): the
  // singing-voice detector's input (voice-detector.h). Call before the first process().
  void keep_hop_mel() { keep_hop_mel_ = true; }
  const std::vector<float>& hop_mel() const { return hop_mel_; }  // [hops().size() * bands]
  FrameFeatures take_frames() { return std::move(frames_); }

  static constexpr int kSampleRate = 16000;
  static constexpr int kHop = 160;             // 10 ms
  static constexpr int kHalfWindow = 512;      // the widest window (pitch, 1024) / 2

 private:
  void run_hop();  // computes hop next_hop_ from buffer_
  std::vector<float> buffer_;      // samples from absolute index buffer_start_
  std::int64_t buffer_start_ = 0;
  std::int64_t total_samples_ = 0;
  std::int64_t next_hop_ = 0;
  bool with_pitch_ = true;
  bool keep_hop_mel_ = false;
  MelSpectrogram mel_;
  PitchTracker pitch_;
  OnsetStrength onset_;
  FramePooler pooler_;
  std::vector<float> mel_frame_;
  std::vector<HopFeature> hops_;
  std::vector<float> hop_mel_;
  FrameFeatures frames_;
};

class AudioDecoder;

// Decodes `decoder` to its end, resamples to kAnalysisSampleRate and feeds `features`, block by
// block (memory stays at one block), then finishes `features`. Reports decoded samples of the file's total as progress.
void extract_features(AudioDecoder& decoder, FeatureExtractor& features, const Progress& progress, std::string_view message);

// As extract_features, but `vocal` is fed the vocal estimate of the mix (VocalSeparator, with
// the centre mask when the file is stereo) and `mix`, when given, the mix itself (the band's
// onsets for beat tracking). One decode; both have the same length.
void extract_separated_features(AudioDecoder& decoder, FeatureExtractor& vocal, FeatureExtractor* mix,
                                const Progress& progress, std::string_view message);

// Feeds `features` from an isolated vocal stem, cut or zero-padded to `samples` analysis-rate
// samples (the mix's length), so that its frames line up with the mix's.
void extract_stem_features(AudioDecoder& stem, std::int64_t samples, FeatureExtractor& features,
                           const Progress& progress, std::string_view message);

}  // namespace t2s
