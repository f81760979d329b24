#pragma once
// The phonemes of the lyrics in any language espeak-ng knows, and the visemes they show.
//
// Grapheme to phoneme: espeak-ng (libespeak-ng, Debian's espeak-ng-data: ~100 languages), word by
// word, in IPA. A language espeak-ng has no voice for falls back to one whose spelling reads alike
// (Tagalog and Malay -> Indonesian); an unknown language to English. A word espeak-ng cannot read
// in the language asked (it switches language for it: kanji under Japanese; it reads nothing of it;
// or it spells it out letter by letter, more than 6 phones a character: a script the voice lacks)
// gets no phonemes and `known = false`; callers warn naming it and leave its articulation
// to the audio.
//
// Visemes: the 15 of the MPEG-4 / Oculus LipSync set (sil, PP, FF, TH, DD, kk, CH, SS, nn, RR, aa,
// E, ih, oh, ou), each IPA phone mapped by its base letter (docs/FORMATS.md has the table).
//
// Thread-safe: espeak-ng keeps global state, so every call takes one process-wide lock.
#include <string>
#include <string_view>
#include <vector>

namespace t2s {

enum class Viseme { kSil, kPP, kFF, kTH, kDD, kKK, kCH, kSS, kNN, kRR, kAA, kE, kIH, kOH, kOU };
inline constexpr int kNumVisemes = 15;

// "sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS", "nn", "RR", "aa", "E", "ih", "oh", "ou".
std::string_view viseme_name(Viseme viseme);

struct Phone {
  std::string ipa;  // one phone without stress marks, e.g. "ɑː", "tʃ", "oʊ"
  Viseme viseme = Viseme::kSil;
  bool vowel = false;  // the nucleus of a sung syllable (the glides j, w are not)
};

struct WordPhones {
  std::string word;           // as written in the lyrics
  std::vector<Phone> phones;  // empty when !known
  bool known = true;          // false: espeak-ng could not read it in this language
};

// The espeak-ng voice used for an ISO 639-1 code ("en" -> "en-us", "tl" -> "id", unknown -> "en-us").
std::string espeak_voice_for(std::string_view language);

// The viseme of one IPA phone (stress marks and length ignored); kSil for none it knows.
Viseme viseme_of_ipa(std::string_view ipa);

// One phone of Festival's US English set (ARPAbet, lowercase, e.g. "ay", "m"; stress digits
// ignored) as IPA with its viseme: how the synthetic corpus' exact phones meet the same visemes.
// "pau" and names it does not know: an empty Phone (kSil, not a vowel).
Phone phone_of_arpabet(std::string_view arpabet);

// The words of one lyric line (split at whitespace; punctuation dropped, bracketed parts such as
// "[chorus]" skipped) with their phones. Throws InternalError when espeak-ng's data is missing.
std::vector<WordPhones> phonemize_line(std::string_view text, std::string_view language);

}  // namespace t2s
