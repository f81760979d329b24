#pragma once
// English syllable counting for the singing-rate descriptor: vowel groups, corrected by
// rules for silent and suffix vowels, and a table of exceptions. Thread-safe.
#include <string_view>

namespace t2s {

// Syllables of one word (letters and apostrophes; other characters are ignored).
// Any word with a letter has at least 1; digits count as their English number words.
int count_word_syllables(std::string_view word);

// Sum over the whitespace/punctuation-separated words of a lyric line.
// Bracketed parts such as "[chorus]" or "(x2)" are skipped.
int count_syllables(std::string_view text);

}  // namespace t2s
