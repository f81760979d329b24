#include "think2sing/eval/beat-alignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace t2s {

std::vector<int> motion_beat_frames(const std::vector<float>& lm, std::size_t n, const BeatAlignmentOptions& o) {
  std::vector<double> speed(n, 0.0);
  for (std::size_t t = 1; t < n; ++t) {
    double s = 0.0;
    for (std::size_t l = 0; l < kNumLandmarks; ++l) {
      const float* a = &lm[(t * kNumLandmarks + l) * 3];
      const float* b = &lm[((t - 1) * kNumLandmarks + l) * 3];
      s += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
    }
    speed[t] = s / kNumLandmarks;
  }
  if (n > 1) speed[0] = speed[1];
  // Gaussian smoothing.
  std::vector<double> sm(n, 0.0);
  const int r = static_cast<int>(std::ceil(3 * o.smooth_sigma_frames));
  for (std::size_t t = 0; t < n; ++t) {
    double acc = 0, w = 0;
    for (int k = -r; k <= r; ++k) {
      long j = static_cast<long>(t) + k;
      if (j < 0 || j >= static_cast<long>(n)) continue;
      double g = o.smooth_sigma_frames > 0 ? std::exp(-0.5 * k * k / (o.smooth_sigma_frames * o.smooth_sigma_frames)) : (k == 0);
      acc += g * speed[j];
      w += g;
    }
    sm[t] = w > 0 ? acc / w : speed[t];
  }
  std::vector<int> beats;
  for (std::size_t t = 1; t + 1 < n; ++t) {
    if (sm[t] < sm[t - 1] && sm[t] <= sm[t + 1]) beats.push_back(static_cast<int>(t));
  }
  return beats;
}

double beat_alignment(const std::vector<int>& motion_beats, const std::vector<double>& music_beats_s, double fps,
                      const BeatAlignmentOptions& o) {
  if (motion_beats.empty()) return 0.0;
  const int last = motion_beats.back();
  double sum = 0.0;
  int count = 0;
  for (double b : music_beats_s) {
    double f = b * fps;
    if (f < 0 || f > last + 3 * o.sigma_frames) continue;
    auto it = std::lower_bound(motion_beats.begin(), motion_beats.end(), f);
    double d = std::numeric_limits<double>::infinity();
    if (it != motion_beats.end()) d = std::min(d, std::abs(*it - f));
    if (it != motion_beats.begin()) d = std::min(d, std::abs(*(it - 1) - f));
    sum += std::exp(-d * d / (2 * o.sigma_frames * o.sigma_frames));
    ++count;
  }
  return count ? sum / count : 0.0;
}

double beat_alignment(const HeadModel& head, const MotionSequence& motion, const std::vector<double>& music_beats_s,
                      const BeatAlignmentOptions& o) {
  auto lm = head.sequence_landmarks(motion, {});
  return beat_alignment(motion_beat_frames(lm, motion.frames(), o), music_beats_s, motion.fps, o);
}

}  // namespace t2s
