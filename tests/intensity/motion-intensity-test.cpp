#include <gtest/gtest.h>

#include <cmath>

#include "think2sing/intensity/motion-intensity.h"

namespace t2s {
namespace {

TEST(MotionIntensity, SelectedLandmarksAreBrowsEyesMouth) {
  const auto& sel = intensity_landmarks();
  EXPECT_EQ(sel.front(), 17);
  EXPECT_EQ(sel[9], 26);
  EXPECT_EQ(sel[10], 36);
  EXPECT_EQ(sel[21], 47);
  EXPECT_EQ(sel[22], 48);
  EXPECT_EQ(sel.back(), 67);
}

TEST(MotionIntensity, NormalisesPerLandmarkAndKeepsMinMax) {
  const std::size_t t = 50;
  std::vector<float> neutral(kNumLandmarks * 3, 0.0f);
  for (std::size_t l = 0; l < kNumLandmarks; ++l) neutral[l * 3] = static_cast<float>(l) * 0.01f;
  std::vector<float> lm(t * kNumLandmarks * 3);
  for (std::size_t i = 0; i < t; ++i) {
    std::copy(neutral.begin(), neutral.end(), lm.begin() + static_cast<long>(i * kNumLandmarks * 3));
    // Landmark 19 (brow) rises 0..4 mm, landmark 48 (mouth corner) moves 2 mm sideways half the time.
    lm[(i * kNumLandmarks + 19) * 3 + 1] += 0.004f * static_cast<float>(i) / (t - 1);
    if (i >= t / 2) lm[(i * kNumLandmarks + 48) * 3 + 0] += 0.002f;
  }
  auto in = motion_intensity_from_landmarks(lm, t, neutral.data(), 0, t);
  ASSERT_EQ(in.frames, t);
  const std::size_t k19 = 19 - 17, k48 = 22;
  EXPECT_FLOAT_EQ(in.values[0 * kNumIntensityLandmarks + k19], -1.0f);
  EXPECT_FLOAT_EQ(in.values[(t - 1) * kNumIntensityLandmarks + k19], 1.0f);
  EXPECT_NEAR(in.max[k19], 0.004f, 1e-7);
  EXPECT_FLOAT_EQ(in.values[0 * kNumIntensityLandmarks + k48], -1.0f);
  EXPECT_FLOAT_EQ(in.values[(t - 1) * kNumIntensityLandmarks + k48], 1.0f);
  // A landmark that never moves: 0, never NaN.
  for (std::size_t i = 0; i < t; ++i) {
    float v = in.values[i * kNumIntensityLandmarks + 0];
    EXPECT_FALSE(std::isnan(v));
    EXPECT_EQ(v, 0.0f);
  }
  // The absolute amplitude comes back from the kept min/max.
  auto amp = denormalise_intensity(in);
  EXPECT_NEAR(amp[(t - 1) * kNumIntensityLandmarks + k19], 0.004f, 1e-7);
  EXPECT_NEAR(amp[10 * kNumIntensityLandmarks + k19], 0.004f * 10 / (t - 1), 1e-7);
  // A sub-window is normalised on its own range.
  auto half = motion_intensity_from_landmarks(lm, t, neutral.data(), 0, t / 2);
  EXPECT_EQ(half.frames, t / 2);
  EXPECT_FLOAT_EQ(half.values[(t / 2 - 1) * kNumIntensityLandmarks + k19], 1.0f);
}

}  // namespace
}  // namespace t2s
