#include "think2sing/lyrics/phonemes.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "think2sing/lyrics/phoneme-timing.h"

namespace t2s {
namespace {

std::vector<Viseme> visemes(const WordPhones& w) {
  std::vector<Viseme> v;
  for (const auto& p : w.phones) v.push_back(p.viseme);
  return v;
}

TEST(Phonemes, EnglishWordsGetTheirLipsAndVowels) {
  const auto words = phonemize_line("Mama, bubble!", "en");
  ASSERT_EQ(words.size(), 2u);
  EXPECT_EQ(words[0].word, "Mama");
  ASSERT_TRUE(words[0].known);
  const auto v = visemes(words[0]);
  ASSERT_GE(v.size(), 4u);
  EXPECT_EQ(v[0], Viseme::kPP);
  EXPECT_EQ(v[1], Viseme::kAA);
  EXPECT_TRUE(words[0].phones[1].vowel);
  EXPECT_FALSE(words[0].phones[0].vowel);
  EXPECT_EQ(visemes(words[1]).front(), Viseme::kPP);
}

TEST(Phonemes, JapaneseKanaAreReadAndKanjiAreNot) {
  const auto words = phonemize_line("はるがきた 春", "ja");
  ASSERT_EQ(words.size(), 2u);
  ASSERT_TRUE(words[0].known);
  int vowels = 0;
  for (const auto& p : words[0].phones) vowels += p.vowel;
  EXPECT_EQ(vowels, 5);  // ha ru ga ki ta
  EXPECT_EQ(words[0].phones[1].viseme, Viseme::kAA);
  EXPECT_EQ(words[0].phones[3].viseme, Viseme::kOU);  // the u of "ru"
  EXPECT_FALSE(words[1].known);  // espeak-ng switches language for a kanji: no phonemes here
  EXPECT_TRUE(words[1].phones.empty());
  // Tifinagh under English: spelled out as "letter 2d30 ...", not read
  const auto spelled = phonemize_line("\xE2\xB4\xB0\xE2\xB5\xA3\xE2\xB5\x93\xE2\xB5\x8D hello", "en");
  ASSERT_EQ(spelled.size(), 2u);
  EXPECT_FALSE(spelled[0].known);
  EXPECT_TRUE(spelled[1].known);
}

TEST(Phonemes, OtherLanguagesAndFallbacks) {
  // Spanish: the w of "cuerpo" rounds the lips but is not a vowel
  const auto es = phonemize_line("cuerpo", "es");
  ASSERT_EQ(es.size(), 1u);
  bool glide = false;
  for (const auto& p : es[0].phones) glide |= p.viseme == Viseme::kOU && !p.vowel;
  EXPECT_TRUE(glide);
  EXPECT_EQ(espeak_voice_for("tl"), "id");  // no Tagalog voice: Indonesian reads its spelling alike
  EXPECT_EQ(espeak_voice_for("xx"), "en-us");
  EXPECT_EQ(espeak_voice_for("de"), "de");
  EXPECT_EQ(viseme_of_ipa("t\xCA\x83"), Viseme::kCH);  // tʃ
  EXPECT_EQ(viseme_of_ipa("ts"), Viseme::kSS);
  EXPECT_EQ(viseme_of_ipa("\xCB\x88u\xCB\x90"), Viseme::kOU);  // ˈuː
  EXPECT_EQ(viseme_name(Viseme::kKK), "kk");
  // brackets and punctuation are not words
  EXPECT_EQ(phonemize_line("[chorus] (x2) la, la!", "es").size(), 2u);
}

// 10 ms hops of a voice singing 3 notes over 0-3 s: loud and pitched, a 60 ms consonant dip at
// 1.0 s and 2.0 s, each note a different pitch.
std::vector<HopFeature> three_notes() {
  std::vector<HopFeature> hops(400);
  for (std::size_t i = 0; i < hops.size(); ++i) {
    const double t = double(i) * kHopSeconds;
    HopFeature& h = hops[i];
    const bool sung = t >= 0.0 && t < 3.0;
    const bool dip = std::abs(t - 1.0) < 0.03 || std::abs(t - 2.0) < 0.03;
    h.f0_hz = sung && !dip ? (t < 1.0 ? 220.0f : t < 2.0 ? 262.0f : 196.0f) : 0.0f;
    h.voicing = h.f0_hz > 0 ? 0.95f : 0.0f;
    h.loudness_dbfs = sung ? (dip ? -45.0f : -20.0f) : -90.0f;
    h.onset_strength = 0.0f;
  }
  return hops;
}

TEST(Phonemes, FestivalsArpabetPhonesMeetTheSameVisemes) {
  EXPECT_EQ(phone_of_arpabet("m").viseme, Viseme::kPP);
  EXPECT_EQ(phone_of_arpabet("b").viseme, Viseme::kPP);
  EXPECT_EQ(phone_of_arpabet("v").viseme, Viseme::kFF);
  EXPECT_EQ(phone_of_arpabet("ch").viseme, Viseme::kCH);
  const Phone ay = phone_of_arpabet("AY1");  // case and stress digits ignored
  EXPECT_EQ(ay.ipa, "aɪ");
  EXPECT_EQ(ay.viseme, Viseme::kAA);
  EXPECT_TRUE(ay.vowel);
  EXPECT_EQ(phone_of_arpabet("uw").viseme, Viseme::kOU);
  EXPECT_EQ(phone_of_arpabet("iy").viseme, Viseme::kIH);
  EXPECT_FALSE(phone_of_arpabet("y").vowel);  // a glide
  // the same viseme as espeak-ng's reading of the same word
  const auto moon = phonemize_line("moon", "en");
  ASSERT_EQ(moon.size(), 1u);
  ASSERT_EQ(moon[0].phones.size(), 3u);
  EXPECT_EQ(phone_of_arpabet("m").viseme, moon[0].phones[0].viseme);
  EXPECT_EQ(phone_of_arpabet("uw").viseme, moon[0].phones[1].viseme);
  EXPECT_EQ(phone_of_arpabet("n").viseme, moon[0].phones[2].viseme);
  EXPECT_TRUE(phone_of_arpabet("pau").ipa.empty());
  EXPECT_EQ(phone_of_arpabet("pau").viseme, Viseme::kSil);
}

TEST(PhonemeTiming, KnownNotesHoldTheirVowelsWithConsonantsAtTheEdges) {
  // "my" on [1, 2], "moon" right after on [2, 3.5]: legato, so moon's m starts before 2
  std::vector<SungNote> notes = {{1.0, 2.0, {phone_of_arpabet("m"), phone_of_arpabet("ay")}, 0, 0},
                                 {2.0, 3.5, {phone_of_arpabet("m"), phone_of_arpabet("uw"), phone_of_arpabet("n")}, 0, 1},
                                 {4.0, 4.0, {phone_of_arpabet("ah")}, 0, 2}};  // empty note: nothing
  const std::vector<TimedPhone> p = time_sung_notes(notes);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0].viseme, Viseme::kPP);
  EXPECT_NEAR(p[0].start, 1.0, 1e-9);
  EXPECT_TRUE(p[1].vowel);
  EXPECT_NEAR(p[1].start, 1.07, 1e-9);
  EXPECT_EQ(p[2].viseme, Viseme::kPP);
  EXPECT_NEAR(p[2].start, 2.0 - 0.035, 1e-9);  // half its block before the note, taken from "ay"
  EXPECT_NEAR(p[1].end, p[2].start, 1e-9);
  EXPECT_TRUE(p[3].vowel);
  EXPECT_EQ(p[3].viseme, Viseme::kOU);
  EXPECT_NEAR(p[4].end, 3.5, 1e-9);  // the coda n closes the note
  EXPECT_NEAR(p[4].start, 3.43, 1e-9);
  EXPECT_EQ(p[4].word, 1);
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_LE(p[i - 1].end, p[i].start + 1e-9);
}

