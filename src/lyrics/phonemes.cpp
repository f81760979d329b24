#include "think2sing/lyrics/phonemes.h"

#include <espeak-ng/speak_lib.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

std::mutex& espeak_mutex() {
  static std::mutex m;
  return m;
}

// Initialises espeak-ng once (synchronous, no audio device); throws when its data is missing.
void ensure_espeak() {
  static bool ok = [] {
    const bool started = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, espeakINITIALIZE_DONT_EXIT) > 0;
    if (started) std::atexit([] { espeak_Terminate(); });  // frees its tables (LeakSanitizer counts them otherwise)
    return started;
  }();
  if (!ok)
    throw InternalError("espeak-ng could not be initialised: is espeak-ng-data installed (scripts/setup.sh)?");
}

// Decodes one UTF-8 code point at s[i], advancing i; U+FFFD on a bad byte.
char32_t next_code_point(std::string_view s, std::size_t& i) {
  const auto b = static_cast<unsigned char>(s[i]);
  int len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
  if (len == 0 || i + static_cast<std::size_t>(len) > s.size()) {
    ++i;
    return 0xFFFD;
  }
  char32_t c = len == 1 ? b : len == 2 ? (b & 0x1F) : len == 3 ? (b & 0x0F) : (b & 0x07);
  for (int k = 1; k < len; ++k) c = (c << 6) | (static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]) & 0x3F);
  i += static_cast<std::size_t>(len);
  return c;
}

constexpr std::size_t kMaxPhonesPerCharacter = 6;

bool is_stress_mark(char32_t c) { return c == U'\u02C8' || c == U'\u02CC'; }

enum class Kind { kNone, kVowel, kConsonant };
struct BaseLetter {
  char32_t letter;
  Viseme viseme;
  Kind kind;
};

// The IPA base letters espeak-ng writes, with their viseme (Oculus / MPEG-4 15-viseme set).
constexpr std::array<BaseLetter, 76> kLetters = {{
    // open vowels
    {U'a', Viseme::kAA, Kind::kVowel}, {U'ä', Viseme::kAA, Kind::kVowel}, {U'ɑ', Viseme::kAA, Kind::kVowel},
    {U'æ', Viseme::kAA, Kind::kVowel}, {U'ɐ', Viseme::kAA, Kind::kVowel}, {U'ʌ', Viseme::kAA, Kind::kVowel},
    {U'ɒ', Viseme::kAA, Kind::kVowel}, {U'ɶ', Viseme::kAA, Kind::kVowel},
    // mid unrounded
    {U'e', Viseme::kE, Kind::kVowel}, {U'ɛ', Viseme::kE, Kind::kVowel}, {U'ə', Viseme::kE, Kind::kVowel},
    {U'ɜ', Viseme::kE, Kind::kVowel}, {U'ɚ', Viseme::kE, Kind::kVowel}, {U'ɝ', Viseme::kE, Kind::kVowel},
    {U'ɘ', Viseme::kE, Kind::kVowel}, {U'ɤ', Viseme::kE, Kind::kVowel},
    // close unrounded
    {U'i', Viseme::kIH, Kind::kVowel}, {U'ɪ', Viseme::kIH, Kind::kVowel}, {U'ɨ', Viseme::kIH, Kind::kVowel},
    {U'ᵻ', Viseme::kIH, Kind::kVowel},
    // mid rounded
    {U'o', Viseme::kOH, Kind::kVowel}, {U'ɔ', Viseme::kOH, Kind::kVowel}, {U'ø', Viseme::kOH, Kind::kVowel},
    {U'œ', Viseme::kOH, Kind::kVowel}, {U'ɵ', Viseme::kOH, Kind::kVowel},
    // close rounded (and Japanese ɯ, compressed)
    {U'u', Viseme::kOU, Kind::kVowel}, {U'ʊ', Viseme::kOU, Kind::kVowel}, {U'ɯ', Viseme::kOU, Kind::kVowel},
    {U'y', Viseme::kOU, Kind::kVowel}, {U'ʏ', Viseme::kOU, Kind::kVowel}, {U'ʉ', Viseme::kOU, Kind::kVowel},
    // consonants
    {U'p', Viseme::kPP, Kind::kConsonant}, {U'b', Viseme::kPP, Kind::kConsonant}, {U'm', Viseme::kPP, Kind::kConsonant},
    {U'f', Viseme::kFF, Kind::kConsonant}, {U'v', Viseme::kFF, Kind::kConsonant}, {U'ɸ', Viseme::kFF, Kind::kConsonant},
    {U'β', Viseme::kFF, Kind::kConsonant}, {U'ɱ', Viseme::kFF, Kind::kConsonant}, {U'ʋ', Viseme::kFF, Kind::kConsonant},
    {U'θ', Viseme::kTH, Kind::kConsonant}, {U'ð', Viseme::kTH, Kind::kConsonant},
    {U't', Viseme::kDD, Kind::kConsonant}, {U'd', Viseme::kDD, Kind::kConsonant}, {U'ɾ', Viseme::kDD, Kind::kConsonant},
    {U'ɽ', Viseme::kDD, Kind::kConsonant}, {U'ʈ', Viseme::kDD, Kind::kConsonant}, {U'ɖ', Viseme::kDD, Kind::kConsonant},
    {U'k', Viseme::kKK, Kind::kConsonant}, {U'g', Viseme::kKK, Kind::kConsonant}, {U'ɡ', Viseme::kKK, Kind::kConsonant},
    {U'x', Viseme::kKK, Kind::kConsonant}, {U'ɣ', Viseme::kKK, Kind::kConsonant}, {U'q', Viseme::kKK, Kind::kConsonant},
    {U'χ', Viseme::kKK, Kind::kConsonant}, {U'h', Viseme::kKK, Kind::kConsonant}, {U'ɦ', Viseme::kKK, Kind::kConsonant},
    {U'ʔ', Viseme::kKK, Kind::kConsonant}, {U'ç', Viseme::kKK, Kind::kConsonant},
    {U'ʃ', Viseme::kCH, Kind::kConsonant}, {U'ʒ', Viseme::kCH, Kind::kConsonant}, {U'ɕ', Viseme::kCH, Kind::kConsonant},
    {U'ʑ', Viseme::kCH, Kind::kConsonant},
    {U's', Viseme::kSS, Kind::kConsonant}, {U'z', Viseme::kSS, Kind::kConsonant},
    {U'n', Viseme::kNN, Kind::kConsonant}, {U'ɲ', Viseme::kNN, Kind::kConsonant}, {U'ŋ', Viseme::kNN, Kind::kConsonant},
    {U'ɳ', Viseme::kNN, Kind::kConsonant}, {U'l', Viseme::kNN, Kind::kConsonant}, {U'ɫ', Viseme::kNN, Kind::kConsonant},
    {U'ʎ', Viseme::kNN, Kind::kConsonant},
    {U'r', Viseme::kRR, Kind::kConsonant}, {U'ɹ', Viseme::kRR, Kind::kConsonant}, {U'ʁ', Viseme::kRR, Kind::kConsonant},
    {U'ʀ', Viseme::kRR, Kind::kConsonant},
}};
// Glides: consonants that show their vowel's lips.
constexpr std::array<BaseLetter, 4> kGlides = {{{U'j', Viseme::kIH, Kind::kConsonant},
                                                {U'w', Viseme::kOU, Kind::kConsonant},
                                                {U'ʍ', Viseme::kOU, Kind::kConsonant},
                                                {U'ɥ', Viseme::kOU, Kind::kConsonant}}};

