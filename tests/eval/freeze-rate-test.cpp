// Freeze Rate: still motions, a ground truth with an analytic answer, thresholds and pose.
#include "think2sing/eval/freeze-rate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eval-fixtures.h"

namespace t2s {
namespace {

using test::builtin_head;
using test::kFps;

// An irrational frequency, so that the frames sample the sine's phase evenly (a rational one
// repeats the same few phases, quantising the rate in steps of a few percent).
const double kHz = 0.5 * (std::sqrt(5.0) - 1.0);

// One linear blendshape a(t) = amplitude * sin(2 pi f t): with no pose, every vertex moves by
// |d_v| |a_t - a_{t-1}|, so the face movement is proportional to |a_t - a_{t-1}|.
MotionSequence sine_smile(const HeadModel& head, std::size_t frames, double amplitude, double hz = kHz) {
  auto m = test::blank_motion(head, frames);
  const std::size_t c = test::expression_column(head, "mouthSmileLeft");
  for (std::size_t t = 0; t < frames; ++t)
    m.expression[t * m.num_expressions + c] = static_cast<float>(amplitude * std::sin(2 * M_PI * hz * t / kFps));
  return m;
}

// Fraction (percent) of |a_t - a_{t-1}| at or below `scale` times their mean.
double sampled_rate(std::size_t frames, double scale, double hz = kHz) {
  std::vector<double> d;
  for (std::size_t t = 1; t < frames; ++t)
    d.push_back(std::abs(std::sin(2 * M_PI * hz * t / kFps) - std::sin(2 * M_PI * hz * (t - 1) / kFps)));
  double mean = 0;
  for (double x : d) mean += x / d.size();
  int n = 0;
  for (double x : d) n += x <= mean / scale;
  return 100.0 * n / d.size();
}

TEST(FreezeRate, StillMotionsAreFullyFrozen) {
  const auto head = builtin_head();
  const auto gt = test::singing_motion(*head, 120);
  EXPECT_EQ(freeze_rate(*head, gt, test::blank_motion(*head, 120)).rate_percent, 100.0);
  const auto mean_gt = mean_gt_sequence(gt);
  ASSERT_EQ(mean_gt.frames(), gt.frames());
  const auto r = freeze_rate(*head, gt, mean_gt);
  EXPECT_EQ(r.rate_percent, 100.0);
  EXPECT_EQ(r.frames, 119u);
  EXPECT_GT(r.threshold_mm, 0.1);
  // The mean frame is the parameter mean: the neutral-centred jaw of the fixture is 0.12 rad.
  EXPECT_NEAR(mean_gt.jaw_pose[3 * 50], 0.12, 0.01);
  // Against a still ground truth (tau = 0), a still motion is frozen and a moving one is not.
  const auto still = test::blank_motion(*head, 120);
  EXPECT_EQ(freeze_rate(*head, still, still).rate_percent, 100.0);
  EXPECT_EQ(freeze_rate(*head, still, gt).rate_percent, 0.0);
}

TEST(FreezeRate, GroundTruthOwnRateMatchesTheSineAnswer) {
  const auto head = builtin_head();
  const std::size_t frames = 1800;  // 37 periods
  const auto gt = sine_smile(*head, frames, 0.8);
  const auto r = freeze_rate(*head, gt, gt);
  EXPECT_EQ(r.rate_percent, r.gt_rate_percent);
  const double one_frame = 100.0 / (frames - 1);
  EXPECT_NEAR(r.gt_rate_percent, sampled_rate(frames, 1.0), 1.01 * one_frame);
  // Continuous limit: |cos| <= its mean 2/pi for a fraction 1 - 2 acos(2/pi) / pi = 43.9 %.
  EXPECT_NEAR(r.gt_rate_percent, 100.0 * (1 - 2 * std::acos(2 / M_PI) / M_PI), 2.0);
  // Three times the amplitude: frozen where |cos| <= 2/(3 pi), 13.6 %; half: always below the mean.
  const auto big = freeze_rate(*head, gt, sine_smile(*head, frames, 2.4));
  EXPECT_NEAR(big.rate_percent, sampled_rate(frames, 3.0), 1.01 * one_frame);
  EXPECT_NEAR(big.rate_percent, 100.0 * (1 - 2 * std::acos(2 / (3 * M_PI)) / M_PI), 2.0);
  EXPECT_EQ(freeze_rate(*head, gt, sine_smile(*head, frames, 0.4)).rate_percent, 100.0);
}

TEST(FreezeRate, PercentileThresholdFlagsOnlyNearStillFrames) {
  const auto head = builtin_head();
  const auto gt = sine_smile(*head, 1800, 0.8);
  FreezeRateOptions o;
  o.threshold = FreezeRateOptions::Threshold::kGtPercentile;
  o.percentile = 0.05;
  const auto r = freeze_rate(*head, gt, gt, o);
  EXPECT_NEAR(r.gt_rate_percent, 5.0, 1.0);
  EXPECT_LT(r.threshold_mm, freeze_threshold_mm(frame_movement_mm(*head, gt, {}), {}));
  EXPECT_EQ(freeze_rate(*head, gt, test::blank_motion(*head, 1800), o).rate_percent, 100.0);
}

TEST(FreezeRate, HeadMotionCountsUnlessPoseIsZeroed) {
  const auto head = builtin_head();
  const auto gt = test::singing_motion(*head, 150);
  auto nodding = test::blank_motion(*head, 150);  // still face, moving head
  for (std::size_t t = 0; t < nodding.frames(); ++t) nodding.neck_pose[t * 3] = static_cast<float>(0.4 * std::sin(0.3 * t));
  EXPECT_LT(freeze_rate(*head, gt, nodding).rate_percent, 50.0);
  FreezeRateOptions face_only;
  face_only.full_pose = false;
  EXPECT_EQ(freeze_rate(*head, gt, nodding, face_only).rate_percent, 100.0);
}

TEST(FreezeRate, BlocksDoNotChangeTheMovement) {
  const auto head = builtin_head();
  const auto m = test::singing_motion(*head, 70);
  const auto whole = frame_movement_mm(*head, m, {}, 0, 1000);
  const auto pieces = frame_movement_mm(*head, m, {}, 0, 9);
  ASSERT_EQ(whole.size(), 69u);
  ASSERT_EQ(pieces.size(), whole.size());
  for (std::size_t t = 0; t < whole.size(); ++t) EXPECT_NEAR(pieces[t], whole[t], 1e-9) << t;
}

}  // namespace
}  // namespace t2s
