#include "think2sing/motion/jaw-voicing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

constexpr std::size_t kFrames = 210;

// 7 s at 30 fps: silence, a sung note (1-3 s), a quiet pitched hum 50 dB below the note (bleed, a
// breath through the nose, 3-5 s), then a loud stretch without pitch (a band, a consonant, 5-7 s).
// The envelopes' tails fall below 0.01 some 18 frames (0.6 s) from a change.
FrameFeatures song() {
  FrameFeatures f;
  f.fps = 30.0;
  f.mel_bands = 1;
  f.log_mel.assign(kFrames, 0.0f);
  for (std::size_t k = 0; k < kFrames; ++k) {
    const bool sung = k >= 30 && k < 90, hum = k >= 90 && k < 150, band = k >= 150;
    f.f0_hz.push_back(sung ? 220.0f : hum ? 110.0f : 0.0f);
    f.voicing.push_back(sung ? 0.95f : hum ? 0.9f : 0.0f);
    f.loudness_dbfs.push_back(sung ? -20.0f : hum ? -70.0f : band ? -22.0f : -120.0f);
    f.onset_strength.push_back(0.0f);
  }
  return f;
}

TEST(JawVoicing, EnvelopesRiseWithTheSungNoteAndIgnoreSilenceAndQuietPitch) {
  const JawVoicing v = jaw_voicing(song());
  ASSERT_EQ(v.loud.size(), kFrames);
  ASSERT_EQ(v.floor.size(), kFrames);
  EXPECT_EQ(v.live, 0.0);  // no voice features
  const auto sung = [&](std::size_t k) { return v.floor[k] / static_cast<float>(JawVoicingConfig{}.open_fraction); };
  for (std::size_t k = 0; k < 10; ++k) EXPECT_LT(v.loud[k] + sung(k), 0.01f) << k;
  for (std::size_t k = 36; k < 84; ++k) EXPECT_GT(std::min(v.loud[k], sung(k)), 0.99f) << k;
  for (std::size_t k = 110; k < 129; ++k) EXPECT_LT(v.loud[k] + sung(k), 0.01f) << k;
  for (std::size_t k = 156; k < kFrames; ++k) {
    EXPECT_GT(v.loud[k], 0.99f) << k;
    EXPECT_LT(sung(k), 0.01f) << k;
  }
  // opens a little before the note (the backward pass) and closes a little after it
  EXPECT_GT(sung(28), 0.05f);
  EXPECT_GT(sung(92), 0.05f);
  for (std::size_t k = 0; k < kFrames; ++k) {
    EXPECT_GE(std::min(v.loud[k], sung(k)), 0.0f);
    EXPECT_LE(std::max(v.loud[k], sung(k)), 1.0f + 1e-6f);
  }
}

TEST(JawVoicing, TheJawClosesInQuietFramesStaysOpenThroughANoteAndIsLeftAloneElsewhere) {
  MotionSequence m = MotionSequence::zeros(kFrames, 0, 30.0f, "t2s-head-v1");
  auto generated = [](std::size_t k) { return k % 2 ? 0.2f : 0.0f; };  // open and shut, voice or not
  for (std::size_t k = 0; k < kFrames; ++k) {
    m.jaw_pose[k * 3] = generated(k);
    m.jaw_pose[k * 3 + 1] = 0.05f;
  }
  apply_jaw_voicing(m, jaw_voicing(song()), /*mean_opening=*/0.08);
  for (std::size_t k = 0; k < 10; ++k) EXPECT_NEAR(m.jaw_pose[k * 3], 0.0f, 2e-3) << k;
  for (std::size_t k = 110; k < 129; ++k) {
    EXPECT_NEAR(m.jaw_pose[k * 3], 0.0f, 2e-3) << k;
    EXPECT_NEAR(m.jaw_pose[k * 3 + 1], 0.0f, 1e-3) << k;
  }
  for (std::size_t k = 36; k < 84; ++k) {
    const float floor = static_cast<float>(JawVoicingConfig{}.open_fraction * 0.08);
    EXPECT_NEAR(m.jaw_pose[k * 3], k % 2 ? 0.2f : floor, 1e-3) << k;  // shut frames held at the floor
    EXPECT_NEAR(m.jaw_pose[k * 3 + 1], 0.05f, 1e-3) << k;
  }
  for (std::size_t k = 156; k < kFrames; ++k) EXPECT_NEAR(m.jaw_pose[k * 3], generated(k), 1e-3) << k;
}

