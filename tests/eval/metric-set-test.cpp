// evaluate_pair against the individual metrics, subtitle adherence on planted events, and the
// set summary.
#include "think2sing/eval/metric-set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "eval-fixtures.h"
#include "think2sing/annotate/annotator.h"

namespace t2s {
namespace {

using test::builtin_head;
using test::kFps;

// A strong brow raise over [brow_at, brow_at + 1.5] s and a 25 degree head turn over 4.5-6.5 s.
MotionSequence planted(const HeadModel& head, double brow_at) {
  auto m = test::blank_motion(head, static_cast<std::size_t>(8 * kFps));
  const std::size_t brow = test::expression_column(head, "browInnerUp");
  for (std::size_t t = 0; t < m.frames(); ++t) {
    const double s = t / kFps;
    m.expression[t * m.num_expressions + brow] = 0.85f * test::pulse(s, brow_at, brow_at + 1.5);
    m.neck_pose[t * 3 + 1] = static_cast<float>(25.0 * M_PI / 180.0) * test::pulse(s, 4.5, 6.5);
  }
  return m;
}

std::vector<double> beats_every(double period, double until) {
  std::vector<double> b;
  for (double t = 0.25; t < until; t += period) b.push_back(t);
  return b;
}

TEST(MetricSet, EvaluatePairMatchesTheIndividualMetrics) {
  const auto head = builtin_head();
  const auto gt = test::singing_motion(*head, 300), gen = test::singing_motion(*head, 290, 0.4);
  const auto beats = beats_every(0.5, 10.0);
  FrameFeatures features;
  features.fps = kFps;
  for (std::size_t k = 0; k < 300; ++k) {
    features.loudness_dbfs.push_back(static_cast<float>(-30 + 10 * std::sin(0.2 * k)));
    features.f0_hz.push_back(0.0f);
  }
  EvaluationOptions options;
  options.block_frames = 37;
  std::vector<std::int64_t> steps;
  const Progress progress(ProgressFn([&](std::int64_t s, std::int64_t total, std::string_view) { steps.push_back(s * 1000 + total); }));
  const auto m = evaluate_pair(*head, gt, gen, {.music_beats_s = &beats, .features = &features}, options, progress);
  EXPECT_EQ(m.frames, 290u);
  EXPECT_EQ(m.gt_frames, 300u);
  const auto v = vertex_errors(*head, gt, gen);
  EXPECT_NEAR(m.vertex.lve_mm, v.lve_mm, 1e-9 * v.lve_mm);
  EXPECT_NEAR(m.vertex.lve_sq_mm2, v.lve_sq_mm2, 1e-9 * v.lve_sq_mm2);
  EXPECT_NEAR(m.vertex.fve_mm, v.fve_mm, 1e-9 * v.fve_mm);
  const auto f = freeze_rate(*head, gt, gen);
  EXPECT_EQ(m.freeze.frozen, f.frozen);
  EXPECT_NEAR(m.freeze.threshold_mm, f.threshold_mm, 1e-9);
  const auto d = upper_face_dynamics_deviation(*head, gt, gen);
  EXPECT_NEAR(m.fdd.fdd_mm2, d.fdd_mm2, 1e-9);
  ASSERT_TRUE(m.ba && m.gt_ba);
  auto gt_cut = gt;  // the compared frames
  gt_cut.expression.resize(290 * gt.num_expressions);
  for (auto* x : {&gt_cut.jaw_pose, &gt_cut.neck_pose, &gt_cut.global_pose}) x->resize(290 * 3);
  EXPECT_NEAR(*m.ba, beat_alignment(*head, gen, beats), 1e-9);
  EXPECT_NEAR(*m.gt_ba, beat_alignment(*head, gt_cut, beats), 1e-9);
  EXPECT_GT(*m.gt_ba, 0.0);
  ASSERT_TRUE(m.lip_sync && m.gt_lip_sync);
  EXPECT_NEAR(*m.lip_sync, lip_sync_correlation(*head, gen, features), 1e-9);
  EXPECT_NEAR(*m.gt_lip_sync, lip_sync_correlation(*head, gt_cut, features), 1e-9);
  EXPECT_FALSE(m.adherence.has_value());
  // Two passes of 8 blocks of 37 frames.
  ASSERT_EQ(steps.size(), 16u);
  EXPECT_EQ(steps.back(), 16 * 1000 + 16);
}

TEST(MetricSet, AdherenceToPlantedSubtitles) {
  const auto head = builtin_head();
  const auto gt = planted(*head, 1.5);
  const auto subtitles = annotate_motion(*head, gt, {}).subtitles();
  ASSERT_EQ(subtitles.size(), 2u) << write_motion_subtitles(subtitles);
  const EvaluationInputs inputs{.subtitles = &subtitles};

  const auto same = evaluate_pair(*head, gt, gt, inputs);
  ASSERT_TRUE(same.adherence && same.gt_adherence);
  EXPECT_EQ(same.adherence->f1(Region::kEyebrows), 1.0);
  EXPECT_EQ(same.adherence->f1(Region::kNeck), 1.0);
  EXPECT_EQ(same.adherence->mean_f1().value(), 1.0);
  EXPECT_EQ(same.gt_adherence->micro_f1(), 1.0);

  // The brow raise 2 s late: the neck still matches, the brows do not.
  const auto late = evaluate_pair(*head, gt, planted(*head, 3.5), inputs);
  EXPECT_EQ(late.adherence->f1(Region::kEyebrows), 0.0);
  EXPECT_EQ(late.adherence->f1(Region::kNeck), 1.0);
  EXPECT_EQ(late.adherence->mean_f1().value(), 0.5);
  EXPECT_EQ(late.gt_adherence->mean_f1().value(), 1.0);

  const auto still = evaluate_pair(*head, gt, test::blank_motion(*head, gt.frames()), inputs);
  EXPECT_EQ(still.adherence->total().matched, 0);
  EXPECT_EQ(still.adherence->total().truth, 2);
  EXPECT_EQ(still.adherence->mean_f1().value(), 0.0);
  EXPECT_EQ(still.freeze.rate_percent, 100.0);
}

TEST(MetricSet, MeanGtBaselineIsFrozenButClose) {
  const auto head = builtin_head();
  const auto gt = test::singing_motion(*head, 240);
  const auto m = evaluate_pair(*head, gt, mean_gt_sequence(gt));
  EXPECT_EQ(m.freeze.rate_percent, 100.0);
  EXPECT_GT(m.freeze.gt_rate_percent, 20.0);
  EXPECT_LT(m.freeze.gt_rate_percent, 80.0);
  EXPECT_GT(m.vertex.lve_mm, 1.0);
  EXPECT_GT(m.fdd.fdd_mm2, 0.0);  // the still baseline has none of the ground truth's dynamics
  EXPECT_FALSE(m.ba.has_value());
}

TEST(MetricSet, SummaryPoolsFramesAndAveragesSequences) {
  const auto head = builtin_head();
  const auto gt1 = test::singing_motion(*head, 200), gen1 = test::singing_motion(*head, 200, 0.3);
  const auto gt2 = test::singing_motion(*head, 100, 2.0), gen2 = mean_gt_sequence(gt2);
  const std::vector<MetricSet> pairs{evaluate_pair(*head, gt1, gen1), evaluate_pair(*head, gt2, gen2)};
  MotionFeatureMoments gt_set(head->num_expressions()), gen_set(head->num_expressions());
  gt_set.add(gt1), gt_set.add(gt2), gen_set.add(gen1), gen_set.add(gen2);
  const auto s = summarize(pairs, motion_fid(gt_set, gen_set));
  EXPECT_EQ(s.sequences, 2u);
  EXPECT_EQ(s.frames, 300u);
  EXPECT_NEAR(s.lve_mm, (pairs[0].vertex.lve_mm * 200 + pairs[1].vertex.lve_mm * 100) / 300, 1e-9);
  EXPECT_NEAR(s.fve_mm, (pairs[0].vertex.fve_mm * 200 + pairs[1].vertex.fve_mm * 100) / 300, 1e-9);
  EXPECT_NEAR(s.freeze_rate_percent, 100.0 * (pairs[0].freeze.frozen + 99) / (199 + 99), 1e-9);
  EXPECT_NEAR(s.fdd_mm2, (pairs[0].fdd.fdd_mm2 + pairs[1].fdd.fdd_mm2) / 2, 1e-12);
  ASSERT_TRUE(s.fid.has_value());
  EXPECT_GT(s.fid->fid_fm, 0.0);
  EXPECT_GT(s.fid->fid_delta_fm, 0.0);
  EXPECT_FALSE(s.ba.has_value());

  const auto j = nlohmann::json::parse(metric_summary_json(s));
  EXPECT_NEAR(j.at("lve_mm").get<double>(), s.lve_mm, 1e-9);
  EXPECT_NEAR(j.at("snd").get<double>(), s.fid->snd, 1e-9);
  EXPECT_NEAR(j.at("fdd_paper").get<double>(), 100 * s.fdd_mm2, 1e-9);
  EXPECT_TRUE(j.at("ba").is_null());
  const auto p = nlohmann::json::parse(metric_set_json(pairs[1]));
  EXPECT_EQ(p.at("freeze_rate_percent").get<double>(), 100.0);
  EXPECT_EQ(p.at("frames").get<int>(), 100);
}

}  // namespace
}  // namespace t2s
