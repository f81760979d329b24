#include <gtest/gtest.h>

#include <set>

#include "think2sing/synth/festival.h"
#include "think2sing/synth/lyric-bank.h"
#include "think2sing/synth/score.h"

namespace t2s {
namespace {

// A stand-in lexicon: one syllable per vowel group (the real one comes from Festival).
std::map<std::string, Pronunciation> toy_lexicon(const std::vector<std::pair<std::string, Emotion>>& lines) {
  std::map<std::string, Pronunciation> lex;
  for (const auto& l : lines) {
    for (const auto& w : lyric_words(l.first)) {
      Pronunciation p;
      bool in_vowel = false;
      for (char c : w) {
        bool v = std::string("aeiouy").find(c) != std::string::npos;
        if (v && !in_vowel) p.syllables.push_back({{"b", "aa"}, p.syllables.empty()});
        in_vowel = v;
      }
      if (p.syllables.empty()) p.syllables.push_back({{"m"}, true});
      lex[w] = p;
    }
  }
  return lex;
}

TEST(LyricBank, CoversEveryEmotionWithOriginalAndPublicDomainLines) {
  std::map<Emotion, int> per;
  std::set<std::string> sources;
  for (const auto& l : lyric_bank()) {
    ++per[l.emotion];
    sources.insert(l.source);
    EXPECT_FALSE(lyric_words(l.text).empty()) << l.text;
  }
  for (Emotion e : kAllEmotions) EXPECT_GE(per[e], 15) << emotion_name(e);
  EXPECT_TRUE(sources.count("Daisy Bell"));
  EXPECT_TRUE(sources.count("Loch Lomond"));
  EXPECT_GE(sources.size(), 8u);
}

TEST(Score, TimingIsExactAndXmlCompensatesFestival) {
  std::vector<std::pair<std::string, Emotion>> lines = {{"the sun is dancing on the water", Emotion::kJoyful},
                                                        {"the rain keeps falling on my lonely heart", Emotion::kSad}};
  std::mt19937_64 rng(7);
  Score s = compose_score("song-test", lines, toy_lexicon(lines), {}, rng);
  ASSERT_EQ(s.lines.size(), 2u);
  EXPECT_GE(s.bpm, 60.0);
  EXPECT_LE(s.bpm, 160.0);
  auto t = score_timing(s);
  std::size_t syllables = 0;
  for (const auto& l : s.lines)
    for (const auto& w : l.words) syllables += w.syllables.size();
  ASSERT_EQ(t.notes.size(), syllables);
  EXPECT_NEAR(t.notes.front().start, s.lead_in * 60.0 / s.bpm, 1e-9);
  for (std::size_t i = 1; i < t.notes.size(); ++i) EXPECT_GE(t.notes[i].start, t.notes[i - 1].end - 1e-9);
  EXPECT_GT(t.duration, t.notes.back().end);
  EXPECT_NEAR(t.beat_times[1] - t.beat_times[0], 60.0 / s.bpm, 1e-9);
  // The last syllable of a line is held (at least two beats).
  EXPECT_GE(s.lines[0].words.back().syllables.back().beats, 1.5);
  // Festival: BPM scaled by 50/60, notes named an octave up.
  auto xml = festival_score_xml(s);
  char bpm[32];
  std::snprintf(bpm, sizeof bpm, "BPM=\"%.4g\"", s.bpm * 50.0 / 60.0);
  EXPECT_NE(xml.find(bpm), std::string::npos) << xml.substr(0, 300);
  EXPECT_EQ(festival_note_name(48), "C4");
  EXPECT_EQ(festival_note_name(57), "A4");
  // Lyrics carry exact line and word times.
  auto lyr = score_lyrics(s);
  ASSERT_EQ(lyr.lines.size(), 2u);
  for (const auto& n : t.notes) {
    if (n.line == 1) {
      EXPECT_DOUBLE_EQ(lyr.lines[1].start, n.start);
      break;
    }
  }
  EXPECT_DOUBLE_EQ(lyr.lines[1].end, t.notes.back().end);
  EXPECT_EQ(lyr.lines[0].words.size(), 7u);
  // Same rng seed, same score.
  std::mt19937_64 rng2(7);
  Score again = compose_score("song-test", lines, toy_lexicon(lines), {}, rng2);
  EXPECT_EQ(festival_score_xml(again), xml);
}

TEST(FestivalIntegration, LexiconGivesSyllablesAndPhones) {
  auto lex = festival_pronunciations({"bicycle", "daisy", "won't"});
  ASSERT_EQ(lex["bicycle"].syllables.size(), 3u);
  EXPECT_EQ(lex["bicycle"].syllables[0].phones, (std::vector<std::string>{"b", "ay"}));
  EXPECT_TRUE(lex["bicycle"].syllables[0].stressed);
  EXPECT_EQ(lex["won't"].syllables.size(), 1u);
}

}  // namespace
}  // namespace t2s