TEST(JawVoicing, AllSilenceGivesNoEnvelopeAndAWrongLengthIsAnError) {
  FrameFeatures f = song();
  for (auto& l : f.loudness_dbfs) l = -120.0f;
  const JawVoicing v = jaw_voicing(f);
  for (std::size_t k = 0; k < kFrames; ++k) EXPECT_EQ(v.loud[k] + v.floor[k], 0.0f);
  MotionSequence m = MotionSequence::zeros(kFrames - 1, 0, 30.0f, "t2s-head-v1");
  EXPECT_THROW(apply_jaw_voicing(m, jaw_voicing(song()), 0.08), UserError);
}

// 10 s at 30 fps under a band: the band alone plays level notes (330 Hz, -20 dB) for 0-3 s and
// 7-10 s; 3-7 s a live voice sings over it, a syllable every 0.5 s on the notes 220, 247, 262, 247
// Hz with a 5.5 Hz, +-0.4 semitone vibrato, the syllable's last 0.1 s 8 dB down. `level` keeps
// each note flat instead, as Festival sings. The voice's estimate keeps the band 20 dB down
// (`band_db` -40 for it, -20 for the mix).
FrameFeatures under_a_band(bool level, float band_db) {
  FrameFeatures f;
  f.fps = 30.0;
  f.mel_bands = 1;
  const double notes[4] = {220.0, 247.0, 262.0, 247.0};
  for (std::size_t k = 0; k < 300; ++k) {
    const double t = static_cast<double>(k) / 30.0;
    const bool voice = t >= 3.0 && t < 7.0;
    const double vibrato = level ? 0.0 : 0.4 * std::sin(2.0 * M_PI * 5.5 * t);
    const double note = voice ? notes[static_cast<int>((t - 3.0) / 0.5) % 4] : 330.0;
    f.f0_hz.push_back(static_cast<float>(voice ? note * std::pow(2.0, vibrato / 12.0) : note));
    f.voicing.push_back(0.9f);
    f.loudness_dbfs.push_back(!voice ? band_db : std::fmod(t - 3.0, 0.5) >= 0.4 ? -28.0f : -20.0f);
    f.onset_strength.push_back(0.0f);
    f.log_mel.push_back(0.0f);
  }
  return f;
}

TEST(JawVoicing, ALiveVoiceShutsTheJawOnTheBandsLevelNotesAndArticulatesItsSyllables) {
  const FrameFeatures song = under_a_band(false, -20.0f), voice = under_a_band(false, -40.0f);
  const JawVoicing v = jaw_voicing(song, &voice);
  EXPECT_GT(v.liveliness, JawVoicingConfig{}.live.live_st);
  EXPECT_EQ(v.live, 1.0);
  // Without the voice's features the band and the voice look alike: the jaw may open throughout.
  const JawVoicing blind = jaw_voicing(song);
  for (std::size_t k : {30, 60, 250}) EXPECT_GT(blind.floor[k], 0.7f) << k;
  // With them, the band's stretches shut (but for the half second around the voice) ...
  for (std::size_t k = 0; k < 75; ++k) EXPECT_LT(v.loud[k] + v.floor[k], 0.02f) << k;
  for (std::size_t k = 230; k < 300; ++k) EXPECT_LT(v.loud[k] + v.floor[k], 0.02f) << k;
  // ... and inside the sung stretch the floor rises with each syllable and falls between them.
  float top = 0.0f, low = 1.0f;
  for (std::size_t k = 100; k < 200; ++k) top = std::max(top, v.floor[k]), low = std::min(low, v.floor[k]);
  EXPECT_GT(top, 0.95f);
  EXPECT_LT(low, 0.8f);
  EXPECT_GT(low, 0.3f);
  MotionSequence m = MotionSequence::zeros(300, 0, 30.0f, "t2s-head-v1");
  apply_jaw_voicing(m, v, /*mean_opening=*/0.08);
  for (std::size_t k = 100; k < 200; ++k) EXPECT_GT(m.jaw_pose[k * 3], 0.3f * 0.08f) << k;
  for (std::size_t k = 0; k < 75; ++k) EXPECT_LT(m.jaw_pose[k * 3], 1e-3f) << k;
}

