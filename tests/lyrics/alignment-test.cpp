// Dynamic-programming alignment of plain-text lines to detected phrases.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "think2sing/lyrics/lyric-alignment.h"

using namespace t2s;

TEST(LyricAlignment, MergesPhrasesIntoLinesAtTheLongPauses) {
  // Three lines of 7, 3 and 7 syllables at ~2 syllables/s, each broken at consonants.
  const std::vector<Phrase> phrases = {{0.5, 1.4}, {1.5, 2.6}, {2.7, 4.0},   // line 1: 3.5 s
                                       {4.8, 6.3},                           // line 2: 1.5 s
                                       {7.2, 8.0}, {8.1, 9.9}, {10.0, 10.7}};  // line 3
  const auto lines = align_lyrics({"twinkle twinkle little star", "up above", "how I wonder what you are"}, phrases);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_DOUBLE_EQ(lines[0].start, 0.5);
  EXPECT_DOUBLE_EQ(lines[0].end, 4.0);
  EXPECT_DOUBLE_EQ(lines[1].start, 4.8);
  EXPECT_DOUBLE_EQ(lines[1].end, 6.3);
  EXPECT_DOUBLE_EQ(lines[2].start, 7.2);
  EXPECT_DOUBLE_EQ(lines[2].end, 10.7);
  EXPECT_EQ(lines[2].syllables, 7);
  EXPECT_EQ(lines[2].first_phrase, 4);
  EXPECT_EQ(lines[2].last_phrase, 6);
}

TEST(LyricAlignment, DurationDecidesWhenPausesAreEqual) {
  // Equal pauses everywhere: a 2-syllable line then a 6-syllable line must split 1 | 3 phrases.
  const std::vector<Phrase> phrases = {{0.0, 1.0}, {1.3, 2.3}, {2.6, 3.6}, {3.9, 4.9}};
  const auto lines = align_lyrics({"hello", "how are you doing today"}, phrases);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].last_phrase, 0);
  EXPECT_DOUBLE_EQ(lines[1].start, 1.3);
}

TEST(LyricAlignment, SplitsPhrasesWhenThereAreFewerThanLines) {
  const std::vector<Phrase> phrases = {{1.0, 5.0}};
  const auto lines = align_lyrics({"one two three four", "five six seven eight"}, phrases);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_DOUBLE_EQ(lines[0].start, 1.0);
  EXPECT_DOUBLE_EQ(lines[0].end, 3.0);
  EXPECT_DOUBLE_EQ(lines[1].start, 3.0);
  EXPECT_DOUBLE_EQ(lines[1].end, 5.0);
}

TEST(LyricAlignment, SkipsAStrayPhraseAndDropsEmptyLines) {
  // A short noise burst at 0.2 s before the singing, and a line without syllables.
  const std::vector<Phrase> phrases = {{0.2, 0.35}, {2.0, 5.0}, {6.0, 9.0}};
  const auto lines = align_lyrics({"[intro]", "one two three four five six", "six five four three two one"}, phrases);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].text, "one two three four five six");
  EXPECT_DOUBLE_EQ(lines[0].start, 2.0);
  EXPECT_DOUBLE_EQ(lines[1].start, 6.0);
  EXPECT_TRUE(align_lyrics({"a line"}, {}).empty());
  EXPECT_TRUE(align_lyrics({}, phrases).empty());
}
