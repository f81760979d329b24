#include "think2sing/intensity/motion-intensity.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "think2sing/core/error.h"
#include "think2sing/core/quantile.h"

namespace t2s {

const std::array<int, kNumIntensityLandmarks>& intensity_landmarks() {
  static const std::array<int, kNumIntensityLandmarks> idx = [] {
    std::array<int, kNumIntensityLandmarks> a{};
    std::size_t k = 0;
    for (int l = landmarks::kBrowsBegin; l < landmarks::kBrowsEnd; ++l) a[k++] = l;
    for (int l = landmarks::kEyesBegin; l < landmarks::kEyesEnd; ++l) a[k++] = l;
    for (int l = landmarks::kMouthBegin; l < landmarks::kMouthEnd; ++l) a[k++] = l;
    return a;
  }();
  return idx;
}

MotionIntensitySequence motion_intensity_from_landmarks(const std::vector<float>& lm, std::size_t frames,
                                                        const float* neutral, std::size_t begin, std::size_t end) {
  if (lm.size() != frames * kNumLandmarks * 3) throw InternalError("motion_intensity: landmark array has the wrong size");
  end = std::min(end, frames);
  const std::size_t n = end > begin ? end - begin : 0;
  const auto& sel = intensity_landmarks();
  std::vector<float> amp(n * kNumIntensityLandmarks);
  for (std::size_t t = 0; t < n; ++t) {
    const float* frame = &lm[(begin + t) * kNumLandmarks * 3];
    for (std::size_t k = 0; k < kNumIntensityLandmarks; ++k) {
      const float* p = frame + sel[k] * 3;
      const float* q = neutral + sel[k] * 3;
      float dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      amp[t * kNumIntensityLandmarks + k] = std::sqrt(dx * dx + dy * dy + dz * dz);
    }
  }
  return normalise_intensity(amp.data(), n);
}

MotionIntensitySequence normalise_intensity(const float* amplitude, std::size_t frames) {
  MotionIntensitySequence out;
  out.frames = frames;
  out.values.assign(frames * kNumIntensityLandmarks, 0.0f);
  for (std::size_t k = 0; k < kNumIntensityLandmarks; ++k) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (std::size_t t = 0; t < frames; ++t) {
      lo = std::min(lo, amplitude[t * kNumIntensityLandmarks + k]);
      hi = std::max(hi, amplitude[t * kNumIntensityLandmarks + k]);
    }
    if (frames == 0) lo = hi = 0.0f;
    out.min[k] = lo;
    out.max[k] = hi;
    const float range = hi - lo;
    if (!(range > 0.0f)) continue;  // constant amplitude: intensity 0
    for (std::size_t t = 0; t < frames; ++t) {
      out.values[t * kNumIntensityLandmarks + k] = 2.0f * (amplitude[t * kNumIntensityLandmarks + k] - lo) / range - 1.0f;
    }
  }
  return out;
}

MotionIntensitySequence compute_motion_intensity(const HeadModel& head, const MotionSequence& motion) {
  auto lm = head.sequence_landmarks(motion, {.zero_global = true, .zero_neck = true});
  std::vector<float> neutral(kNumLandmarks * 3);
  head.landmarks68(head.template_vertices().data(), neutral.data());
  return motion_intensity_from_landmarks(lm, motion.frames(), neutral.data(), 0, motion.frames());
}

std::vector<float> denormalise_intensity(const MotionIntensitySequence& in) {
  std::vector<float> amp(in.values.size());
  for (std::size_t t = 0; t < in.frames; ++t) {
    for (std::size_t k = 0; k < kNumIntensityLandmarks; ++k) {
      float range = in.max[k] - in.min[k];
      float v = in.values[t * kNumIntensityLandmarks + k];
      amp[t * kNumIntensityLandmarks + k] = range > 0 ? in.min[k] + (v + 1.0f) * 0.5f * range : in.min[k];
    }
  }
  return amp;
}

std::vector<float> signed_displacement_from_landmarks(const std::vector<float>& lm, std::size_t frames,
                                                      const float* neutral) {
  if (lm.size() != frames * kNumLandmarks * 3) throw InternalError("signed_displacement: landmark array has the wrong size");
  const auto& sel = intensity_landmarks();
  std::vector<float> d(frames * kNumSignedIntensities);
  for (std::size_t t = 0; t < frames; ++t) {
    const float* frame = &lm[t * kNumLandmarks * 3];
    float* row = &d[t * kNumSignedIntensities];
    for (std::size_t k = 0; k < kNumIntensityLandmarks; ++k) {
      row[2 * k] = frame[sel[k] * 3] - neutral[sel[k] * 3];
      row[2 * k + 1] = frame[sel[k] * 3 + 1] - neutral[sel[k] * 3 + 1];
    }
  }
  return d;
}

std::vector<float> compute_signed_displacement(const HeadModel& head, const MotionSequence& motion) {
  auto lm = head.sequence_landmarks(motion, {.zero_global = true, .zero_neck = true});
  std::vector<float> neutral(kNumLandmarks * 3);
  head.landmarks68(head.template_vertices().data(), neutral.data());
  return signed_displacement_from_landmarks(lm, motion.frames(), neutral.data());
}

std::vector<float> signed_intensity_scale(const std::vector<float>& d, double quantile, float floor_m) {
  if (d.size() % kNumSignedIntensities) throw InternalError("signed_intensity_scale: displacements are not [T, 84]");
  std::vector<float> scale = column_abs_quantile(d, kNumSignedIntensities, quantile, floor_m);
  for (float& s : scale) s = std::max(floor_m, s);
  return scale;
}

void normalise_signed(std::vector<float>& v, const std::vector<float>& scale) {
  if (scale.size() != kNumSignedIntensities || v.size() % kNumSignedIntensities)
    throw InternalError("normalise_signed: expects [T, 84] values and 84 scales");
  for (std::size_t i = 0; i < v.size(); ++i) v[i] /= scale[i % kNumSignedIntensities];
}

void denormalise_signed(std::vector<float>& v, const std::vector<float>& scale) {
  if (scale.size() != kNumSignedIntensities || v.size() % kNumSignedIntensities)
    throw InternalError("denormalise_signed: expects [T, 84] values and 84 scales");
  for (std::size_t i = 0; i < v.size(); ++i) v[i] *= scale[i % kNumSignedIntensities];
}

}  // namespace t2s
