#include "think2sing/reasoning/lyric-language.h"

#include <array>
#include <unordered_map>

#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

bool is_japanese(char32_t c) {
  return (c >= 0x3040 && c <= 0x30FF) || (c >= 0x3400 && c <= 0x4DBF) || (c >= 0x4E00 && c <= 0x9FFF) ||
         (c >= 0xFF66 && c <= 0xFF9F);
}

// The ASCII spelling of a Latin letter (lowercase), "" when `c` is not one.
std::string_view fold_letter(char32_t c) {
  static const std::array<std::string_view, 64> latin1 = {
      "a", "a", "a", "a", "a", "a", "ae", "c", "e", "e", "e", "e", "i", "i", "i", "i",   // U+00C0
      "d", "n", "o", "o", "o", "o", "o",  "",  "o", "u", "u", "u", "u", "y", "th", "ss",  // U+00D0
      "a", "a", "a", "a", "a", "a", "ae", "c", "e", "e", "e", "e", "i", "i", "i", "i",   // U+00E0
      "d", "n", "o", "o", "o", "o", "o",  "",  "o", "u", "u", "u", "u", "y", "th", "y"};  // U+00F0
  // U+0100..U+017F, Latin Extended-A, by base letter.
  static constexpr std::string_view extended =
      "aaaaaaccccccccddddeeeeeeeeeegggggggghhhhiiiiiiiiiijjjjkkkllllllllllnnnnnnnnnoooooooorrrrrrssssssssttttttuuuuuuuuuuuuwwyyyzzzzzzs";
  static constexpr std::string_view ascii = "abcdefghijklmnopqrstuvwxyz";
  if (c < 0x80) {
    if (c >= 'A' && c <= 'Z') c += 'a' - 'A';
    if (c < 'a' || c > 'z') return {};
    return ascii.substr(c - 'a', 1);
  }
  if (c >= 0xC0 && c <= 0xFF) return latin1[c - 0xC0];
  if (c >= 0x100 && c <= 0x17F) return extended.substr(c - 0x100, 1);
  return {};
}

struct FunctionWords {
  LyricLanguage language;
  const char* words;
};
// Frequent short words of each language, folded to ASCII. Shared words (e.g. "de", "la") count
// for each language that has them, divided among them.
const FunctionWords kFunctionWords[] = {
    {LyricLanguage::kEnglish, "the and you your my me i im is it its of to in that with this be we what are was all so "
                              "dont cant when just can oh will for on not"},
    {LyricLanguage::kSpanish, "el la los las de que y en un una mi tu es no me te por con para del lo se su yo como pero "
                              "mas esta estoy eres muy sin"},
    {LyricLanguage::kFrench, "le la les de des et je tu il elle un une mon ma mes ton ta est pas ne que qui dans pour sur "
                             "avec au du c j l qu d suis toi moi"},
    {LyricLanguage::kGerman, "der die das und ich du er sie es ein eine nicht mit ist zu den dem mein dein auf fur wie was "
                             "wir ihr bin dich mich"},
    {LyricLanguage::kPortuguese, "o a os as de que e em um uma meu minha voce nao eu com para do da no na se por mais "
                                 "sou estou"},
    {LyricLanguage::kItalian, "il la lo gli le di che e in un una mio mia tu io non per con del della sono ma come ti mi"},
    {LyricLanguage::kTagalog, "ang ng sa mga ako ko ikaw ka mo siya na pa at ay hindi di ito kita tayo kami natin naman "
                              "lang po ikaw iyong aking"},
};

const std::unordered_map<std::string, std::vector<LyricLanguage>>& function_words() {
  static const auto table = [] {
    std::unordered_map<std::string, std::vector<LyricLanguage>> m;
    for (const auto& f : kFunctionWords) {
      std::string w;
      for (const char* p = f.words;; ++p) {
        if (*p == ' ' || *p == '\0') {
          if (!w.empty()) {
            auto& v = m[w];
            if (v.empty() || v.back() != f.language) v.push_back(f.language);
          }
          w.clear();
          if (*p == '\0') break;
        } else {
          w += *p;
        }
      }
    }
    return m;
  }();
  return table;
}

}  // namespace

std::string_view language_code(LyricLanguage language) {
  switch (language) {
    case LyricLanguage::kEnglish: return "en";
    case LyricLanguage::kSpanish: return "es";
    case LyricLanguage::kFrench: return "fr";
    case LyricLanguage::kGerman: return "de";
    case LyricLanguage::kPortuguese: return "pt";
    case LyricLanguage::kItalian: return "it";
    case LyricLanguage::kTagalog: return "tl";
    case LyricLanguage::kJapanese: return "ja";
    case LyricLanguage::kUnknown: break;
  }
  return "und";
}

std::vector<std::string> lyric_words(std::string_view text, LyricLanguage language) {
  const bool inner_apostrophe = language == LyricLanguage::kEnglish || language == LyricLanguage::kUnknown;
  const bool inner_hyphen = language == LyricLanguage::kTagalog;
  std::vector<std::string> out;
  std::string w;
  for (const char32_t c : decode_utf8(text)) {
    const std::string_view folded = fold_letter(c);
    if (!folded.empty()) {
      w += folded;
    } else if (!w.empty() && ((c == '\'' && inner_apostrophe) || (c == 0x2019 && inner_apostrophe) || (c == '-' && inner_hyphen))) {
      w += c == '-' ? '-' : '\'';
    } else if (!w.empty()) {
      while (!w.empty() && (w.back() == '\'' || w.back() == '-')) w.pop_back();
      if (!w.empty()) out.push_back(std::move(w));
      w.clear();
    }
  }
  while (!w.empty() && (w.back() == '\'' || w.back() == '-')) w.pop_back();
  if (!w.empty()) out.push_back(std::move(w));
  return out;
}

LyricLanguage detect_language(std::string_view text) {
  std::size_t japanese = 0, letters = 0;
  for (const char32_t c : decode_utf8(text)) {
    if (is_japanese(c)) ++japanese, ++letters;
    else if (!fold_letter(c).empty()) ++letters;
  }
  if (japanese > 0 && japanese * 5 >= letters) return LyricLanguage::kJapanese;
  std::unordered_map<LyricLanguage, double> score;
  const auto& table = function_words();
  for (std::string w : lyric_words(text, LyricLanguage::kUnknown)) {
    std::erase(w, '\'');
    if (auto it = table.find(w); it != table.end())
      for (LyricLanguage l : it->second) score[l] += 1.0 / static_cast<double>(it->second.size());
  }
  LyricLanguage best = LyricLanguage::kUnknown;
  double best_score = 0.0;
  for (const auto& f : kFunctionWords) {  // in table order: ties go to the earlier language
    const double s = score.count(f.language) ? score[f.language] : 0.0;
    if (s > best_score) best = f.language, best_score = s;
  }
  return best;
}

}  // namespace t2s
