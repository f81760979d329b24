#include "think2sing/lyrics/syllables.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <unordered_map>

#include "script-syllables.h"
#include "think2sing/io/text-file.h"
#include "think2sing/lyrics/pronouncing-dictionary.h"

namespace t2s {
namespace {

bool is_vowel(char c) { return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u' || c == 'y'; }

// Words the rules get wrong, common in lyrics; asked only for words the dictionary lacks
// (contractions such as "i've", or when festlex-cmu is not installed).
const std::unordered_map<std::string, int>& exceptions() {
  static const std::unordered_map<std::string, int> table = {
      {"the", 1},       {"every", 2},     {"everything", 3}, {"everyone", 3},  {"everybody", 4},
      {"evening", 2},   {"fire", 1},      {"hour", 1},       {"our", 1},       {"flower", 2},
      {"power", 2},     {"heaven", 2},    {"being", 2},      {"seeing", 2},    {"doing", 2},
      {"going", 2},     {"lion", 2},      {"quiet", 2},      {"diamond", 2},   {"poem", 2},
      {"poet", 2},      {"idea", 3},      {"area", 3},       {"real", 1},      {"create", 2},
      {"created", 3},   {"science", 2},   {"people", 2},     {"business", 2},  {"wednesday", 2},
      {"beautiful", 3}, {"family", 3},    {"different", 3},  {"chocolate", 3}, {"several", 3},
      {"interest", 3},  {"toward", 1},    {"towards", 1},    {"somewhere", 2}, {"someone", 2},
      {"something", 2}, {"sometimes", 2}, {"whole", 1},      {"whose", 1},     {"there", 1},
      {"where", 1},     {"here", 1},      {"were", 1},       {"are", 1},       {"gone", 1},
      {"done", 1},      {"one", 1},       {"once", 1},       {"come", 1},      {"some", 1},
      {"love", 1},      {"above", 2},     {"give", 1},       {"live", 1},      {"have", 1},
      {"move", 1},      {"lose", 1},      {"eye", 1},        {"eyes", 1},      {"bye", 1},
      {"goodbye", 2},   {"i'm", 1},       {"i've", 1},       {"i'll", 1},      {"you're", 1},
      {"they're", 1},   {"we're", 1},     {"you'll", 1},     {"you've", 1},    {"isn't", 2},
      {"wasn't", 2},    {"doesn't", 2},   {"didn't", 2},     {"couldn't", 2},  {"wouldn't", 2},
      {"shouldn't", 2}, {"hadn't", 2},    {"o'er", 1},       {"e'er", 1},      {"ne'er", 1},
      {"naive", 2},     {"maybe", 2},     {"baby", 2},       {"lady", 2},      {"crazy", 2},
      {"orange", 2},    {"cruel", 2},     {"jewel", 2},      {"ocean", 2},     {"dying", 2},
      {"crying", 2},    {"trying", 2},    {"lying", 2},      {"flying", 2},    {"buying", 2},
      {"cried", 1},     {"tried", 1},     {"died", 1},       {"lied", 1},      {"alive", 2},
      {"forever", 3},   {"whatever", 3},  {"wherever", 3},   {"whenever", 3},  {"however", 3},
      {"piano", 3},     {"radio", 3},     {"video", 3},      {"stereo", 3},    {"rodeo", 3},
      {"violin", 3},    {"via", 2},       {"carriage", 2},   {"marriage", 2},  {"bicycle", 3},
      {"stylish", 2},   {"afford", 2},    {"yeah", 1},       {"oh", 1},        {"ooh", 1},
      {"whoa", 1},      {"la", 1},        {"na", 1},
  };
  return table;
}

const std::array<const char*, 10> kDigits = {"zero", "one", "two",   "three", "four",
                                              "five", "six", "seven", "eight", "nine"};

int count_by_rules(const std::string& w) {
  const int n = static_cast<int>(w.size());
  int groups = 0;
  for (int i = 0; i < n; ++i) {
    const bool v = is_vowel(w[i]) && !(w[i] == 'y' && i == 0);  // initial y is a consonant
    const bool prev = i > 0 && is_vowel(w[i - 1]) && !(w[i - 1] == 'y' && i - 1 == 0);
    if (v && !prev) ++groups;
  }
  // Vowel pairs that are two syllables: "ia" (piano excluded above), "io" (lion), "eo" (video),
  // "ua" (usual), "uo", "ie" at the end of a stem before r ("fluier" rare) — keep the common ones.
  for (int i = 0; i + 1 < n; ++i) {
    const std::string pair = w.substr(i, 2);
    if (pair == "ia" || pair == "io" || pair == "eo" || pair == "ua" || pair == "uo" || pair == "iu") {
      // "tion"/"sion"/"cian"/"tial"/"cious" are one syllable.
      const bool suffix = i > 0 && (w[i - 1] == 't' || w[i - 1] == 's' || w[i - 1] == 'c' || w[i - 1] == 'x' ||
                                    w[i - 1] == 'g' || w[i - 1] == 'q');
      if (!suffix) ++groups;
    }
  }
  auto ends_with = [&](const char* s) {
    const std::string_view sv(s);
    return w.size() >= sv.size() && std::equal(sv.rbegin(), sv.rend(), w.rbegin());
  };
  auto consonant_at = [&](int i) { return i >= 0 && i < n && !is_vowel(w[i]); };
  // Silent final e: "made", "love"; but "-le" after a consonant is a syllable ("table"),
  // and "-ee", "-ye" keep their vowel.
  if (n > 2 && w[n - 1] == 'e' && consonant_at(n - 2)) {
    const bool syllabic_le = w[n - 2] == 'l' && consonant_at(n - 3) && w[n - 3] != 'l';
    if (!syllabic_le) --groups;
  }
  // "-es" and "-ed" are silent except after sibilants (-es: "kisses") and t/d (-ed: "wanted").
  if (n > 3 && ends_with("es") && consonant_at(n - 3)) {
    const char c = w[n - 3];
    const bool sibilant = c == 's' || c == 'x' || c == 'z' || (c == 'h' && (w[n - 4] == 'c' || w[n - 4] == 's')) ||
                          c == 'g' || c == 'c';
    const bool syllabic_les = c == 'l' && consonant_at(n - 4);
    if (!sibilant && !syllabic_les) --groups;
  }
  if (n > 3 && ends_with("ed") && consonant_at(n - 3) && w[n - 3] != 't' && w[n - 3] != 'd') --groups;
  return std::max(groups, 1);
}

// A Latin word, lower-case ASCII with apostrophes ('a' stands for an accented vowel, 'b' for
// an accented consonant): the pronouncing dictionary, then the exceptions, then the rules.
int count_latin_word(std::string w) {
  while (!w.empty() && w.front() == '\'') w.erase(w.begin());
  while (!w.empty() && w.back() == '\'') w.pop_back();
  if (w.empty()) return 0;
  // Possessive and contracted endings do not add a syllable: "heart's" is "hearts".
  std::string stem = w;
  std::erase(stem, '\'');
  const bool accented = w.find_first_not_of("abcdefghijklmnopqrstuvwxyz'") != std::string::npos;
  if (const auto* dict = default_pronouncing_dictionary(); dict && !accented) {
    if (const auto n = dict->syllables(stem)) return *n;
  }
  if (const auto it = exceptions().find(w); it != exceptions().end()) return it->second;
  if (const auto it = exceptions().find(stem); it != exceptions().end()) return it->second;
  return count_by_rules(stem);
}

bool has_kana(std::u32string_view text) {
  return std::any_of(text.begin(), text.end(), [](char32_t c) { return detail::script_of(c) == detail::Script::kKana; });
}

// One word (no separators): runs of one script each, counted by their own rule.
int count_word(std::u32string_view word, bool japanese) {
  using detail::Script;
  using detail::script_of;
  int total = 0;
  // Digits are read one by one: "24/7" -> "two four seven".
  if (std::any_of(word.begin(), word.end(), [](char32_t c) { return script_of(c) == Script::kDigit; })) {
    for (char32_t c : word) {
      if (script_of(c) != Script::kDigit) continue;
      const int d = c >= 0xFF10 ? static_cast<int>(c - 0xFF10) : static_cast<int>(c - U'0');
      total += count_by_rules(kDigits[d]);
    }
    return total;
  }
  std::string latin;
  std::size_t i = 0;
  while (i < word.size()) {
    Script s = script_of(word[i]);
    if (s == Script::kLatin || s == Script::kApostrophe) {
      for (; i < word.size(); ++i) {
        const char32_t c = word[i];
        const Script t = script_of(c);
        if (t == Script::kMark) continue;  // a combining accent on a Latin letter
        if (t != Script::kLatin && t != Script::kApostrophe) break;
        if (t == Script::kApostrophe) latin += '\'';
        else if (c < 0x80) latin += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        else latin += detail::is_latin_vowel(c) ? 'a' : 'b';
      }
      total += count_latin_word(latin);
      latin.clear();
      continue;
    }
    std::size_t j = i + 1;
    if (s == Script::kMark) s = Script::kOther;
    while (j < word.size() && (script_of(word[j]) == s || script_of(word[j]) == Script::kMark)) ++j;
    total += detail::count_script_units(word.substr(i, j - i), s, japanese);
    i = j;
  }
  return total;
}

}  // namespace

int count_word_syllables(std::string_view raw) {
  const std::u32string word = decode_utf8(raw);
  std::u32string letters;
  for (char32_t c : word) {
    if (detail::script_of(c) != detail::Script::kSeparator) letters += c;
  }
  return count_word(letters, has_kana(letters));
}

int count_syllables(std::string_view raw) {
  using detail::Script;
  using detail::script_of;
  const std::u32string text = decode_utf8(raw);
  const bool japanese = has_kana(text);
  int total = 0;
  int depth = 0;
  std::u32string word;
  auto flush = [&] {
    if (!word.empty() && depth == 0) total += count_word(word, japanese);
    word.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char32_t c = text[i];
    if (c == U'[' || c == U'(' || c == 0xFF08 || c == 0x3010) {  // also （ and 【
      flush();
      ++depth;
    } else if (c == U']' || c == U')' || c == 0xFF09 || c == 0x3011) {
      flush();
      depth = std::max(0, depth - 1);
    } else if (script_of(c) != Script::kSeparator) {
      word += c;
    } else {
      flush();  // also "ever-lasting": the parts are counted
    }
  }
  flush();
  return total;
}

}  // namespace t2s