BaseLetter classify(std::string_view ipa) {
  std::size_t i = 0;
  char32_t first = 0, second = 0;
  while (i < ipa.size()) {
    const char32_t c = next_code_point(ipa, i);
    if (is_stress_mark(c)) continue;
    if (!first) first = c;
    else {
      second = c;
      break;
    }
  }
  // affricates: t+ʃ/ɕ, d+ʒ/ʑ -> CH; t+s, d+z -> SS
  if ((first == U't' || first == U'd') && (second == U'ʃ' || second == U'ʒ' || second == U'ɕ' || second == U'ʑ'))
    return {first, Viseme::kCH, Kind::kConsonant};
  if ((first == U't' || first == U'd') && (second == U's' || second == U'z')) return {first, Viseme::kSS, Kind::kConsonant};
  for (const auto& l : kLetters)
    if (l.letter == first) return l;
  for (const auto& l : kGlides)
    if (l.letter == first) return l;
  return {first, Viseme::kSil, Kind::kNone};
}

// Splits off punctuation at a word's edges (ASCII and the CJK/typographic marks lyrics use).
bool is_edge_punctuation(char32_t c) {
  if (c < 0x80) return !((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '\'');
  return (c >= 0x2000 && c <= 0x206F) || (c >= 0x3000 && c <= 0x303F) || (c >= 0xFF01 && c <= 0xFF0F) ||
         (c >= 0xFF1A && c <= 0xFF20) || c == 0xA1 || c == 0xBF || c == 0xAB || c == 0xBB;
}

std::string strip_punctuation(std::string_view w) {
  std::vector<std::pair<std::size_t, std::size_t>> spans;  // [begin, end) bytes of each code point
  std::vector<char32_t> cps;
  for (std::size_t i = 0; i < w.size();) {
    const std::size_t b = i;
    cps.push_back(next_code_point(w, i));
    spans.emplace_back(b, i);
  }
  std::size_t lo = 0, hi = cps.size();
  while (lo < hi && is_edge_punctuation(cps[lo])) ++lo;
  while (hi > lo && is_edge_punctuation(cps[hi - 1])) --hi;
  if (lo >= hi) return {};
  return std::string(w.substr(spans[lo].first, spans[hi - 1].second - spans[lo].first));
}

// espeak-ng's IPA for one word, phones separated by '_' and clauses by ' '; switches of language
// appear as "(en)" tokens. Caller holds the lock with the voice set.
std::string espeak_ipa(const std::string& word) {
  std::string out;
  const void* p = word.c_str();
  while (p) {
    const char* ph = espeak_TextToPhonemes(&p, espeakCHARS_UTF8, espeakPHONEMES_IPA | ('_' << 8));
    if (!ph) break;
    if (!out.empty()) out += ' ';
    out += ph;
  }
  return out;
}

WordPhones phones_of(const std::string& word, const std::string& ipa) {
  WordPhones w{word, {}, true};
  std::string token;
  auto flush = [&] {
    if (token.empty()) return;
    if (token.front() == '(') {
      w.known = false;  // espeak-ng switched language for this word: it cannot read it here
    } else {
      Phone ph;
      for (std::size_t i = 0; i < token.size();) {
        const std::size_t b = i;
        const char32_t c = next_code_point(token, i);
        if (is_stress_mark(c)) ph.stressed = true;
        else if (c != U'-' && c != U':') ph.ipa.append(token, b, i - b);
      }
      const BaseLetter l = classify(ph.ipa);
      if (!ph.ipa.empty() && l.kind != Kind::kNone) {
        ph.viseme = l.viseme;
        ph.vowel = l.kind == Kind::kVowel;
        w.phones.push_back(std::move(ph));
      }
    }
    token.clear();
  };
  for (char c : ipa) {
    if (c == '_' || c == ' ' || c == '\n') flush();
    else token += c;
  }
  flush();
  // A script the voice lacks is spelled out letter by letter ("letter two d three zero ..."): far more
  // phones than characters is not a reading of the word.
  std::size_t characters = 0;
  for (std::size_t i = 0; i < word.size();) {
    next_code_point(word, i);
    ++characters;
  }
  if (w.phones.size() > kMaxPhonesPerCharacter * characters) w.known = false;
  if (!w.known || w.phones.empty()) {
    w.known = false;
    w.phones.clear();
  }
  return w;
}

}  // namespace

