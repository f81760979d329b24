// The corpus' performer sings the words: its mouth, scored against the phones Festival sings
// (score_phones) with the lip metrics users get for a real recording.
#include <gtest/gtest.h>

#include <cmath>

#include "think2sing/eval/lip-articulation.h"
#include "think2sing/export/livelink-csv.h"
#include "think2sing/head/head-model.h"
#include "think2sing/synth/festival.h"
#include "think2sing/synth/lyric-bank.h"
#include "think2sing/synth/performer.h"
#include "think2sing/synth/score.h"

namespace t2s {
namespace {

TEST(PerformerIntegration, TheGroundTruthMouthSingsFestivalsPhones) {
  const std::vector<std::pair<std::string, Emotion>> lines = {{"my moon will bloom above the open sea", Emotion::kTender},
                                                              {"we sing a happy song of summer time", Emotion::kJoyful}};
  std::vector<std::string> words;
  for (const auto& l : lines)
    for (const auto& w : lyric_words(l.first)) words.push_back(w);
  std::mt19937_64 rng(11);
  const Score score = compose_score("song-test", lines, festival_pronunciations(words), {}, rng);
  const ScoreTiming timing = score_timing(score);
  // a voice at the notes' pitches, loud on every note and silent between them
  const int sr = 16000;
  std::vector<float> vocal(static_cast<std::size_t>(timing.duration * sr), 0.0f);
  for (const auto& n : timing.notes) {
    const double hz = 440.0 * std::pow(2.0, (n.midi - 69) / 12.0);
    for (auto i = static_cast<std::size_t>(n.start * sr); i < static_cast<std::size_t>(n.end * sr) && i < vocal.size(); ++i)
      vocal[i] = static_cast<float>(0.3 * std::sin(2 * M_PI * hz * double(i) / sr));
  }
  const auto singers = make_singers(1, 3);
  const auto head = load_head_model("t2s-head-v1");
  const MotionSequence m = perform(score, timing, vocal, sr, singers[0], *head, rng);

  const std::vector<TimedPhone> phones = score_phones(score, timing);
  ASSERT_GT(phones.size(), 40u);
  std::vector<LabelledPhone> labels;
  for (const auto& p : phones) labels.push_back({p.start, p.end, p.phone});
  const LipMetrics lips = lip_metrics(m, labels);
  EXPECT_GE(lips.bilabials, 8);
  EXPECT_GE(lips.bilabial_closure, 0.9);
  EXPECT_GE(lips.rounded_spread, 2.0);
  EXPECT_GE(lips.open_close, 1.5);
  EXPECT_GE(lips.jaw_open_peak_median, 0.3);  // a singer's opening, not a speaker's
  // the mouth rests before the first note and after the last
  const auto first = static_cast<std::size_t>(timing.notes.front().start * m.fps) - 10;
  const auto last = static_cast<std::size_t>(timing.notes.back().end * m.fps) + 10;
  for (std::size_t t = 0; t < m.frames(); ++t)
    if (t < first || t > last) EXPECT_LT(m.jaw_pose[3 * t], 0.02f * kLiveLinkJawOpenRadians) << "frame " << t;
}

}  // namespace
}  // namespace t2s
