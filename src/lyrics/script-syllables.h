#pragma once
// Sung units of words outside the Latin alphabet, for syllable counting (internal to
// src/lyrics): a mora per Japanese kana (small kana, the long-vowel mark and voicing marks
// join the kana before them), a syllable per Han character (two morae in a Japanese line,
// which has kana), per Hangul block, per Indic akshara (a consonant or vowel letter not silenced
// by a virama), per vowel letter in Cyrillic, per vowel group in Greek, and one per two letters
// of the other scripts (abjads, Thai, ...). Thread-safe (pure functions).
#include <string>
#include <string_view>

namespace t2s::detail {

enum class Script {
  kSeparator,   // spaces, punctuation, symbols, emoji: between words
  kApostrophe,  // ' and U+2019
  kLatin,       // ASCII and accented Latin letters
  kDigit,
  kKana,
  kHan,
  kHangul,
  kCyrillic,
  kGreek,
  kIndic,
  kMark,   // combining marks: part of the letter before them
  kOther,  // letters of any other script
};

Script script_of(char32_t c);

// Units of a run of one non-Latin script (kKana, kHan, kHangul, kCyrillic, kGreek, kIndic,
// kOther; marks may be mixed in). `japanese`: the line has kana (Han characters count 2).
int count_script_units(std::u32string_view run, Script script, bool japanese);

// True for accented Latin vowels (é, ü, å, ø, ...), which the English rules count as vowels.
bool is_latin_vowel(char32_t c);

}  // namespace t2s::detail
