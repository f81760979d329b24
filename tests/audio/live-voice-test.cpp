#include "think2sing/audio/live-voice.h"

#include <gtest/gtest.h>

#include <cmath>

namespace t2s {
namespace {

// `seconds` of notes, each `note_s` long, cycling through 220 / 262 / 330 Hz at -20 dB, each
// note's pitch wavering by +-`vibrato_st` semitones at 5.5 Hz; a rest (silence) of 0.1 s after
// each note.
FrameFeatures notes(double seconds, double note_s, double vibrato_st) {
  FrameFeatures f;
  f.fps = 30.0;
  f.mel_bands = 1;
  const double pitches[3] = {220.0, 262.0, 330.0};
  const auto frames = static_cast<std::size_t>(seconds * f.fps);
  for (std::size_t k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / f.fps, period = note_s + 0.1;
    const auto n = static_cast<int>(t / period);
    const bool rest = t - n * period >= note_s;
    const double st = vibrato_st * std::sin(2.0 * M_PI * 5.5 * t);
    f.f0_hz.push_back(rest ? 0.0f : static_cast<float>(pitches[n % 3] * std::pow(2.0, st / 12.0)));
    f.voicing.push_back(rest ? 0.0f : 0.9f);
    f.loudness_dbfs.push_back(rest ? -120.0f : -20.0f);
    f.onset_strength.push_back(0.0f);
    f.log_mel.push_back(0.0f);
  }
  return f;
}

TEST(LiveVoice, AVibratoIsLiveALevelVoiceIsNotAndTooFewNotesGiveNoEvidence) {
  const double live = pitch_liveliness(notes(6.0, 0.5, 0.3));
  // a sine of amplitude 0.3 has sd 0.3 / sqrt 2 = 0.21; the least-squares line takes a little of it
  EXPECT_GT(live, 0.15);
  EXPECT_LT(live, 0.25);
  EXPECT_EQ(live_weight(live), 1.0);
  const double level = pitch_liveliness(notes(6.0, 0.5, 0.0));
  EXPECT_LT(level, 1e-6);
  EXPECT_EQ(live_weight(level), 0.0);
  // a weak wobble lies between the two thresholds
  const double faint = pitch_liveliness(notes(6.0, 0.5, 0.08));  // sd ~0.055
  EXPECT_GT(live_weight(faint), 0.2);
  EXPECT_LT(live_weight(faint), 0.8);
  // one note only (and notes shorter than note_min_s are not measured)
  EXPECT_EQ(pitch_liveliness(notes(0.6, 0.5, 0.3)), 0.0);
  EXPECT_EQ(pitch_liveliness(notes(6.0, 0.2, 0.3)), 0.0);
  FrameFeatures silent = notes(6.0, 0.5, 0.3);
  for (float& l : silent.loudness_dbfs) l = -120.0f;
  EXPECT_EQ(pitch_liveliness(silent), 0.0);
}

TEST(LiveVoice, ThePitchMovingShareIsHighOnAVibratoAndZeroOnLevelNotes) {
  const FrameFeatures vibrato = notes(6.0, 1.0, 0.3), level = notes(6.0, 1.0, 0.0);
  const std::vector<float> moving = pitch_moving_share(vibrato), still = pitch_moving_share(level);
  ASSERT_EQ(moving.size(), vibrato.frames());
  // inside the first note (0.25-0.75 s: the window lies inside it)
  for (std::size_t k = 8; k < 22; ++k) {
    EXPECT_GT(moving[k], 0.8f) << k;
    EXPECT_EQ(still[k], 0.0f) << k;
  }
  for (float s : moving) {
    EXPECT_GE(s, 0.0f);
    EXPECT_LE(s, 1.0f);
  }
  // the jump between two notes (4+ semitones) is not a movement
  FrameFeatures jumps = level;
  for (std::size_t k = 0; k < jumps.frames(); ++k) jumps.f0_hz[k] = k % 2 ? 220.0f : 330.0f;
  for (float s : pitch_moving_share(jumps)) EXPECT_EQ(s, 0.0f);
}

}  // namespace
}  // namespace t2s
