// FDD: zero for identical motion, its sign, and the value of a single linear blendshape.
#include "think2sing/eval/upper-face-dynamics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eval-fixtures.h"

namespace t2s {
namespace {

using test::builtin_head;

MotionSequence brow_wave(const HeadModel& head, std::size_t frames, double amplitude) {
  auto m = test::blank_motion(head, frames);
  const std::size_t c = test::expression_column(head, "browInnerUp");
  for (std::size_t t = 0; t < frames; ++t)
    m.expression[t * m.num_expressions + c] = static_cast<float>(amplitude * (0.5 + 0.5 * std::sin(0.21 * t)));
  return m;
}

TEST(UpperFaceDynamics, RegionIsForeheadAndEyes) {
  const auto head = builtin_head();
  const auto u = upper_face_vertices(*head);
  EXPECT_TRUE(std::is_sorted(u.begin(), u.end()));
  EXPECT_EQ(std::adjacent_find(u.begin(), u.end()), u.end());
  EXPECT_GE(u.size(), head->region(HeadRegion::kForehead).size());
  EXPECT_GE(u.size(), head->region(HeadRegion::kEyeRegion).size());
  for (int v : head->region(HeadRegion::kEyeRegion)) EXPECT_TRUE(std::binary_search(u.begin(), u.end(), v));
}

TEST(UpperFaceDynamics, IdenticalIsZeroAndSignFollowsWhoMovesMore) {
  const auto head = builtin_head();
  const auto lively = brow_wave(*head, 120, 0.9), calm = brow_wave(*head, 120, 0.3), still = test::blank_motion(*head, 120);
  EXPECT_EQ(upper_face_dynamics_deviation(*head, lively, lively).fdd_mm2, 0.0);
  const auto under = upper_face_dynamics_deviation(*head, lively, calm);
  EXPECT_GT(under.fdd_mm2, 0.0);  // the generated face moves less than the ground truth
  const auto over = upper_face_dynamics_deviation(*head, calm, lively);
  EXPECT_LT(over.fdd_mm2, 0.0);
  EXPECT_NEAR(over.fdd_mm2, -under.fdd_mm2, 1e-9);
  const auto none = upper_face_dynamics_deviation(*head, lively, still);
  EXPECT_EQ(none.generated_mm2, 0.0);  // the template itself: no displacement at all
  EXPECT_EQ(none.fdd_mm2, none.gt_mm2);
  EXPECT_EQ(none.fdd_paper(), 100.0 * none.fdd_mm2);
}

TEST(UpperFaceDynamics, SingleBlendshapeHasTheClosedForm) {
  // x_{t,v} - x0_v = a_t d_v, so ||.||^2 = a_t^2 |d_v|^2 and std_t = |d_v|^2 std(a^2).
  const auto head = builtin_head();
  const auto& d = test::linear(*head).data();
  const std::size_t c = test::expression_column(*head, "browInnerUp"), e = d.num_expression;
  const auto m = brow_wave(*head, 200, 0.8);
  double s1 = 0, s2 = 0;
  for (std::size_t t = 0; t < m.frames(); ++t) {
    const double a2 = std::pow(static_cast<double>(m.expression[t * m.num_expressions + c]), 2);
    s1 += a2, s2 += a2 * a2;
  }
  const double n = static_cast<double>(m.frames());
  const double std_a2 = std::sqrt(s2 / n - (s1 / n) * (s1 / n));
  const auto u = upper_face_vertices(*head);
  double mean_d2 = 0;
  for (int v : u) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += std::pow(1000.0 * d.exprdirs[(v * 3 + k) * e + c], 2);
    mean_d2 += d2 / u.size();
  }
  const double expected = std_a2 * mean_d2;
  const auto r = upper_face_dynamics_deviation(*head, m, test::blank_motion(*head, 200));
  EXPECT_GT(expected, 0.1);  // a 9 mm inner-brow raise is visible in the mean over the upper face
  EXPECT_NEAR(r.gt_mm2, expected, 1e-3 * expected);
  // Head pose does not count.
  auto turned = m;
  for (std::size_t t = 0; t < turned.frames(); ++t) turned.neck_pose[t * 3 + 1] = static_cast<float>(0.3 * std::sin(0.1 * t));
  EXPECT_NEAR(upper_face_dynamics_deviation(*head, turned, m).fdd_mm2, 0.0, 1e-6);
}

}  // namespace
}  // namespace t2s
