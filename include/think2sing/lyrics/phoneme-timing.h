#pragma once
// When each phoneme of the lyrics is sung.
//
// Exact from word times (enhanced LRC, word-level SRT): each word's syllables share the word's
// sung stretch (trimmed to its voiced part); a word of several syllables splits at its notes. From
// line times only, the line's syllables are placed on the voice's notes inside it: note boundaries
// are where the loudness dips, the pitch steps, the voicing stops or an onset strikes, and a dynamic
// programme picks as many boundaries as the line has syllables less one, against a duration prior
// (a syllable's share of the line grows with its phones). Inside a syllable the vowel holds the
// note, the consonants are short at its edges as singers sing them: onset consonants around the
// syllable's start, coda consonants before its end.
//
// A word the G2P cannot read (lyrics/phonemes.h) keeps its syllables' place in the line (so the
// words around it stay where they are) but gets no phonemes; it is listed in `unknown_words`.
// Thread-safe (pure functions but for the G2P's lock).
#include <string>
#include <string_view>
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/lyrics/phonemes.h"
#include "think2sing/lyrics/timed-lyrics.h"

namespace t2s {

struct TimedPhone {
  double start = 0.0, end = 0.0;  // seconds
  std::string phone;              // IPA
  Viseme viseme = Viseme::kSil;
  bool vowel = false;
  int line = 0;  // index into the lines given
  int word = 0;  // index of the word within its line
};

struct PhonemeTrack {
  std::vector<TimedPhone> phones;          // sorted by start, non-overlapping
  std::vector<std::string> unknown_words;  // words without phonemes, in order (each once)
};

struct PhonemeTimingConfig {
  double consonant_s = 0.07;       // an onset or coda consonant's length ...
  double consonant_share = 0.35;   // ... at most this share of its syllable for all its consonants together
  double min_syllable_s = 0.1;     // no syllable shorter (8 syllables a second is fast singing)
  double prior_weight = 0.1;       // weight of the duration prior against boundary evidence (chosen on the two
                                   // phone-labelled nitech recordings, plain lyrics: 0.1 / 0.3 / 0.6 / 1.0 put
                                   // 77 / 69 / 68 / 60 of their 107 vowels' centres on the right viseme)
  double consonant_weight = 0.15;  // a consonant lengthens its syllable's expected share by this (a vowel: 1)
};

// `lines`: timed lyric lines (start/end in seconds; `words` with times when known); `hops`: the
// voice's 10 ms analysis hops (Analysis::hops). Lines with start < 0 or end <= start are skipped.
PhonemeTrack time_phonemes(const std::vector<LyricLine>& lines, std::string_view language,
                           const std::vector<HopFeature>& hops, const PhonemeTimingConfig& config = {});

// One sung note with its syllable's phones (the synthetic corpus: Festival's phones on the score's
// exact notes).
struct SungNote {
  double start = 0.0, end = 0.0;  // seconds
  std::vector<Phone> phones;      // the syllable's, in order (the first vowel is its nucleus)
  int line = 0, word = 0;
};

// The phones of notes whose times are known, laid out as time_phonemes lays out each syllable once
// placed: onset consonants at the note's start (around it when the note follows another without a
// gap), the vowel holding the note, coda consonants before its end.
std::vector<TimedPhone> time_sung_notes(const std::vector<SungNote>& notes, const PhonemeTimingConfig& config = {});

}  // namespace t2s
