// The generator's audio input: the arch-3 beat phase (model/model-inputs.h).
#include <gtest/gtest.h>

#include <cmath>

#include "think2sing/model/model-config.h"
#include "think2sing/model/model-inputs.h"

namespace t2s {
namespace {

// Beats every 0.6 s from 1.0 s (100 bpm; 18 frames at 30 fps): one cycle per beat in channels 0-1, per two
// beats (a sway's period) in 2-3, per four in 4-5; continued before the first and after the last beat.
TEST(BeatPhase, CyclesOncePerBeatPerTwoAndPerFourBeats) {
  std::vector<double> beats;
  for (int k = 0; k < 12; ++k) beats.push_back(1.0 + 0.6 * k);
  const std::size_t T = 300;  // 10 s: past the last beat (7.6 s)
  const auto ch = beat_phase_channels(beats, T, 30.0);
  ASSERT_EQ(ch.size(), T * kBeatChannels);
  auto at = [&](double seconds, int c) { return ch[static_cast<std::size_t>(std::lround(seconds * 30.0)) * kBeatChannels + c]; };
  for (double t : {1.0, 2.8, 4.0, 7.6, 9.4}) {  // on a beat: phase k, integer
    EXPECT_NEAR(at(t, 0), 1.0, 1e-4) << t;
    EXPECT_NEAR(at(t, 1), 0.0, 1e-4) << t;
  }
  EXPECT_NEAR(at(1.3, 0), -1.0, 1e-4);  // half-way between beats
  // two beats' period: beat 0 at +1, beat 1 at -1, beat 2 at +1
  EXPECT_NEAR(at(1.0, 2), 1.0, 1e-4);
  EXPECT_NEAR(at(1.6, 2), -1.0, 1e-4);
  EXPECT_NEAR(at(2.2, 2), 1.0, 1e-4);
  // four beats' period: a quarter cycle per beat
  EXPECT_NEAR(at(1.6, 4), 0.0, 1e-4);
  EXPECT_NEAR(at(1.6, 5), 1.0, 1e-4);
  EXPECT_NEAR(at(2.2, 4), -1.0, 1e-4);
  // before the first beat the phase runs on at the median interval: 0.6 s earlier is beat -1
  EXPECT_NEAR(at(0.4, 2), -1.0, 1e-4);
  for (float v : ch) EXPECT_LE(std::abs(v), 1.0f + 1e-6f);
}

TEST(BeatPhase, NoPulseGivesZeroChannelsAndTheAcousticChannelsStayFirst) {
  EXPECT_EQ(beat_phase_channels({1.0, 1.5, 2.0}, 60, 30.0), std::vector<float>(60 * kBeatChannels, 0.0f));  // < 4 beats
  FrameFeatures f;
  f.fps = 30.0;
  f.mel_bands = 80;
  f.log_mel.assign(10 * 80, -3.0f);
  f.f0_hz.assign(10, 200.0f);
  f.voicing.assign(10, 1.0f);
  f.loudness_dbfs.assign(10, -30.0f);
  f.onset_strength.assign(10, 0.25f);
  const auto a = audio_channels(f, {0.0, 0.1, 0.2, 0.3});
  ASSERT_EQ(a.size(), 10u * kInputChannels);
  EXPECT_FLOAT_EQ(a[80], 1.0f);  // log2(200 / 100)
  EXPECT_FLOAT_EQ(a[82], -0.5f);
  EXPECT_FLOAT_EQ(a[83], 0.25f);
  EXPECT_NEAR(a[3 * kInputChannels + kAudioChannels], 1.0f, 1e-5);  // frame 3 = 0.1 s: on beat 1
}

}  // namespace
}  // namespace t2s
