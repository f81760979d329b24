// The voice detector's training mixes: labels follow the voice, a band alone is labelled silent.
#include "think2sing/train/voice-mixes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "think2sing/audio/voice-detector.h"

namespace t2s {
namespace {

TEST(VoiceMixes, HopLabelsCoverTheSpans) {
  const auto l = hop_labels(16000, {{0.10, 0.20}, {0.5, 0.55}});  // 1 s: 100 hops
  ASSERT_EQ(l.size(), 100u);
  EXPECT_EQ(l[9], 0);
  EXPECT_EQ(l[10], 1);
  EXPECT_EQ(l[20], 1);
  EXPECT_EQ(l[21], 0);
  EXPECT_EQ(l[52], 1);
  int on = 0;
  for (auto v : l) on += v;
  EXPECT_EQ(on, 11 + 6);
}

TEST(VoiceMixes, ClipsAreLabelledByTheirVoiceAndNeverInABandAlone) {
  VoiceMaterial m;
  // A "voice": a 220 Hz tone with a harmonic, sung in the first half of each second.
  VoiceTrack voice{"tone", std::vector<float>(3 * 16000), {}};
  std::vector<std::pair<double, double>> spans;
  for (int s = 0; s < 3; ++s) spans.emplace_back(s, s + 0.5);
  for (std::size_t i = 0; i < voice.audio.size(); ++i) {
    const double t = static_cast<double>(i) / 16000.0;
    if (t - std::floor(t) < 0.5) voice.audio[i] = static_cast<float>(0.3 * std::sin(2 * M_PI * 220 * t) + 0.1 * std::sin(2 * M_PI * 440 * t));
  }
  voice.sung = hop_labels(voice.audio.size(), spans);
  m.voices.push_back(voice);
  VoiceTrack band{"noise", std::vector<float>(3 * 16000), {}};
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0f, 0.05f);
  for (auto& v : band.audio) v = g(rng);
  m.bands.push_back(band);
  const auto clips = make_voice_clips(m, 40, 2.0, 9, 1);
  ASSERT_EQ(clips.size(), 40u);
  int voiced_clips = 0;
  for (const auto& c : clips) {
    ASSERT_EQ(c.inputs.size(), c.hops() * kVoiceInputs);
    EXPECT_EQ(c.hops(), 200u);
    double on = 0;
    for (float l : c.labels) {
      EXPECT_TRUE(l == 0.0f || l == 1.0f);
      on += l;
    }
    // Labelled hops are the voice's half-seconds: about half of a voiced clip, none of a band alone.
    if (on > 0) {
      ++voiced_clips;
      EXPECT_NEAR(on / c.hops(), 0.5, 0.1);
    }
  }
  EXPECT_GT(voiced_clips, 20);  // 65 % of the mixes carry a voice
  EXPECT_LT(voiced_clips, 40);  // 20 % are a band alone
  // Deterministic for the seed.
  EXPECT_EQ(make_voice_clips(m, 3, 2.0, 9, 2)[1].labels, clips[1].labels);
}

}  // namespace
}  // namespace t2s
