#pragma once
// Onset strength: half-wave rectified spectral flux of the log-mel spectrogram, averaged
// over bands (the envelope beat trackers and the Beat Alignment score build on).
//
// Not thread-safe per object (it keeps the previous frame).
#include <vector>

namespace t2s {

class OnsetStrength {
 public:
  explicit OnsetStrength(int bands = 80) : previous_(bands), have_previous_(false) {}

  // log_mel: the frame's `bands` ln-power values -> mean over bands of max(0, x_t - x_{t-1}),
  // in nepers; the first frame gives 0.
  float next(const float* log_mel);

 private:
  std::vector<float> previous_;
  bool have_previous_;
};

}  // namespace t2s
