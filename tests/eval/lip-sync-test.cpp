// The lip-sync proxy: Pearson r of inner-lip opening with vocal loudness.
#include "think2sing/eval/lip-sync.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eval-fixtures.h"

namespace t2s {
namespace {

using test::builtin_head;
using test::kFps;

double loudness_at(double seconds) { return -35 + 12 * std::sin(2 * M_PI * 0.7 * seconds) + 5 * std::sin(2 * M_PI * 2.3 * seconds); }

FrameFeatures loudness_features(double fps, std::size_t frames) {
  FrameFeatures f;
  f.fps = fps;
  for (std::size_t k = 0; k < frames; ++k) {
    f.loudness_dbfs.push_back(static_cast<float>(loudness_at(k / fps)));
    f.f0_hz.push_back(0.0f);
  }
  return f;
}

// The jaw opens in proportion to loudness (or to its opposite).
MotionSequence jaw_from_loudness(const HeadModel& head, std::size_t frames, bool inverted) {
  auto m = test::blank_motion(head, frames);
  for (std::size_t t = 0; t < frames; ++t) {
    const double x = (loudness_at(t / kFps) + 52) / 34;  // about 0..1
    m.jaw_pose[t * 3] = static_cast<float>(0.3 * (inverted ? 1 - x : x));
  }
  return m;
}

TEST(LipSync, PearsonOfKnownVectors) {
  EXPECT_NEAR(pearson_correlation({1, 2, 3, 4}, {2, 4, 6, 8}), 1.0, 1e-12);
  EXPECT_NEAR(pearson_correlation({1, 2, 3, 4}, {1, 3, 2, 4}), 0.8, 1e-12);
  EXPECT_NEAR(pearson_correlation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0, 1e-12);
  EXPECT_EQ(pearson_correlation({1, 2, 3}, {5, 5, 5}), 0.0);
  EXPECT_EQ(pearson_correlation({1}, {2}), 0.0);
}

TEST(LipSync, JawDrivenByLoudnessCorrelatesAlmostPerfectly) {
  const auto head = builtin_head();
  const std::size_t frames = 300;
  const auto features = loudness_features(kFps, frames);
  const auto open = mouth_opening_mm(*head, jaw_from_loudness(*head, frames, false));
  ASSERT_EQ(open.size(), frames);
  EXPECT_GT(*std::max_element(open.begin(), open.end()) - *std::min_element(open.begin(), open.end()), 5.0);  // mm
  EXPECT_GT(lip_sync_correlation(open, kFps, features), 0.99);
  EXPECT_LT(lip_sync_correlation(*head, jaw_from_loudness(*head, frames, true), features), -0.99);
  // Features at another rate are sampled at the motion frame's time.
  EXPECT_GT(lip_sync_correlation(open, kFps, loudness_features(100.0, 1000)), 0.99);
}

TEST(LipSync, UnrelatedOrStillMouthsDoNotCorrelate) {
  const auto head = builtin_head();
  const std::size_t frames = 300;
  const auto features = loudness_features(kFps, frames);
  EXPECT_EQ(lip_sync_correlation(*head, test::blank_motion(*head, frames), features), 0.0);
  auto other = test::blank_motion(*head, frames);  // a 5.3 Hz flutter, unrelated to the 0.7/2.3 Hz loudness
  for (std::size_t t = 0; t < frames; ++t) other.jaw_pose[t * 3] = static_cast<float>(0.15 + 0.1 * std::sin(2 * M_PI * 5.3 * t / kFps));
  EXPECT_LT(std::abs(lip_sync_correlation(*head, other, features)), 0.15);
}

TEST(LipSync, SilenceIsClampedToTheFloor) {
  // Digital silence (-120 dBFS) in every other frame, the mouth shut there: r is computed with
  // loudness max(L, -60 dBFS), so the silent frames weigh as a quiet voice, not as a 85 dB gap.
  const auto head = builtin_head();
  const std::size_t frames = 300;
  auto features = loudness_features(kFps, frames);
  auto m = jaw_from_loudness(*head, frames, false);
  for (std::size_t k = 0; k < frames; k += 2) {
    features.loudness_dbfs[k] = -120.0f;
    m.jaw_pose[k * 3] = 0.0f;
  }
  const auto open = mouth_opening_mm(*head, m);
  std::vector<double> clamped;
  for (float l : features.loudness_dbfs) clamped.push_back(std::max(-60.0, static_cast<double>(l)));
  const double r = lip_sync_correlation(open, kFps, features);
  EXPECT_NEAR(r, pearson_correlation(open, clamped), 1e-12);
  EXPECT_GT(r, 0.9);
  LipSyncOptions no_floor;
  no_floor.loudness_floor_dbfs = -1000.0;
  std::vector<double> raw(features.loudness_dbfs.begin(), features.loudness_dbfs.end());
  EXPECT_NEAR(lip_sync_correlation(open, kFps, features, no_floor), pearson_correlation(open, raw), 1e-12);
  EXPECT_NE(lip_sync_correlation(open, kFps, features, no_floor), r);
}

}  // namespace
}  // namespace t2s
