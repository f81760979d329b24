#include "think2sing/model/model-inputs.h"

#include <algorithm>
#include <cmath>

#include "think2sing/core/error.h"
#include "think2sing/model/model-config.h"

namespace t2s {

std::vector<float> beat_phase_channels(const std::vector<double>& beats, std::size_t frames, double fps) {
  std::vector<float> out(frames * kBeatChannels, 0.0f);
  if (beats.size() < 4 || !(fps > 0.0)) return out;
  std::vector<double> gaps;
  for (std::size_t i = 1; i < beats.size(); ++i) gaps.push_back(beats[i] - beats[i - 1]);
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
  const double period = gaps[gaps.size() / 2];
  if (!(period > 0.0)) return out;
  std::size_t k = 0;  // beats[k] <= t < beats[k + 1] inside the tracked stretch
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / fps;
    while (k + 1 < beats.size() && beats[k + 1] <= t) ++k;
    double phi;
    if (t < beats.front()) {
      phi = (t - beats.front()) / period;
    } else if (k + 1 >= beats.size()) {
      phi = static_cast<double>(beats.size() - 1) + (t - beats.back()) / period;
    } else {
      const double gap = beats[k + 1] - beats[k];
      phi = static_cast<double>(k) + (gap > 0.0 ? (t - beats[k]) / gap : 0.0);
    }
    float* row = out.data() + f * kBeatChannels;
    const double rates[3] = {2.0 * M_PI, M_PI, 0.5 * M_PI};
    for (int r = 0; r < 3; ++r) {
      row[2 * r] = static_cast<float>(std::cos(rates[r] * phi));
      row[2 * r + 1] = static_cast<float>(std::sin(rates[r] * phi));
    }
  }
  return out;
}

std::vector<float> audio_channels(const FrameFeatures& f, const std::vector<double>& beats) {
  const std::size_t T = f.frames();
  std::vector<float> out(T * kInputChannels, 0.0f);
  const std::vector<float> beat = beat_phase_channels(beats, T, f.fps);
  for (std::size_t k = 0; k < T; ++k) {
    float* row = out.data() + k * kInputChannels;
    std::copy_n(beat.data() + k * kBeatChannels, kBeatChannels, row + kAudioChannels);
    const float* mel = f.mel(k);
    for (int b = 0; b < 80; ++b) {
      const int src = f.mel_bands == 80 ? b : std::min(f.mel_bands - 1, b * f.mel_bands / 80);
      row[b] = mel[src];
    }
    row[80] = f.f0_hz[k] > 0.0f ? std::log2(f.f0_hz[k] / 100.0f) : 0.0f;
    row[81] = f.voicing[k];
    row[82] = f.loudness_dbfs[k] / 60.0f;
    row[83] = f.onset_strength[k];
  }
  return out;
}

nlohmann::json norm_stats_json(const NormStats& s) {
  nlohmann::json j = {{"audio_mean", s.audio_mean}, {"audio_std", s.audio_std}, {"neck_mean", s.neck_mean},
          {"neck_std", s.neck_std}, {"motion_mean", s.motion_mean}, {"motion_std", s.motion_std},
          {"range_mean", s.range_mean}};
  if (!s.intensity_scale.empty()) j["intensity_scale"] = s.intensity_scale;
  if (!s.neck_p99.empty()) j["neck_p99"] = s.neck_p99;
  return j;
}

NormStats norm_stats_from_json(const nlohmann::json& j) {
  try {
    NormStats s;
    s.audio_mean = j.at("audio_mean").get<std::vector<float>>();
    s.audio_std = j.at("audio_std").get<std::vector<float>>();
    s.neck_mean = j.at("neck_mean").get<std::vector<float>>();
    s.neck_std = j.at("neck_std").get<std::vector<float>>();
    s.motion_mean = j.at("motion_mean").get<std::vector<float>>();
    s.motion_std = j.at("motion_std").get<std::vector<float>>();
    s.range_mean = j.at("range_mean").get<std::vector<float>>();
    if (j.contains("intensity_scale")) s.intensity_scale = j.at("intensity_scale").get<std::vector<float>>();
    if (!s.intensity_scale.empty() && s.intensity_scale.size() != kSignedIntensityDims)
      throw UserError("normalisation stats: intensity_scale must have 84 values");
    for (float v : s.intensity_scale)
      if (!(v > 0.0f && std::isfinite(v))) throw UserError("normalisation stats: intensity_scale values must be positive");
    if (j.contains("neck_p99")) s.neck_p99 = j.at("neck_p99").get<std::vector<float>>();
    if (!s.neck_p99.empty() && s.neck_p99.size() != 3) throw UserError("normalisation stats: neck_p99 must have 3 values");
    for (float v : s.neck_p99)
      if (!(v > 0.0f && v < 3.2f)) throw UserError("normalisation stats: neck_p99 values must be angles in (0, 3.2) radians");
    const bool audio_ok = (s.audio_mean.size() == kAudioChannels || s.audio_mean.size() == kInputChannels) &&
                          s.audio_std.size() == s.audio_mean.size();
    if (!audio_ok || s.neck_mean.size() != 3 ||
        s.neck_std.size() != 3 || s.motion_mean.size() != s.motion_std.size() || s.range_mean.size() != 84)
      throw UserError("normalisation stats: wrong sizes");
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw UserError(std::string("normalisation stats: ") + e.what());
  }
}

std::vector<WindowSubtitle> window_subtitles(const std::vector<MotionSubtitle>& subtitles, double fps, int s, int L) {
  std::vector<WindowSubtitle> out;
  for (const MotionSubtitle& m : subtitles) {
    const int a = static_cast<int>(std::lround(m.start * fps)), b = static_cast<int>(std::lround(m.end * fps));
    const int begin = std::max(a - s, 0), end = std::min(b - s, L);
    if (end <= begin) continue;
    out.push_back({m.region, begin, end, a - s, b - s, m.description});
  }
  return out;
}

}  // namespace t2s
