#include "think2sing/lyrics/phonemes.h"

#include <espeak-ng/speak_lib.h>

#include <array>
#include <cstdlib>
#include <map>
#include <mutex>

#include "think2sing/core/error.h"
#include "think2sing/io/text-file.h"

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

// Sets espeak-ng's voice unless it is the one set last (a voice change reads its dictionary again).
// Caller holds the lock.
bool set_voice(const std::string& voice) {
  static std::string current;
  if (voice == current) return true;
  current.clear();  // after a failure espeak-ng's voice is not known here
  if (espeak_SetVoiceByName(voice.c_str()) != EE_OK) return false;
  current = voice;
  return true;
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
  char32_t first = 0, second = 0;
  for (const char32_t c : decode_utf8(ipa)) {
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
  const std::u32string cps = decode_utf8(w);
  std::size_t lo = 0, hi = cps.size();
  while (lo < hi && is_edge_punctuation(cps[lo])) ++lo;
  while (hi > lo && is_edge_punctuation(cps[hi - 1])) --hi;
  return encode_utf8(std::u32string_view(cps).substr(lo, hi - lo));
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
      std::u32string kept;  // the phone without stress marks and espeak-ng's '-' and ':'
      for (const char32_t c : decode_utf8(token))
        if (!is_stress_mark(c) && c != U'-' && c != U':') kept.push_back(c);
      Phone ph;
      ph.ipa = encode_utf8(kept);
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
  if (w.phones.size() > kMaxPhonesPerCharacter * decode_utf8(word).size()) w.known = false;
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

Phone phone_of_arpabet(std::string_view arpabet) {
  // Festival's US English phone set (radio), lowercase, stress digits ignored
  static const std::map<std::string, std::string, std::less<>> kIpa = {
      {"aa", "ɑ"},  {"ae", "æ"}, {"ah", "ʌ"}, {"ao", "ɔ"}, {"aw", "aʊ"}, {"ax", "ə"}, {"axr", "ɚ"}, {"ay", "aɪ"},
      {"eh", "ɛ"},  {"er", "ɝ"}, {"ey", "eɪ"}, {"ih", "ɪ"}, {"ix", "ɨ"}, {"iy", "i"}, {"ow", "oʊ"}, {"oy", "ɔɪ"},
      {"uh", "ʊ"},  {"uw", "u"}, {"b", "b"},  {"ch", "tʃ"}, {"d", "d"},  {"dh", "ð"}, {"dx", "ɾ"},  {"el", "l"},
      {"em", "m"},  {"en", "n"}, {"f", "f"},  {"g", "ɡ"},  {"hh", "h"}, {"jh", "dʒ"}, {"k", "k"},  {"l", "l"},
      {"m", "m"},   {"n", "n"},  {"ng", "ŋ"}, {"nx", "ŋ"}, {"p", "p"},  {"r", "ɹ"},  {"s", "s"},  {"sh", "ʃ"},
      {"t", "t"},   {"th", "θ"}, {"v", "v"},  {"w", "w"},  {"y", "j"},  {"z", "z"},  {"zh", "ʒ"},
  };
  std::string key;
  for (char c : arpabet)
    if (!(c >= '0' && c <= '9')) key += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  Phone ph;
  const auto it = kIpa.find(key);
  if (it == kIpa.end()) return ph;  // "pau", "h#" and anything else: silence
  ph.ipa = it->second;
  const BaseLetter l = classify(ph.ipa);
  ph.viseme = l.viseme;
  ph.vowel = l.kind == Kind::kVowel;
  return ph;
}

std::string espeak_voice_for(std::string_view language) {
  if (language == "en" || language.empty() || language == "und") return "en-us";
  if (language == "tl" || language == "fil" || language == "ms") return "id";
  std::lock_guard<std::mutex> lock(espeak_mutex());
  ensure_espeak();
  const std::string code(language);
  return set_voice(code) ? code : "en-us";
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
  if (!set_voice(voice))
    throw InternalError("espeak-ng has no voice '" + voice + "': is espeak-ng-data installed?");
  for (const auto& raw : words) {
    const std::string w = strip_punctuation(raw);
    if (w.empty()) continue;
    out.push_back(phones_of(w, espeak_ipa(w)));
  }
  return out;
}

}  // namespace t2s