std::string_view viseme_name(Viseme v) {
  static constexpr std::array<std::string_view, kNumVisemes> kNames = {"sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS",
                                                                       "nn",  "RR", "aa", "E",  "ih", "oh", "ou"};
  return kNames[static_cast<std::size_t>(v)];
}

bool is_vowel(Viseme v) {
  return v == Viseme::kAA || v == Viseme::kE || v == Viseme::kIH || v == Viseme::kOH || v == Viseme::kOU;
}

std::string espeak_voice_for(std::string_view language) {
  if (language == "en" || language.empty() || language == "und") return "en-us";
  if (language == "tl" || language == "fil" || language == "ms") return "id";
  std::lock_guard<std::mutex> lock(espeak_mutex());
  ensure_espeak();
  const std::string code(language);
  if (espeak_SetVoiceByName(code.c_str()) == EE_OK) return code;
  return "en-us";
}

Viseme viseme_of_ipa(std::string_view ipa) { return classify(ipa).viseme; }

std::vector<WordPhones> phonemize_line(std::string_view text, std::string_view language) {
  // words: whitespace-separated, bracketed parts skipped
  std::vector<std::string> words;
  std::string cur;
  int depth = 0;
  for (char c : text) {
    if (c == '[' || c == '(') ++depth;
    else if ((c == ']' || c == ')') && depth > 0) --depth;
    else if (depth == 0 && (c == ' ' || c == '\t' || c == '\n' || c == '\r')) {
      if (!cur.empty()) words.push_back(std::move(cur));
      cur.clear();
    } else if (depth == 0) {
      cur += c;
    }
  }
  if (!cur.empty()) words.push_back(std::move(cur));
  const std::string voice = espeak_voice_for(language);
  std::vector<WordPhones> out;
  std::lock_guard<std::mutex> lock(espeak_mutex());
  ensure_espeak();
  if (espeak_SetVoiceByName(voice.c_str()) != EE_OK)
    throw InternalError("espeak-ng has no voice '" + voice + "': is espeak-ng-data installed?");
  for (const auto& raw : words) {
    const std::string w = strip_punctuation(raw);
    if (w.empty()) continue;
    out.push_back(phones_of(w, espeak_ipa(w)));
  }
  return out;
}

}  // namespace t2s
