// f0 and voicing of synthetic tones; note names and MIDI conversion.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "think2sing/audio/pitch-tracker.h"

using namespace t2s;

namespace {

std::vector<float> harmonic_tone(double f0, int n, int sample_rate = 16000) {
  std::vector<float> x(n);
  for (int i = 0; i < n; ++i) {
    double v = 0.0;
    for (int h = 1; h <= 6; ++h) v += std::sin(2 * M_PI * f0 * h * i / sample_rate) / h;
    x[i] = static_cast<float>(0.3 * v);
  }
  return x;
}

}  // namespace

TEST(PitchTracker, FindsTheNoteOfHarmonicTonesAcrossTheSingingRange) {
  PitchTracker tracker;
  for (int midi : {43, 48, 55, 60, 64, 69, 76, 81}) {  // G2 .. A5
    const auto x = harmonic_tone(midi_to_hz(midi), 1024);
    const PitchEstimate e = tracker.estimate(x.data());
    ASSERT_TRUE(e.voiced()) << midi;
    EXPECT_NEAR(hz_to_midi(e.f0_hz), midi, 0.2) << midi;
    EXPECT_GT(e.confidence, 0.9) << midi;
  }
}

TEST(PitchTracker, NoiseAndSilenceAreUnvoiced) {
  PitchTracker tracker;
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.2f);
  int voiced = 0;
  for (int k = 0; k < 50; ++k) {
    std::vector<float> x(1024);
    for (auto& v : x) v = noise(rng);
    voiced += tracker.estimate(x.data()).voiced();
  }
  EXPECT_LE(voiced, 2);
  std::vector<float> silence(1024, 0.0f);
  EXPECT_FALSE(tracker.estimate(silence.data()).voiced());
  EXPECT_EQ(tracker.estimate(silence.data()).confidence, 0.0);
  // A clear tone below the silence level is unvoiced too.
  auto quiet = harmonic_tone(220.0, 1024);
  for (auto& v : quiet) v *= 1e-4f;
  EXPECT_FALSE(tracker.estimate(quiet.data()).voiced());
}

TEST(PitchTracker, NoteNamesAndMidi) {
  int m = 0;
  ASSERT_TRUE(parse_note_name("A4", &m));
  EXPECT_EQ(m, 69);
  ASSERT_TRUE(parse_note_name("C4", &m));
  EXPECT_EQ(m, 60);
  ASSERT_TRUE(parse_note_name("Bb3", &m));
  EXPECT_EQ(m, 58);
  ASSERT_TRUE(parse_note_name("F#2", &m));
  EXPECT_EQ(m, 42);
  ASSERT_TRUE(parse_note_name("c5", &m));
  EXPECT_EQ(m, 72);
  EXPECT_FALSE(parse_note_name("H4", &m));
  EXPECT_FALSE(parse_note_name("C", &m));
  EXPECT_FALSE(parse_note_name("C4x", &m));
  EXPECT_NEAR(hz_to_midi(440.0), 69.0, 1e-12);
  EXPECT_NEAR(midi_to_hz(81.0), 880.0, 1e-9);
  EXPECT_NEAR(hz_to_midi(midi_to_hz(47.3)), 47.3, 1e-9);
}
