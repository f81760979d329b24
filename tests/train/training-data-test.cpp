// Unit tests of the training data side: window intensity normalisation, the deterministic sampler,
// evaluation windows, window subtitles and the checkpoint container.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "test-support.h"
#include "think2sing/core/error.h"
#include "think2sing/model/checkpoint-file.h"
#include "think2sing/model/generator.h"
#include "think2sing/model/model-inputs.h"
#include "think2sing/train/training-data.h"

namespace t2s {
namespace {

TrainingClip clip_of(std::size_t frames) {
  TrainingClip c;
  c.frames = frames;
  c.amplitude.resize(frames * 42);
  for (std::size_t k = 0; k < frames; ++k)
    for (int l = 0; l < 42; ++l) c.amplitude[k * 42 + l] = l == 5 ? 0.002f : 0.001f * static_cast<float>(k % 7) + l * 1e-4f;
  return c;
}

TEST(TrainingData, WindowIntensityIsInMinusOneOneAndConstantLandmarksGiveZero) {
  auto c = clip_of(40);
  std::vector<float> v(20 * 42), lo(42), hi(42);
  window_intensity(c, 3, 20, v.data(), lo.data(), hi.data());
  EXPECT_FLOAT_EQ(lo[0], 0.0f);
  EXPECT_FLOAT_EQ(hi[0], 0.006f);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(v[i * 42 + 5], 0.0f);  // max == min
    EXPECT_GE(v[i * 42], -1.0f);
    EXPECT_LE(v[i * 42], 1.0f);
  }
  // frame 3 + 4 = 7 -> k % 7 = 0 -> minimum -> -1; frame 3 + 3 = 6 -> 6 -> maximum -> 1
  EXPECT_FLOAT_EQ(v[4 * 42], -1.0f);
  EXPECT_FLOAT_EQ(v[3 * 42], 1.0f);
}

TEST(TrainingData, SamplerIsAPureFunctionOfSeedAndStep) {
  std::vector<TrainingClip> clips = {clip_of(50), clip_of(10), clip_of(200)};
  auto a = sample_windows(clips, 32, 16, 3, 7), b = sample_windows(clips, 32, 16, 3, 7), d = sample_windows(clips, 32, 16, 3, 8);
  bool differs = false;
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(a[i].clip, b[i].clip);
    EXPECT_EQ(a[i].start, b[i].start);
    EXPECT_NE(a[i].clip, 1);  // too short
    EXPECT_LE(a[i].start + 32, static_cast<int>(clips[a[i].clip].frames));
    differs |= a[i].clip != d[i].clip || a[i].start != d[i].start;
  }
  EXPECT_TRUE(differs);
  EXPECT_THROW(sample_windows(clips, 500, 4, 0, 0), UserError);
  auto e = evaluation_windows(clips, 32, 100);
  EXPECT_EQ(e.size(), 1u + 6u);  // 50 -> 1 window, 200 -> 6
}

TEST(TrainingData, WindowSubtitlesAreClippedWithTheirStartOffset) {
  std::vector<MotionSubtitle> subs = {{1.0, 2.0, Region::kEyes, "The eyes widen.", 0},
                                      {5.0, 6.0, Region::kNeck, "The head lifts", 0}};
  auto w = window_subtitles(subs, 30.0, 45, 30);  // frames 45..75: the first subtitle is 30..60
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].begin, 0);
  EXPECT_EQ(w[0].end, 15);
  EXPECT_EQ(w[0].start_offset, -15);
  EXPECT_EQ(w[0].end_offset, 15);  // tau_end = frame 60
  EXPECT_EQ(w[0].region, Region::kEyes);
}

// The arch-2 proxy: one fixed scale for every window (the train split's 99th percentile of |d|), so
// the same displacement gives the same intensity wherever it occurs, with its sign.
TEST(TrainingData, SignedIntensitiesUseOneFixedScaleForEveryWindow) {
  std::vector<TrainingClip> clips = {clip_of(200), clip_of(300)};
  for (auto& c : clips) {
    c.displacement.assign(c.frames * 84, 0.0f);
    for (std::size_t k = 0; k < c.frames; ++k) c.displacement[k * 84 + 1] = 0.004f * ((k % 10) / 9.0f) * (k % 20 < 10 ? 1.0f : -1.0f);
    c.neck.assign(c.frames * 3, 0.0f);
    c.audio.assign(c.frames * kInputChannels, 0.0f);
    c.motion.assign(c.frames * 3, 0.0f);
  }
  const NormStats st = compute_norm_stats(clips, 40);
  ASSERT_EQ(st.intensity_scale.size(), 84u);
  EXPECT_NEAR(st.intensity_scale[1], 0.004f, 1e-6f);
  EXPECT_FLOAT_EQ(st.intensity_scale[0], 2e-4f);  // a channel that never moves: the floor
  std::vector<float> a(40 * 84), b(40 * 84);
  window_signed_intensity(clips[0], 0, 40, st.intensity_scale, a.data());
  window_signed_intensity(clips[1], 100, 40, st.intensity_scale, b.data());  // same phase of the pattern
  for (int i = 0; i < 40; ++i) EXPECT_FLOAT_EQ(a[i * 84 + 1], b[i * 84 + 1]);
  EXPECT_FLOAT_EQ(a[9 * 84 + 1], 1.0f);    // the largest raise of the corpus
  EXPECT_FLOAT_EQ(a[19 * 84 + 1], -1.0f);  // the largest lower: the sign is kept
  // a dataset built before the signed proxy: no scale
  clips[1].displacement.clear();
  EXPECT_TRUE(compute_norm_stats(clips, 40).intensity_scale.empty());
}

