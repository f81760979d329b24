// The seam statistic: smooth motion is seamless, a step at the joins is not.
#include <gtest/gtest.h>

#include <cmath>

#include "think2sing/eval/seam.h"

namespace t2s {
namespace {

MotionSequence sine(std::size_t frames, float step_at_joins, const std::vector<int>& joins) {
  MotionSequence m = MotionSequence::zeros(frames, 4, 30.0f, "t2s-head-v1");
  float offset = 0.0f;
  std::size_t next = 0;
  for (std::size_t t = 0; t < frames; ++t) {
    if (next < joins.size() && static_cast<int>(t) == joins[next]) {
      offset += step_at_joins;
      ++next;
    }
    // incommensurate frequencies: the joins sample every phase of the motion
    for (std::size_t k = 0; k < 4; ++k)
      m.expression[t * 4 + k] = 0.2f * std::sin(0.0713f * t + k) + 0.1f * std::sin(0.1537f * t + 2 * k) +
                                0.15f * std::sin(0.0311f * t) + offset;
    m.jaw_pose[t * 3] = 0.1f * std::sin(0.05f * t);
  }
  return m;
}

std::vector<int> every(int hop, int frames) {
  std::vector<int> j;
  for (int f = hop; f < frames; f += hop) j.push_back(f);
  return j;
}

TEST(Seam, SmoothMotionIsSeamless) {
  const auto joins = every(90, 3000);
  const SeamStats s = seam_statistic(sine(3000, 0.0f, joins), joins);
  EXPECT_EQ(s.joins, static_cast<int>(joins.size()));
  EXPECT_NEAR(s.mean_join, s.mean_inside, 0.2 * s.mean_inside);
  EXPECT_TRUE(s.seamless()) << s.mean_join << " " << s.mean_inside << " " << s.joins_above_p99 << "/" << s.joins;
}

TEST(Seam, AStepAtEveryJoinIsASeam) {
  const auto joins = every(90, 3000);
  const SeamStats s = seam_statistic(sine(3000, 0.05f, joins), joins);
  EXPECT_GT(s.mean_join, 2.0 * s.mean_inside);
  EXPECT_EQ(s.joins_above_p99, s.joins);
  EXPECT_FALSE(s.seamless());
}

TEST(Seam, JoinsOutsideTheMotionAreIgnored) {
  const SeamStats s = seam_statistic(sine(100, 0.0f, {}), {0, 100, 250, -3});
  EXPECT_EQ(s.joins, 0);
  EXPECT_TRUE(s.seamless());
}

}  // namespace
}  // namespace t2s
