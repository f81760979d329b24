// The Fréchet distance against closed forms, the moment accumulator, and FID_fm / FID_dfm / SND.
#include "think2sing/eval/motion-fid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eval-fixtures.h"
#include "think2sing/core/error.h"

namespace t2s {
namespace {

TEST(FrechetDistance, DiagonalGaussiansMatchTheClosedForm) {
  // Commuting covariances: d^2 = |mu1 - mu2|^2 + sum_i (s1_i - s2_i)^2 with s the standard deviations.
  const std::vector<double> mu1{1, 2, 3}, mu2{0, 2.5, 1};
  const std::vector<double> s1{4, 0, 0, 0, 1, 0, 0, 0, 0.25}, s2{1, 0, 0, 0, 9, 0, 0, 0, 0.25};
  const double expected = (1 + 0.25 + 4) + ((2 - 1) * (2 - 1) + (1 - 3) * (1 - 3) + 0);
  EXPECT_NEAR(frechet_distance(mu1, s1, mu2, s2), expected, 1e-9);
  EXPECT_NEAR(frechet_distance(mu1, s1, mu1, s1), 0.0, 1e-9);
}

TEST(FrechetDistance, NonCommutingCovariancesMatchTheTwoByTwoClosedForm) {
  // For 2x2 PSD M: tr sqrt(M) = sqrt(tr M + 2 sqrt(det M)); with M = S1 S2 (same eigenvalues as
  // S1^1/2 S2 S1^1/2).
  const std::vector<double> mu1{0.5, -1}, mu2{0, 0};
  const std::vector<double> s1{2, 0.8, 0.8, 1}, s2{1, -0.3, -0.3, 0.5};
  const double p00 = s1[0] * s2[0] + s1[1] * s2[2], p11 = s1[2] * s2[1] + s1[3] * s2[3];
  const double det = (s1[0] * s1[3] - s1[1] * s1[2]) * (s2[0] * s2[3] - s2[1] * s2[2]);
  const double tr_sqrt = std::sqrt(p00 + p11 + 2 * std::sqrt(det));
  const double expected = 0.25 + 1 + (2 + 1) + (1 + 0.5) - 2 * tr_sqrt;
  EXPECT_NEAR(frechet_distance(mu1, s1, mu2, s2), expected, 1e-9);
  EXPECT_NEAR(frechet_distance(mu1, s1, mu2, s2), frechet_distance(mu2, s2, mu1, s1), 1e-9);  // symmetric
}

TEST(GaussianMoments, MatchesTwoPassStatisticsAndMerges) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<std::array<double, 3>> xs(500);
  for (auto& x : xs) x = {100 + n(rng), 3 * n(rng) + 0.5 * x[0], -2 + 0.1 * n(rng)};  // far from 0, correlated
  GaussianMoments all(3), first(3), second(3);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    all.add(xs[i].data());
    (i < 200 ? first : second).add(xs[i].data());
  }
  first.merge(second);
  std::array<double, 3> mean{};
  for (const auto& x : xs)
    for (int k = 0; k < 3; ++k) mean[k] += x[k] / xs.size();
  const auto m = all.mean(), c = all.covariance(), mc = first.covariance();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m[i], mean[i], 1e-9);
    EXPECT_NEAR(first.mean()[i], mean[i], 1e-9);
    for (int j = 0; j < 3; ++j) {
      double cov = 0;
      for (const auto& x : xs) cov += (x[i] - mean[i]) * (x[j] - mean[j]) / (xs.size() - 1);  // N - 1, as np.cov
      EXPECT_NEAR(c[i * 3 + j], cov, 1e-9);
      EXPECT_NEAR(mc[i * 3 + j], cov, 1e-9);
    }
  }
}

