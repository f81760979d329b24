#pragma once
// Motion intensity (paper §Motion Intensity Proxy, Eq. for I_{l,i}):
//   dL_{l,i} = || L_{l,i} - L^neutral_l ||           landmarks with neck and global pose zeroed
//   I_{l,i}  = 2 (dL_{l,i} - min_i dL_l) / (max_i dL_l - min_i dL_l) - 1     in [-1, 1]
// over L_sel = eyebrows (10) u eyes (12) u mouth (20) = 42 iBUG landmarks. A landmark whose
// amplitude never changes in the window (max = min) gets 0, never NaN. The per-window min/max are
// kept so that the absolute amplitude can be recovered (denormalise).
#include <array>
#include <cstddef>
#include <vector>

#include "think2sing/head/head-model.h"

namespace t2s {

inline constexpr std::size_t kNumIntensityLandmarks = 42;
inline constexpr std::size_t kNumBrowIntensities = 10;
inline constexpr std::size_t kNumEyeIntensities = 12;
inline constexpr std::size_t kNumMouthIntensities = 20;

// The 42 selected iBUG indices in order: brows 17-26, eyes 36-47, mouth 48-67.
const std::array<int, kNumIntensityLandmarks>& intensity_landmarks();

struct MotionIntensitySequence {
  std::size_t frames = 0;
  std::vector<float> values;                       // [T * 42], in [-1, 1]
  std::array<float, kNumIntensityLandmarks> min{};  // per-landmark window minimum of dL (metres)
  std::array<float, kNumIntensityLandmarks> max{};  // per-landmark window maximum of dL (metres)
};

// From a landmark sequence [T * 68 * 3] and the neutral landmarks [68 * 3], over frames [begin, end).
MotionIntensitySequence motion_intensity_from_landmarks(const std::vector<float>& landmarks, std::size_t frames,
                                                        const float* neutral, std::size_t begin, std::size_t end);

// From amplitudes dL [frames * 42] (metres): the window's intensities and min/max.
MotionIntensitySequence normalise_intensity(const float* amplitude, std::size_t frames);

// From motion: landmarks of `head` with global and neck pose zeroed, over the whole sequence.
MotionIntensitySequence compute_motion_intensity(const HeadModel& head, const MotionSequence& motion);

// Recovers dL [T * 42] (metres) from intensities and the window's min/max.
std::vector<float> denormalise_intensity(const MotionIntensitySequence& intensity);

}  // namespace t2s
