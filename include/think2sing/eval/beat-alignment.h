#pragma once
// Beat Alignment (BA), as Bailando defines it and the paper uses it (§Metrics, music alignment):
//   motion beats = local minima of the Gaussian-smoothed mean speed of the 68 landmarks (full pose)
//   BA = mean over music beats b of exp(-d(b)^2 / (2 sigma^2)),  d = frames to the nearest motion beat
// with sigma = 3 frames.
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

struct BeatAlignmentOptions {
  double sigma_frames = 3.0;
  double smooth_sigma_frames = 2.0;  // Gaussian smoothing of the speed curve before taking minima
};

// Motion-beat frames of a landmark sequence [T * 68 * 3].
std::vector<int> motion_beat_frames(const std::vector<float>& landmarks, std::size_t frames, const BeatAlignmentOptions& options = {});

// BA of motion beats against music beats (seconds) at `fps`. Music beats outside the motion are
// ignored; 0 when there is no music beat or no motion beat.
double beat_alignment(const std::vector<int>& motion_beats, const std::vector<double>& music_beats_s, double fps,
                      const BeatAlignmentOptions& options = {});

// Convenience: landmarks of `motion` on `head` with the full pose, then BA.
double beat_alignment(const HeadModel& head, const MotionSequence& motion, const std::vector<double>& music_beats_s,
                      const BeatAlignmentOptions& options = {});

}  // namespace t2s
