#pragma once
// What the generator reads and how it is normalised (torch-free, shared by train/ and the
// Generator): the 90 audio channels per frame, the normalisation statistics stored in checkpoints,
// and the subtitles of one window in frames.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "think2sing/audio/frame-features.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

// Frame features and the mix's beats (seconds) -> [T * 90]: ln-mel (80 bands; other band counts are
// resampled by nearest band), log2(f0 / 100 Hz) (0 unvoiced), voicing, loudness_dbfs / 60, onset
// strength, then beat_phase_channels(). Unnormalised. A model reads the first
// ModelConfig::audio_channels() of them (arch 1-2: the 84 without the beat).
std::vector<float> audio_channels(const FrameFeatures& features, const std::vector<double>& beats);

// The beat phase phi(t) (beat k at phi = k, linear in between, continued before the first and after
// the last beat at the median interval) as [T * 6]: cos, sin of 2 pi phi, pi phi and pi phi / 2, one
// cycle per beat, per two beats (a sway left and right) and per four. A beat tracker that locks to
// half or double the tempo still gives a channel at the sway's period. Zeros without 4 beats
// (unpulsed audio: the tracker reports none).
std::vector<float> beat_phase_channels(const std::vector<double>& beats, std::size_t frames, double fps);

// Per-channel statistics of the training split, kept in the checkpoint.
struct NormStats {
  std::vector<float> audio_mean, audio_std;    // [90] (checkpoints before arch 3: [84])
  std::vector<float> neck_mean, neck_std;      // [3]  neck pose (radians)
  std::vector<float> motion_mean, motion_std;  // [E + 3] expression then jaw pose
  std::vector<float> range_mean;               // [84] mean per-window dL min (42) then max (42), metres,
                                               // used as the range of generated intensities (arch 1)
  std::vector<float> intensity_scale;          // [84] fixed scale of the signed proxy, metres (arch 2; empty for arch 1)
  std::vector<float> neck_p99;                 // [3]  p99 of |neck pose| per axis over the training frames, radians
                                               // (the soft neck limit's knee; empty in checkpoints before it)
};
nlohmann::json norm_stats_json(const NormStats& s);
NormStats norm_stats_from_json(const nlohmann::json& j);  // throws UserError when malformed

// A subtitle clipped to a window of L frames starting at frame s: frames [begin, end) inside the
// window, and tau_start - s (may be negative when the subtitle began before the window).
struct WindowSubtitle {
  Region region = Region::kMouth;
  int begin = 0, end = 0;
  int start_offset = 0;
  int end_offset = 0;  // tau_end - s (may lie beyond the window)
  std::string text;
};
// Subtitles overlapping [s, s + L) at `fps` (times rounded to the nearest frame).
std::vector<WindowSubtitle> window_subtitles(const std::vector<MotionSubtitle>& subtitles, double fps, int s, int L);

}  // namespace t2s