TEST(JawVoicing, ALevelVoiceGetsTheStageAsWithoutItsFeatures) {
  const FrameFeatures song = under_a_band(true, -20.0f), voice = under_a_band(true, -40.0f);
  const JawVoicing v = jaw_voicing(song, &voice), blind = jaw_voicing(song);
  EXPECT_LT(v.liveliness, JawVoicingConfig{}.live.level_st);
  EXPECT_EQ(v.live, 0.0);
  EXPECT_EQ(v.loud, blind.loud);
  EXPECT_EQ(v.floor, blind.floor);
  FrameFeatures shorter = voice;
  shorter.f0_hz.pop_back();
  EXPECT_THROW(jaw_voicing(song, &shorter), UserError);
}

TEST(JawVoicing, TheDetectorsSpansShutTheJawBeforeTheFirstAndAfterTheLast) {
  // a band plays level notes throughout and is as loud as the voice: only the detector tells them apart
  const FrameFeatures song = under_a_band(true, -20.0f), voice = under_a_band(false, -40.0f);
  const std::vector<Phrase> spans = {{3.0, 4.0}, {6.0, 7.0}};  // a gap the detector missed: 4-6 s
  JawVoicingConfig inside_only;
  inside_only.voice_spans_edges_only = false;
  for (const FrameFeatures* v : {static_cast<const FrameFeatures*>(nullptr), &voice}) {
    const JawVoicing free = jaw_voicing(song, v), edges = jaw_voicing(song, v, &spans),
                     inside = jaw_voicing(song, v, &spans, inside_only);
    for (std::size_t k = 0; k < 300; ++k) {
      EXPECT_LE(edges.loud[k], free.loud[k] + 1e-6f) << k;
      EXPECT_LE(edges.floor[k], free.floor[k] + 1e-6f) << k;
      EXPECT_LE(inside.loud[k], edges.loud[k] + 1e-6f) << k;
    }
    // shut well before the first span and after the last (the release's tail is under 1 % after 0.6 s) ...
    for (std::size_t k : {0, 30, 60, 230, 260, 299}) {
      EXPECT_LT(edges.loud[k] + edges.floor[k], 0.01f) << k;
      EXPECT_LT(inside.loud[k] + inside.floor[k], 0.01f) << k;
    }
    // ... as without the spans between them, the missed gap included; inside_only shuts the gap too
    for (std::size_t k = 110; k < 190; ++k) {
      EXPECT_NEAR(edges.loud[k], free.loud[k], 1e-3f) << k;
      EXPECT_NEAR(edges.floor[k], free.floor[k], 1e-3f) << k;
    }
    EXPECT_LT(inside.loud[150], 0.01f);
    EXPECT_GT(free.loud[150], 0.5f);
  }
  // no spans at all (the detector heard no voice): the jaw never opens
  const std::vector<Phrase> none;
  const JawVoicing shut = jaw_voicing(song, &voice, &none);
  for (std::size_t k = 0; k < 300; ++k) EXPECT_EQ(shut.loud[k] + shut.floor[k], 0.0f) << k;
}

}  // namespace
}  // namespace t2s