// A motion whose features are iid Gaussian in three coordinates (expression 0, jaw x, neck y).
MotionSequence gaussian_motion(std::size_t frames, std::size_t e, const std::array<double, 3>& mu,
                               const std::array<double, 3>& sd, unsigned seed) {
  auto m = MotionSequence::zeros(frames, e, 30.0f, "t2s-head-v1");
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (std::size_t t = 0; t < frames; ++t) {
    m.expression[t * e] = static_cast<float>(mu[0] + sd[0] * n(rng));
    m.jaw_pose[t * 3] = static_cast<float>(mu[1] + sd[1] * n(rng));
    m.neck_pose[t * 3 + 1] = static_cast<float>(mu[2] + sd[2] * n(rng));
  }
  return m;
}

TEST(MotionFid, IdenticalSetsGiveZero) {
  const auto head = test::builtin_head();
  std::vector<MotionSequence> set{test::singing_motion(*head, 200), test::singing_motion(*head, 150, 1.3)};
  const auto r = motion_fid(set, set, head->num_expressions());
  EXPECT_EQ(r.gt_frames, 350u);
  EXPECT_NEAR(r.fid_fm, 0.0, 1e-6);
  EXPECT_NEAR(r.fid_delta_fm, 0.0, 1e-6);
  EXPECT_EQ(r.snd, r.fid_fm + r.fid_delta_fm);
}

TEST(MotionFid, SampledGaussiansApproachTheClosedForm) {
  const std::size_t e = 42, frames = 20000;
  const std::array<double, 3> mu1{0.5, 0.1, 0.0}, sd1{0.2, 0.05, 0.1};
  const std::array<double, 3> mu2{0.3, 0.15, 0.1}, sd2{0.4, 0.05, 0.3};
  MotionFeatureMoments a(e), b(e);
  a.add(gaussian_motion(frames, e, mu1, sd1, 1));
  b.add(gaussian_motion(frames / 2, e, mu2, sd2, 2));
  b.add(gaussian_motion(frames / 2, e, mu2, sd2, 3));
  const auto r = motion_fid(a, b);
  double mean_term = 0, sd_term = 0;
  for (int k = 0; k < 3; ++k) {
    mean_term += (mu1[k] - mu2[k]) * (mu1[k] - mu2[k]);
    sd_term += (sd1[k] - sd2[k]) * (sd1[k] - sd2[k]);
  }
  // Features: d^2 = |dmu|^2 + sum (sd1 - sd2)^2 = 0.05 + 0.08 = 0.13. Deltas of iid frames are
  // N(0, 2 sd^2): d^2 = 2 sum (sd1 - sd2)^2 = 0.16. The other 42 coordinates are 0 in both.
  EXPECT_NEAR(r.fid_fm, mean_term + sd_term, 0.03 * (mean_term + sd_term));
  EXPECT_NEAR(r.fid_delta_fm, 2 * sd_term, 0.03 * 2 * sd_term);
  EXPECT_NEAR(r.snd, mean_term + 3 * sd_term, 0.03 * (mean_term + 3 * sd_term));
}

TEST(MotionFid, DeltasStayWithinASequence) {
  // Two constant sequences at different levels: the frames spread, the deltas are all zero (a
  // delta across the two sequences would not be).
  const std::size_t e = 4;
  auto lo = MotionSequence::zeros(50, e, 30.0f, "x"), hi = lo;
  for (std::size_t t = 0; t < 50; ++t) hi.jaw_pose[t * 3] = 0.3f;
  MotionFeatureMoments m(e);
  m.add(lo);
  m.add(hi);
  EXPECT_EQ(m.deltas().count(), 98u);
  for (double c : m.deltas().covariance()) EXPECT_EQ(c, 0.0);
  EXPECT_GT(m.frames().covariance()[4 * 10 + 4], 0.02);  // jaw x variance
}

TEST(MotionFid, RejectsMoreExpressionsThanTheFeatures) {
  MotionFeatureMoments m(3);
  EXPECT_THROW(m.add(MotionSequence::zeros(10, 5, 30.0f, "x")), UserError);
  MotionFeatureMoments one(3), other(3);
  one.add(MotionSequence::zeros(2, 3, 30.0f, "x"));
  other.add(MotionSequence::zeros(20, 3, 30.0f, "x"));
  EXPECT_THROW(motion_fid(one, other), UserError);  // one delta is not a distribution
}

}  // namespace
}  // namespace t2s