TEST(TrainingData, TheNeckLimitKneesAtTheCorpussP99PerAxis) {
  std::vector<TrainingClip> clips = {clip_of(100), clip_of(100)};
  for (auto& c : clips) {
    c.neck.assign(c.frames * 3, 0.0f);
    c.audio.assign(c.frames * kInputChannels, 0.0f);
    c.motion.assign(c.frames * 3, 0.0f);
    for (std::size_t k = 0; k < c.frames; ++k) {
      c.neck[k * 3 + 1] = (k % 2 ? -1.0f : 1.0f) * 0.001f * static_cast<float>(k);  // yaw: |angle| 0 .. 0.099 rad
      c.neck[k * 3 + 2] = 0.2f;                                                     // roll: always 0.2
    }
  }
  const std::vector<float> p99 = neck_p99(clips);
  ASSERT_EQ(p99.size(), 3u);
  EXPECT_FLOAT_EQ(p99[0], 1e-3f);  // pitch never moves: the floor
  EXPECT_FLOAT_EQ(p99[1], 0.098f);  // core/quantile.h: the 200 sorted |yaw| at index floor(0.99 x 199) = 197
  EXPECT_FLOAT_EQ(p99[2], 0.2f);
  NormStats st = compute_norm_stats(clips, 40);
  EXPECT_EQ(st.neck_p99, p99);
  EXPECT_EQ(norm_stats_from_json(norm_stats_json(st)).neck_p99, p99);
  nlohmann::json old = norm_stats_json(st);
  old.erase("neck_p99");
  EXPECT_TRUE(norm_stats_from_json(old).neck_p99.empty());  // a checkpoint from before it
  old["neck_p99"] = {0.1, -0.1, 0.1};
  EXPECT_THROW(norm_stats_from_json(old), UserError);

  const auto limits = neck_limits({0.1f, 0.2f, 0.4f});
  const double deg = M_PI / 180.0;
  EXPECT_DOUBLE_EQ(limits[0].knee, double(0.1f));
  EXPECT_DOUBLE_EQ(limits[0].limit, double(0.1f) * kNeckHeadroom);
  EXPECT_NEAR(limits[2].limit, kNeckLimitDeg * deg, 1e-12);  // 0.4 rad * 1.2 would pass 25 degrees
  for (const auto& l : neck_limits({})) {
    EXPECT_DOUBLE_EQ(l.knee, kNeckKneeDeg * deg);
    EXPECT_DOUBLE_EQ(l.limit, kNeckLimitDeg * deg);
  }
  // unchanged to the knee, then compressed, rising, and never past the limit
  EXPECT_DOUBLE_EQ(limit_neck_angle(-0.09, 0.1, 0.12), -0.09);
  EXPECT_LE(limit_neck_angle(3.0, 0.1, 0.12), 0.12);
  double last = 0.1;
  for (double a = 0.105; a < 0.16; a += 0.005) {
    const double y = limit_neck_angle(a, 0.1, 0.12);
    EXPECT_GT(y, last);
    EXPECT_LT(y, 0.12);
    EXPECT_DOUBLE_EQ(limit_neck_angle(-a, 0.1, 0.12), -y);
    last = y;
  }
}

TEST(CheckpointFile, RoundTripsAndRefusesWrongOrCorruptFiles) {
  auto dir = test::scratch_dir("checkpoint-file");
  CheckpointFile f{{{"kind", "x"}, {"step", 3}}, std::string("\x01\x02weights", 9)};
  write_checkpoint_file(dir / "a.t2s", f);
  auto g = read_checkpoint_file(dir / "a.t2s");
  EXPECT_EQ(g.header, f.header);
  EXPECT_EQ(g.archive, f.archive);
  std::string bytes = test::read_file(dir / "a.t2s");
  auto expect_refused = [&](const std::string& content, const std::string& what) {
    test::write_file(dir / "b.t2s", content);
    try {
      read_checkpoint_file(dir / "b.t2s");
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::string flipped = bytes;
  flipped[bytes.size() - 2] ^= 0x40;
  expect_refused(flipped, "checksum");
  expect_refused(bytes.substr(0, bytes.size() - 3), "truncated");
  expect_refused("PK\x03\x04 this is a zip", "not a think2sing checkpoint");
  std::string v2 = bytes;
  v2[8] = 2;
  expect_refused(v2, "format version 2");
}

}  // namespace
}  // namespace t2s
