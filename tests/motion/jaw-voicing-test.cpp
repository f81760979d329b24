#include "think2sing/motion/jaw-voicing.h"

#include <gtest/gtest.h>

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
  ASSERT_EQ(v.sung.size(), kFrames);
  for (std::size_t k = 0; k < 10; ++k) EXPECT_LT(v.loud[k] + v.sung[k], 0.01f) << k;
  for (std::size_t k = 36; k < 84; ++k) EXPECT_GT(std::min(v.loud[k], v.sung[k]), 0.99f) << k;
  for (std::size_t k = 110; k < 129; ++k) EXPECT_LT(v.loud[k] + v.sung[k], 0.01f) << k;
  for (std::size_t k = 156; k < kFrames; ++k) {
    EXPECT_GT(v.loud[k], 0.99f) << k;
    EXPECT_LT(v.sung[k], 0.01f) << k;
  }
  // opens a little before the note (the backward pass) and closes a little after it
  EXPECT_GT(v.sung[28], 0.05f);
  EXPECT_GT(v.sung[92], 0.05f);
  for (std::size_t k = 0; k < kFrames; ++k) {
    EXPECT_GE(std::min(v.loud[k], v.sung[k]), 0.0f);
    EXPECT_LE(std::max(v.loud[k], v.sung[k]), 1.0f);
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
  for (std::size_t k = 0; k < kFrames; ++k) EXPECT_EQ(v.loud[k] + v.sung[k], 0.0f);
  MotionSequence m = MotionSequence::zeros(kFrames - 1, 0, 30.0f, "t2s-head-v1");
  EXPECT_THROW(apply_jaw_voicing(m, jaw_voicing(song()), 0.08), UserError);
}

}  // namespace
}  // namespace t2s
