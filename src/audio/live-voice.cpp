#include "think2sing/audio/live-voice.h"

#include <algorithm>
#include <cmath>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/audio/loudness.h"

namespace t2s {
namespace {

double semitones(float hz) { return 12.0 * std::log2(static_cast<double>(hz) / 440.0); }

// Population standard deviation of y around its least-squares line over x = 0, 1, ...
double detrended_sd(const std::vector<double>& y) {
  const double n = static_cast<double>(y.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double x = static_cast<double>(i);
    sx += x, sy += y[i], sxx += x * x, sxy += x * y[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), intercept = (sy - slope * sx) / n;
  double ss = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double r = y[i] - (intercept + slope * static_cast<double>(i));
    ss += r * r;
  }
  return std::sqrt(ss / n);
}

}  // namespace

double pitch_liveliness(const FrameFeatures& voice, const LiveVoiceConfig& config) {
  const std::size_t T = voice.frames();
  std::vector<double> levels;
  for (std::size_t k = 0; k < T; ++k)
    if (voice.loudness_dbfs[k] > kSilenceDbfs + 30.0) levels.push_back(voice.loudness_dbfs[k]);
  if (levels.empty()) return 0.0;
  const double gate = percentile(std::move(levels), 0.95) - config.loud_below_peak_db;
  const auto min_frames = static_cast<std::size_t>(std::lround(config.note_min_s * voice.fps));
  std::vector<double> deviations, note;
  auto close_note = [&] {
    if (note.size() >= std::max<std::size_t>(min_frames, 3)) deviations.push_back(detrended_sd(note));
    note.clear();
  };
  for (std::size_t k = 0; k < T; ++k) {
    if (voice.loudness_dbfs[k] <= gate || voice.f0_hz[k] <= 0.0f) {
      close_note();
      continue;
    }
    const double st = semitones(voice.f0_hz[k]);
    if (!note.empty() && std::abs(st - note.back()) > config.note_break_st) close_note();
    note.push_back(st);
  }
  close_note();
  if (deviations.size() < static_cast<std::size_t>(std::max(config.min_notes, 1))) return 0.0;
  return percentile(std::move(deviations), 0.5);
}

double live_weight(double liveliness, const LiveVoiceConfig& config) {
  return std::clamp((liveliness - config.level_st) / (config.live_st - config.level_st), 0.0, 1.0);
}

std::vector<float> pitch_moving_share(const FrameFeatures& voice, const LiveVoiceConfig& config) {
  const std::size_t T = voice.frames();
  std::vector<int> moving(T, 0);
  for (std::size_t k = 1; k < T; ++k) {
    if (voice.f0_hz[k] <= 0.0f || voice.f0_hz[k - 1] <= 0.0f) continue;
    const double step = std::abs(semitones(voice.f0_hz[k]) - semitones(voice.f0_hz[k - 1]));
    moving[k] = step > config.moving_min_st && step < config.moving_max_st;
  }
  const auto half = static_cast<std::ptrdiff_t>(config.half_window_s * voice.fps);
  const double width = static_cast<double>(2 * half + 1);
  std::vector<float> share(T, 0.0f);
  std::ptrdiff_t count = 0;  // moving frames in [k - half, k + half]
  for (std::ptrdiff_t k = -half; k < static_cast<std::ptrdiff_t>(T) + half; ++k) {
    if (k + half < static_cast<std::ptrdiff_t>(T) && k + half >= 0) count += moving[static_cast<std::size_t>(k + half)];
    if (k >= 0 && k < static_cast<std::ptrdiff_t>(T)) share[static_cast<std::size_t>(k)] = static_cast<float>(count / width);
    if (k - half >= 0 && k - half < static_cast<std::ptrdiff_t>(T)) count -= moving[static_cast<std::size_t>(k - half)];
  }
  return share;
}

}  // namespace t2s