TEST(PhonemeTiming, SyllablesFollowTheNotesAndVowelsHoldThem) {
  LyricLine line;
  line.start = 0.0;
  line.end = 3.0;
  line.text = "la la la";
  const PhonemeTrack track = time_phonemes({line}, "es", three_notes());
  std::vector<double> vowel_starts;
  for (const auto& p : track.phones)
    if (p.vowel) vowel_starts.push_back(p.start);
  ASSERT_EQ(vowel_starts.size(), 3u);
  EXPECT_NEAR(vowel_starts[1], 1.0, 0.08);
  EXPECT_NEAR(vowel_starts[2], 2.0, 0.08);
  for (std::size_t i = 1; i < track.phones.size(); ++i) EXPECT_LE(track.phones[i - 1].end, track.phones[i].start + 1e-9);
  // consonants are short, vowels long
  for (const auto& p : track.phones) {
    if (!p.vowel) EXPECT_LE(p.end - p.start, 0.0701);
    else EXPECT_GE(p.end - p.start, 0.5);
  }
  EXPECT_EQ(track.phones.back().word, 2);
}

TEST(PhonemeTiming, WordTimesAreExactAndUnknownWordsKeepTheirPlace) {
  LyricLine line;
  line.start = 0.0;
  line.end = 3.0;
  line.text = "ら 春 ら";
  line.words = {{0.0, 1.0, "ら"}, {1.0, 2.0, "春"}, {2.0, 3.0, "ら"}};
  const PhonemeTrack track = time_phonemes({line}, "ja", three_notes());
  ASSERT_EQ(track.unknown_words, std::vector<std::string>{"春"});
  for (const auto& p : track.phones) EXPECT_TRUE(p.start < 1.0 || p.start >= 2.0 - 0.04) << p.phone << " at " << p.start;
  ASSERT_FALSE(track.phones.empty());
  EXPECT_NEAR(track.phones.front().start, 0.0, 1e-9);
  const auto second = std::find_if(track.phones.begin(), track.phones.end(), [](const TimedPhone& p) { return p.word == 2; });
  ASSERT_NE(second, track.phones.end());
  EXPECT_NEAR(second->start, 2.0, 0.04);  // its onset consonant is centred on the word's time
}

}  // namespace
}  // namespace t2s
