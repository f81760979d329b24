// English syllable counts: rules and exceptions on words common in lyrics.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "think2sing/lyrics/syllables.h"

using t2s::count_syllables;
using t2s::count_word_syllables;

TEST(Syllables, CountsCommonLyricWords) {
  const std::vector<std::pair<std::string, int>> words = {
      {"love", 1},     {"star", 1},     {"twinkle", 2},  {"little", 2},   {"wonder", 2},  {"diamond", 2},
      {"river", 2},    {"morning", 2},  {"water", 2},    {"carries", 2},  {"away", 2},    {"again", 2},
      {"along", 2},    {"every", 2},    {"beautiful", 3}, {"fire", 1},    {"smile", 1},   {"made", 1},
      {"table", 2},    {"kisses", 2},   {"wanted", 2},   {"loved", 1},    {"jumped", 1},  {"places", 2},
      {"time", 1},     {"heart's", 1},  {"I'm", 1},      {"don't", 1},    {"yesterday", 3}, {"tomorrow", 3},
      {"remember", 3}, {"forever", 3},  {"the", 1},      {"a", 1},        {"sky", 1},     {"eyes", 1},
      {"people", 2},   {"lion", 2},     {"radio", 3},    {"nation", 2},   {"special", 2}, {"bicycle", 3},
      {"afford", 2},   {"quiet", 2},    {"hello", 2},    {"yellow", 2},   {"happy", 2},   {"crazy", 2},
  };
  int wrong = 0;
  for (const auto& [word, n] : words) {
    EXPECT_EQ(count_word_syllables(word), n) << word;
    wrong += count_word_syllables(word) != n;
  }
  EXPECT_EQ(wrong, 0);
}

TEST(Syllables, HandlesCaseApostrophesDigitsAndEmptyInput) {
  EXPECT_EQ(count_word_syllables("LOVE"), 1);
  EXPECT_EQ(count_word_syllables("I\xE2\x80\x99m"), 1);  // typographic apostrophe
  EXPECT_EQ(count_word_syllables("'cause"), 1);
  EXPECT_EQ(count_word_syllables("7"), 2);
  EXPECT_EQ(count_word_syllables(""), 0);
  EXPECT_EQ(count_word_syllables("--"), 0);
  EXPECT_EQ(count_word_syllables("hmm"), 1);  // no vowel, still sung
}

TEST(Syllables, CountsLinesAndSkipsBracketedAnnotations) {
  EXPECT_EQ(count_syllables("Twinkle, twinkle, little star"), 7);
  EXPECT_EQ(count_syllables("How I wonder what you are!"), 7);
  EXPECT_EQ(count_syllables("[Chorus] Up above the world so high (x2)"), 7);
  EXPECT_EQ(count_syllables("ever-lasting"), 4);
  EXPECT_EQ(count_syllables("   "), 0);
  EXPECT_EQ(count_syllables("Daisy, Daisy, give me your answer, do"), 10);
}
