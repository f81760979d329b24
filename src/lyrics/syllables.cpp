#include "think2sing/lyrics/syllables.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <unordered_map>

namespace t2s {
namespace {

bool is_vowel(char c) { return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u' || c == 'y'; }

// Words the rules get wrong, common in lyrics.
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

}  // namespace

int count_word_syllables(std::string_view raw) {
  // The typographic apostrophe U+2019 ("I’m") is an apostrophe.
  std::string word;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw.compare(i, 3, "\xE2\x80\x99") == 0) {
      word += '\'';
      i += 2;
    } else {
      word += raw[i];
    }
  }
  std::string w;
  for (char c : word) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalpha(u)) w += static_cast<char>(std::tolower(u));
    else if (c == '\'' ) w += '\'';
    else if (std::isdigit(u)) {
      // Digits are read one by one: "24/7" -> "two four seven".
      int total = 0;
      for (char d : word) {
        if (std::isdigit(static_cast<unsigned char>(d))) total += count_by_rules(kDigits[d - '0']);
      }
      return total;
    } else if (u >= 0x80) {
      w += 'a';  // a non-ASCII letter (é, ü, ...): count it as a vowel
    }
  }
  while (!w.empty() && w.front() == '\'') w.erase(w.begin());
  while (!w.empty() && w.back() == '\'') w.pop_back();
  if (w.empty()) return 0;
  if (const auto it = exceptions().find(w); it != exceptions().end()) return it->second;
  // Possessive and contracted endings do not add a syllable: "heart's", "love's".
  std::string stem = w;
  std::erase(stem, '\'');
  if (const auto it = exceptions().find(stem); it != exceptions().end()) return it->second;
  return count_by_rules(stem);
}

int count_syllables(std::string_view text) {
  int total = 0;
  int depth = 0;
  std::string word;
  auto flush = [&] {
    if (!word.empty() && depth == 0) total += count_word_syllables(word);
    word.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const auto u = static_cast<unsigned char>(c);
    if (c == '[' || c == '(') {
      flush();
      ++depth;
    } else if (c == ']' || c == ')') {
      flush();
      depth = std::max(0, depth - 1);
    } else if (std::isalnum(u) || c == '\'' || u >= 0x80) {
      word += c;
    } else if (c == '-' && !word.empty() && i + 1 < text.size() &&
               std::isalpha(static_cast<unsigned char>(text[i + 1]))) {
      flush();  // "ever-lasting": count the parts
    } else {
      flush();
    }
  }
  flush();
  return total;
}

}  // namespace t2s
