#include "think2sing/motion/articulation.h"

#include <gtest/gtest.h>

#include "think2sing/core/error.h"
#include "think2sing/export/livelink-csv.h"
#include "think2sing/head/head-model.h"

namespace t2s {
namespace {

// 3 s of the built-in head's motion, the generator's jaw at a constant 0.05 rad and a smile.
MotionSequence motion() {
  auto head = load_head_model("t2s-head-v1");
  MotionSequence m = MotionSequence::zeros(90, head->num_expressions(), 30.0f, head->id());
  m.expression_names = head->expression_names();
  const int smile = m.expression_index("mouthSmileLeft");
  for (std::size_t k = 0; k < m.frames(); ++k) {
    m.jaw_pose[3 * k] = 0.05f;
    m.expression[k * m.num_expressions + static_cast<std::size_t>(smile)] = 0.4f;
  }
  return m;
}

FrameFeatures level_voice(std::size_t frames) {
  FrameFeatures f;
  f.mel_bands = 1;
  f.log_mel.assign(frames, 0.0f);
  f.f0_hz.assign(frames, 220.0f);
  f.voicing.assign(frames, 0.9f);
  f.loudness_dbfs.assign(frames, -20.0f);
  f.onset_strength.assign(frames, 0.0f);
  return f;
}

TEST(Articulation, BilabialsSealVowelsOpenRoundedVowelsPuckerAndTheMouthRestsOutsideLines) {
  ArticulationInput in;
  // "ma" then "u" in a line 0.5-2.0 s
  in.phones = {{0.50, 0.57, "m", Viseme::kPP, false, 0, 0},
               {0.57, 1.20, "a", Viseme::kAA, true, 0, 0},
               {1.20, 1.27, "m", Viseme::kPP, false, 0, 1},
               {1.27, 2.00, "u", Viseme::kOU, true, 0, 1}};
  in.lines = {{0.5, 2.0}};
  MotionSequence m = motion();
  const ArticulationTrack tr = articulation_track(in, level_voice(m.frames()), m.frames(), m.fps);
  apply_articulation(m, tr);
  const std::size_t E = m.num_expressions;
  auto open = [&](std::size_t k) { return m.jaw_pose[3 * k] / kLiveLinkJawOpenRadians; };
  auto w = [&](std::size_t k, const char* name) { return m.expression[k * E + static_cast<std::size_t>(m.expression_index(name))]; };
  // the /m/ at 1.2-1.27 s: frame 37 (1.233 s) sealed: mouthClose equals the opening
  EXPECT_NEAR(open(37) - w(37, "mouthClose"), 0.0, 1e-5);
  EXPECT_GT(open(37), 0.0f);
  // /a/ at 0.9 s: open wide, lips apart
  EXPECT_GT(open(27), 0.5f);
  EXPECT_LT(w(27, "mouthClose"), 0.05f * open(27));
  // /u/ at 1.7 s: puckered, less open than /a/
  EXPECT_GT(w(51, "mouthPucker"), 0.5f);
  EXPECT_LT(w(27, "mouthPucker"), 0.05f);
  EXPECT_LT(open(51), open(27));
  // outside the line: closed (the generator's 0.05 rad is gone), 0.3 s and 2.5 s
  EXPECT_NEAR(open(9), 0.0f, 1e-6);
  EXPECT_NEAR(open(75), 0.0f, 1e-6);
  // the subtitles' smile is untouched everywhere
  for (std::size_t k = 0; k < m.frames(); ++k) EXPECT_FLOAT_EQ(w(k, "mouthSmileLeft"), 0.4f);
  // a loud vowel opens wider than a quiet one
  FrameFeatures voice = level_voice(m.frames());
  for (std::size_t k = 0; k < 38; ++k) voice.loudness_dbfs[k] = -40.0f;  // /a/ quiet, /u/ loud
  voice.loudness_dbfs[0] = -20.0f;
  const ArticulationTrack quiet = articulation_track(in, voice, m.frames(), m.fps);
  EXPECT_LT(quiet.jaw_open[27], tr.jaw_open[27] - 0.1f);
}

TEST(Articulation, WithoutPhonesTheAudioJawStaysInsideLines) {
  ArticulationInput in;
  in.lines = {{0.5, 2.0}};
  MotionSequence m = motion();
  apply_articulation(m, articulation_track(in, level_voice(m.frames()), m.frames(), m.fps));
  EXPECT_NEAR(m.jaw_pose[3 * 30], 0.05f, 1e-6);  // a word the G2P could not read: the audio's jaw
  EXPECT_NEAR(m.jaw_pose[3 * 80], 0.0f, 1e-6);   // outside the line: at rest
  ArticulationTrack wrong = articulation_track(in, level_voice(10), 10, m.fps);
  EXPECT_THROW(apply_articulation(m, wrong), UserError);
}

}  // namespace
}  // namespace t2s
