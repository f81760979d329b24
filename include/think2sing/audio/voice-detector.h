#pragma once
// The singing-voice detector: per 10 ms analysis hop, the probability that a voice sings there,
// in a full mix or in a stem. A small temporal convolution network (an input convolution, six
// dilated residual convolutions, a 1x1 output: 0.65 s of context either side) over the hop's
// log-mel, pitch confidence and pitch, trained here (`think2sing train-voice`,
// train/voice-detector-training.h) on mixes with exact labels. Its weights are a .npz file
// beside the default model (models/think2sing-voice.npz); this file runs it without libtorch.
//
// The inputs are normalised per recording (voice_detector_inputs), so a crop and its whole song
// see nearly the same values. Voice activity (the spans where the voice sings) is the
// probability with hysteresis (voice_spans).
// Thread-safe: a loaded VoiceDetector is immutable.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/audio/vocal-activity.h"

namespace t2s {

inline constexpr int kVoiceMelBands = 80;               // MelConfig{}.bands, the analysis' mel
inline constexpr int kVoiceInputs = kVoiceMelBands + 2;  // + pitch confidence, + pitch
inline constexpr const char* kVoiceDetectorFormat = "think2sing-voice-detector-1";
inline constexpr const char* kVoiceDetectorFile = "think2sing-voice.npz";

// Per hop, kVoiceInputs values (row-major [hops][kVoiceInputs]): the log-mel minus the
// recording's loud level (the 90th percentile over hops of the mean over bands), divided by 4;
// the pitch confidence; log2(f0 / 220 Hz) where the hop is pitched, else 0. `hop_mel` holds
// kVoiceMelBands values per hop (FeatureExtractor::hop_mel()).
std::vector<float> voice_detector_inputs(const std::vector<HopFeature>& hops, const std::vector<float>& hop_mel);

// One convolution over time, zero-padded to keep the length: weight [out][in][kernel].
struct VoiceConv {
  int in = 0, out = 0, kernel = 1, dilation = 1;
  std::vector<float> weight, bias;
};

class VoiceDetector {
 public:
  // Reads a detector file; InputError naming the file and the problem when it is not one.
  static VoiceDetector load(const std::filesystem::path& path);
  // From layers (the trainer's export and the tests): input, residual blocks, output. Throws
  // InternalError when the shapes do not chain.
  explicit VoiceDetector(std::vector<VoiceConv> layers);

  // inputs [hops][kVoiceInputs] -> [hops] probabilities in (0, 1).
  std::vector<float> probabilities(const std::vector<float>& inputs) const;

  const std::vector<VoiceConv>& layers() const { return layers_; }
  std::size_t parameters() const;

 private:
  std::vector<VoiceConv> layers_;
};

// Writes `detector` as a detector file (atomically); `header` is stored as its JSON metadata.
void write_voice_detector(const std::filesystem::path& path, const VoiceDetector& detector, const std::string& header);

// The shipped detector beside the default model (model_search_path()), or nullopt when none is
// installed; $THINK2SING_VOICE_DETECTOR names another file ("none": no detector).
std::optional<std::filesystem::path> find_voice_detector();

struct VoiceSpanConfig {
  double on = 0.35;          // a span starts where the smoothed probability rises above this
  double off = 0.2;          // ... and ends where it falls below this
  double smoothing_s = 0.15; // moving-average window on the probability
  double max_gap_s = 0.3;    // spans closer than this are joined (breaths, stops)
  double min_span_s = 0.2;   // shorter spans are dropped
};

// The stretches where the voice sings, from per-hop probabilities (kHopSeconds apart).
std::vector<Phrase> voice_spans(const std::vector<float>& probability, const VoiceSpanConfig& config = {});

// Macro F (the mean of the voice and the no-voice F1) of per-hop decisions against per-hop truth
// (1 = voice), over the hops both cover; 0 when there are none.
double voice_macro_f(const std::vector<std::uint8_t>& decided, const std::vector<std::uint8_t>& truth);

}  // namespace t2s
